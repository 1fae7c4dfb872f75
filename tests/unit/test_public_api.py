"""The public API: what ``podsim`` exports is documented, runnable and strict about its input.

The meta-test reads every public function's numpydoc docstring (Parameters, Returns and an
example); the doctest run executes those examples, so a documented call that stops working
fails here.
"""

from __future__ import annotations

import doctest
import inspect
import os
from pathlib import Path
from typing import Any

import pytest

import podsim
from podsim import maneuvers
from podsim.core.errors import ArgumentError, DesignError


def _public_functions() -> dict[str, Any]:
    out = {}
    for name in podsim.__all__:
        obj = getattr(podsim, name)
        if inspect.isfunction(obj):
            out[f"podsim.{name}"] = obj
    for name in maneuvers.__all__:
        obj = getattr(maneuvers, name)
        if inspect.isfunction(obj):
            out[f"podsim.maneuvers.{name}"] = obj
    return out


PUBLIC = _public_functions()


def test_the_api_has_the_functions_a_user_looks_for() -> None:
    wanted = {"load", "save", "validate", "size", "solve_equilibrium", "linear_model",
              "nonlinear_model", "modes", "simulate", "measures", "run_verification",
              "run_study", "check"}
    assert {f"podsim.{w}" for w in wanted} <= set(PUBLIC)
    assert {"constant", "linear", "scurve", "table", "cruise", "standard"} <= set(
        maneuvers.__all__)


@pytest.mark.parametrize("name", sorted(PUBLIC))
def test_every_public_function_has_parameters_returns_and_an_example(name: str) -> None:
    doc = inspect.getdoc(PUBLIC[name]) or ""
    for section in ("Parameters\n----------", "Returns\n-------", "Examples\n--------"):
        assert section in doc, f"{name}: no '{section.splitlines()[0]}' section"
    assert ">>> " in doc, f"{name}: the example has no >>> line"


@pytest.mark.parametrize("name", sorted(PUBLIC))
def test_the_documented_examples_run(name: str, tmp_path: Path,
                                     monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # examples that write files write them here
    finder = doctest.DocTestFinder(recurse=False)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    tests = finder.find(PUBLIC[name], name, globs={})
    assert tests and tests[0].examples, f"{name}: no doctest example"
    for test in tests:
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{name}: {result.failed} example(s) failed"


@pytest.mark.parametrize("name", ["validate", "size", "explicit", "solve_equilibrium",
                                  "linear_model", "nonlinear_model", "run_verification"])
def test_a_design_argument_of_the_wrong_kind_is_a_type_error_naming_what_is_wanted(
        name: str) -> None:
    with pytest.raises(TypeError, match="preset name"):
        getattr(podsim, name)(42)


def test_modes_and_simulate_name_what_they_want() -> None:
    with pytest.raises(TypeError, match="LinearModel"):
        podsim.modes(3.5)
    with pytest.raises(TypeError, match="Profile"):
        podsim.simulate("industrial-pod-v1", "constant")


def test_functions_accept_every_natural_form_of_a_design() -> None:
    design = podsim.size("industrial-pod-v1")
    intent = podsim.load("industrial-pod-v1")
    preset_file = Path(podsim.__file__).parent / "design" / "presets" / "industrial-pod-v1.toml"
    trims = {podsim.solve_equilibrium(src).pitch
             for src in ("industrial-pod-v1", preset_file, os.fspath(preset_file), intent, design)}
    assert len(trims) == 1  # the same pod, however it is named
    eq = podsim.solve_equilibrium(design)
    assert podsim.linear_model(eq, "3dof").K.shape == (3, 3)


def test_argument_errors_are_not_design_errors() -> None:
    assert not issubclass(ArgumentError, DesignError)
    assert not issubclass(DesignError, ArgumentError)
    err = ArgumentError(podsim.core.errors.Problem("dt", -1.0, "must be positive"))
    assert "invalid argument" in str(err) and "invalid design" not in str(err)
    assert "dt = -1.0: must be positive" in str(err)


def test_import_podsim_is_cheap() -> None:
    """``import podsim`` loads the façade lazily: no numpy, scipy or pydantic at import."""
    import subprocess
    import sys

    code = ("import sys, podsim; heavy = [m for m in ('numpy', 'scipy', 'pydantic', 'xarray') "
            "if m in sys.modules]; print(','.join(heavy))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=60)
    assert out.stdout.strip() == ""
