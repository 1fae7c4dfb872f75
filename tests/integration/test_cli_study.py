"""``podsim study`` on the command line: the design as the argument, the maneuver options,
errors named before any work, and progress on stderr.

Only what the study's interface promises is checked here (options reach StudySettings, its
errors name the field, progress events are printed); the study's results are
tests/integration/test_study.py's.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from clirun import podsim


@pytest.fixture(scope="module")
def broken(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A design that fails to load at once: the study stops right after parsing."""
    path = tmp_path_factory.mktemp("bad") / "broken.toml"
    path.write_text("kind = 'design'\nname = 'x'\n", encoding="utf-8")
    return path


def _flat(text: str) -> str:
    return " ".join(text.split())


def test_unwritable_out_fails_before_any_work() -> None:
    """Regression: ``study --out /proc/x`` failed after a minute of computing."""
    res = podsim("study", "--out", "/proc/podsim-x")
    assert res.returncode == 2
    assert "--out = '/proc/podsim-x': cannot be written" in res.stderr
    assert "[1/" not in res.stderr  # no step of the study started


def test_empty_out_is_an_error() -> None:
    res = podsim("study", "--out", "")
    assert res.returncode == 2 and "must not be empty" in res.stderr


@pytest.mark.parametrize(("args", "option"), [
    (["--profiles", "zigzag"], "--profiles"), (["--directions", "sideways"], "--directions"),
    (["--skip", "everything"], "--skip"), (["--jobs", "0"], "--jobs"),
    (["--keep", "all"], "--keep"), (["--mean-accel", "fast"], "--mean-accel"),
    (["--duration", "3 kg"], "--duration"), (["--t-end", "soon"], "--t-end"),
    (["--jerk", "1 m"], "--jerk"), (["--profiles", " , "], "--profiles"),
])
def test_bad_options_are_named(tmp_path: Path, args: list[str], option: str) -> None:
    out = tmp_path / "never"
    res = podsim("study", *args, "--out", str(out))
    assert res.returncode == 2, res.stderr
    assert f"{option} = " in res.stderr and "invalid argument" in res.stderr
    assert "Traceback" not in res.stderr and not out.exists()


def test_design_is_positional_and_the_option_is_deprecated(tmp_path: Path,
                                                           broken: Path) -> None:
    out = tmp_path / "never"
    res = podsim("study", str(broken), "--out", str(out))
    assert res.returncode == 2 and "invalid design" in res.stderr  # the file was read
    old = podsim("study", "--design", str(broken), "--out", str(out))
    assert old.returncode == 2 and "invalid design" in old.stderr
    assert "--design is deprecated" in old.stderr
    twice = podsim("study", "industrial-pod-v1", "--design", str(broken), "--out", str(out))
    assert twice.returncode == 2 and "the design is given twice" in twice.stderr
    assert not out.exists()
    assert "--design" not in podsim("study", "--help").stdout  # hidden


@pytest.mark.parametrize(("args", "warning"), [
    (["--jerk", "3", "--profiles", "constant,linear"], "--jerk = 3.0: is ignored"),
    (["--t-end", "5"], "--t-end = 5.0: is shorter than the maneuver (10 s)"),
    (["--duration", "20"], "--t-end = 15.0: is shorter than the maneuver (20 s)"),
])
def test_ignored_options_say_so(tmp_path: Path, broken: Path, args: list[str],
                                warning: str) -> None:
    res = podsim("study", str(broken), *args, "--out", str(tmp_path / "never"))
    assert "warning: " + warning in _flat(res.stderr)


def test_a_small_study_reports_progress(tmp_path: Path) -> None:
    out = tmp_path / "results"
    res = podsim("study", "industrial-pod-v1", "--profiles", "constant", "--directions", "braking",
                 "--skip", "nonlinear,verification,figures,ride,stability,speed",
                 "--mean-accel", "0.3g", "--duration", "2", "--t-end", "3",
                 "--out", str(out))
    assert res.returncode == 0, res.stderr
    steps = [line for line in res.stderr.splitlines() if line.startswith("[")]
    assert steps and all("/" in line.split("]")[0] for line in steps)
    assert f"study written to {out}/" in res.stdout
    assert (out / "summary.json").is_file()
