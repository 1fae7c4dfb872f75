"""``podsim sweep`` and ``podsim optimize`` end to end, on the pod's own point function.

The executor and store behaviour under failures is tested on cheap point functions in
test_sweep_executors.py and test_sweep_kill_resume.py; here the same properties are shown on
real pod points through the command line: Dask against the local pool point by point, a
SIGKILL of ``podsim sweep run`` then ``podsim sweep resume`` against an uninterrupted run, a
point whose design cannot be built recorded with its error, the report and the best designs.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from clirun import ENV, podsim

import podsim as ps

#: industrial-pod-v1: its points cost ~0.2 s (trim) each. The eds_share range reaches
#: designs whose links or arrays can no longer carry their share: those points fail, on
#: purpose.
SPEC = """
name = "cli-test"
design = "industrial-pod-v1"
measures = ["trim"]
constraints = ["load_reserve", "tube_clearance"]
block = {block}
[sample]
method = "lhs"
points = {points}
seed = 11
[[parameter]]
path = "cushions.pad.inlet_diameter"
low = "55 mm"
high = "130 mm"
[[parameter]]
path = "magnets.eds_share"
low = 0.15
high = 0.6
[[objective]]
measure = "compressor_power"
sense = "min"
"""

#: Variables whose values depend on where and when a point ran, not on what it is.
TIMING = ("seconds",)


def _spec(tmp: Path, points: int = 12, block: int = 4) -> Path:
    path = tmp / f"spec-{points}-{block}.toml"
    path.write_text(SPEC.format(points=points, block=block))
    return path


def _open(folder: Path) -> object:
    from podsim.sweep.store import open_store

    return open_store(folder).dataset()


def _assert_same(a: object, b: object) -> None:
    """Every stored value equal, bit for bit (NaN where NaN), timing left out."""
    import xarray as xr

    assert isinstance(a, xr.Dataset) and isinstance(b, xr.Dataset)
    assert set(a.data_vars) == set(b.data_vars)
    for name in a.data_vars:
        if name in TIMING:
            continue
        x, y = a[name].values, b[name].values
        if x.dtype.kind == "f":
            assert np.array_equal(x, y, equal_nan=True), name
        else:
            assert (x == y).all(), name


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tmp = tmp_path_factory.mktemp("sweep")
    done = podsim("sweep", "run", str(_spec(tmp)), "--out", str(tmp / "run"))
    assert done.returncode == 0, done.stderr
    return tmp / "run"


def test_the_answer_comes_first_and_the_report_is_written(uninterrupted: Path) -> None:
    summary = json.loads((uninterrupted / "summary.json").read_text())
    first = summary["answer"][0]
    assert "pass every constraint" in first or first.startswith("FAIL")
    assert summary["total"] == 12 and summary["done"] + summary["failed"] == 12
    for name in ("report.html", "report.md", "spec.toml", "design.toml"):
        assert (uninterrupted / name).is_file()
    html = (uninterrupted / "report.html").read_text()
    assert "Feasible region" in html and "src=\"data:image/png;base64," in html


def test_a_failed_point_keeps_its_whole_error(uninterrupted: Path) -> None:
    ds = _open(uninterrupted)
    failed = np.asarray(ds["status"].values) == 2  # type: ignore[attr-defined]
    assert failed.any(), "the eds_share range was chosen to reach designs that do not fit"
    for message in np.asarray(ds["error"].values)[failed]:  # type: ignore[attr-defined]
        assert str(message).startswith("DesignError: ") and "magnet" in str(message)
    share = np.asarray(ds["magnets_eds_share"].values)  # type: ignore[attr-defined]
    assert share[failed].min() > share[~failed].max()  # only the large shares fail


def test_best_designs_are_files_that_load_and_are_feasible(uninterrupted: Path) -> None:
    summary = json.loads((uninterrupted / "summary.json").read_text())
    ds = _open(uninterrupted)
    best = summary["best"]
    assert best, "some designs of this range pass"
    powers = [b["objectives"]["compressor_power"] for b in best]
    assert powers == sorted(powers)
    for b in best:
        design = ps.load(uninterrupted / b["file"])
        assert design.cushions.pad.inlet_diameter == pytest.approx(  # type: ignore[union-attr]
            float(ds["inlet_diameter"].values[b["point"]]), rel=1e-15)  # type: ignore[attr-defined]
        assert float(ds["feasible"].values[b["point"]]) == 1.0  # type: ignore[attr-defined]
        assert f"point {b['point']} of the sweep 'cli-test'" in design.description
        assert "notes are industrial-pod-v1's" in design.description
        assert "Sweep 'cli-test'" in design.notes["cushions.pad.inlet_diameter"]


def test_status_and_report_again(uninterrupted: Path) -> None:
    done = podsim("sweep", "status", str(uninterrupted), "--json")
    assert done.returncode == 0, done.stderr
    status = json.loads(done.stdout)
    assert status["pending"] == 0 and status["done"] + status["failed"] == 12
    text = podsim("sweep", "status", str(uninterrupted))
    assert text.stdout.startswith("finished: ")
    before = (uninterrupted / "report.html").read_bytes()
    again = podsim("sweep", "report", str(uninterrupted))
    assert again.returncode == 0, again.stderr
    assert (uninterrupted / "report.html").read_bytes() == before  # from the stored results


def test_dask_localcluster_gives_the_local_pools_results(uninterrupted: Path,
                                                         tmp_path: Path) -> None:
    done = podsim("sweep", "run", str(_spec(tmp_path)), "--out", str(tmp_path / "dask"),
                  "--dask", "--workers", "2")
    assert done.returncode == 0, done.stderr
    _assert_same(_open(uninterrupted), _open(tmp_path / "dask"))
    runs = json.loads(podsim("sweep", "status", str(tmp_path / "dask"), "--json").stdout)
    assert runs["runs"][0]["executor"] == "dask"


def _started(spec: Path, folder: Path, least: int) -> tuple[subprocess.Popen[str], int]:
    """``podsim sweep run`` started in a session of its own, once ``least`` points are done
    (read from the store as it runs), with the count it had then."""
    from podsim.sweep.store import open_store

    proc = subprocess.Popen([sys.executable, "-m", "podsim", "sweep", "run", str(spec),
                             "--out", str(folder), "--workers", "2"], env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    deadline = time.monotonic() + 240
    done = 0
    while time.monotonic() < deadline and proc.poll() is None and done < least:
        time.sleep(0.05)
        if (folder / "sweep.zarr" / "zarr.json").exists():
            try:
                done = open_store(folder).status().done
            except ps.ArgumentError:  # the store is still being created
                continue
    assert proc.poll() is None, "the sweep ended before it could be stopped"
    return proc, done


def _group_alive(group: int) -> bool:
    try:
        os.killpg(group, 0)
    except ProcessLookupError:
        return False
    return True


def test_sigkill_then_resume_equals_the_uninterrupted_run(tmp_path: Path) -> None:

    whole = podsim("sweep", "run", str(_spec(tmp_path, points=48, block=8)), "--out",
                   str(tmp_path / "whole"))
    assert whole.returncode == 0, whole.stderr
    folder = tmp_path / "killed"
    proc, done = _started(_spec(tmp_path, points=48, block=2), folder, 6)
    os.killpg(proc.pid, signal.SIGKILL)  # the command and its worker processes
    proc.communicate(timeout=30)
    while _group_alive(proc.pid):
        time.sleep(0.1)
    killed = json.loads(podsim("sweep", "status", str(folder), "--json").stdout)
    assert killed["pending"] > 0 and killed["done"] >= done
    kept = _open(folder)
    resumed = podsim("sweep", "resume", str(folder))
    assert resumed.returncode == 0, resumed.stderr
    after = _open(folder)
    _assert_same(_open(tmp_path / "whole"), after)  # other blocks, same numbers
    # the points finished before the kill were not computed again: same compute times
    was = np.asarray(kept["status"].values) != 0  # type: ignore[attr-defined]
    assert np.array_equal(np.asarray(kept["seconds"].values)[was],  # type: ignore[attr-defined]
                          np.asarray(after["seconds"].values)[was])  # type: ignore[attr-defined]


def test_ctrl_c_stops_says_how_far_and_resumes(tmp_path: Path) -> None:
    from podsim.sweep.store import open_store

    folder = tmp_path / "stopped"
    proc, _done = _started(_spec(tmp_path, points=48, block=2), folder, 4)
    os.kill(proc.pid, signal.SIGINT)  # Ctrl-C reaches the command (its workers ignore it)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "resume with: podsim sweep resume" in out + err
    assert "Traceback" not in err
    status = open_store(folder).status()
    assert 0 < status.pending < 48 and status.runs[-1]["outcome"] == "interrupted"
    resumed = podsim("sweep", "resume", str(folder))  # the lock was released
    assert resumed.returncode == 0, resumed.stderr
    assert open_store(folder).status().pending == 0


def test_bad_spec_names_the_entry_and_leaves_nothing(tmp_path: Path) -> None:
    spec = tmp_path / "bad.toml"
    spec.write_text(SPEC.format(points=8, block=4).replace('low = "55 mm"', 'low = "70 kPa"'))
    done = podsim("sweep", "run", str(spec), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    assert "parameter[0].low" in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "out").exists()
    missing = podsim("sweep", "status", str(tmp_path / "nowhere"))
    assert missing.returncode == 2 and "Traceback" not in missing.stderr


def test_optimize_writes_a_design_and_judges_it(tmp_path: Path) -> None:
    spec = tmp_path / "opt.toml"
    spec.write_text(SPEC.format(points=8, block=4).replace("high = 0.6", "high = 0.45"))
    done = podsim("optimize", str(spec), "--out", str(tmp_path / "opt"), "--generations", "2",
                  "--population", "4", "--no-check", "--json")
    assert done.returncode == 0, done.stderr
    rep = json.loads(done.stdout)
    assert rep["evaluations"] == 8 and len(rep["chosen"]) == 1
    chosen = rep["chosen"][0]
    design = ps.load(tmp_path / "opt" / chosen["file"])
    assert design.cushions.pad.inlet_diameter == pytest.approx(  # type: ignore[union-attr]
        chosen["values"]["inlet_diameter"], rel=1e-15)
    # the chosen design is the best feasible evaluation the search made
    import xarray as xr

    ev = xr.open_dataset(tmp_path / "opt" / "evaluations.nc")
    ok = (ev["status"].values == 1) & (ev["feasible"].values == 1.0)
    assert chosen["objectives"]["compressor_power"] == ev["compressor_power"].values[ok].min()
    assert (tmp_path / "opt" / "report.html").is_file()


def test_a_saltelli_sweep_reports_sobol_indices(tmp_path: Path) -> None:
    """The sweep's own Saltelli sample through to its indices and report (the estimator is
    validated against Ishigami's closed form in test_sobol_ishigami.py). The ranking is
    checked against a second method, a 3 x 3 grid of the same point function: on v1 the EDS
    share moves the compressor power (it sets the cushions' load, so their pressure and
    flow) by 44 % of its mean across its range, the inlet by at most 23 %; variance goes as
    the square of the swing, so the share must come first and carry most of it. N = 32
    leaves the indices a wide scatter (the share's total index came out 1.01, above its
    bound of 1), so only the ranking and 'most' (> 0.5) are asserted."""
    import tomllib

    from podsim.sweep.evaluate import evaluate_point

    text = (SPEC.format(points=32, block=16).replace('method = "lhs"', 'method = "saltelli"')
            .replace("high = 0.6", "high = 0.4"))
    grid = ps.sweep_spec(tomllib.loads(text))
    power = np.array([[float(evaluate_point(grid, [d, s])["compressor_power"])
                       for s in (0.15, 0.275, 0.4)] for d in (0.055, 0.09, 0.13)])
    by_inlet = np.ptp(power, axis=0).max() / power.mean()
    by_share = np.ptp(power, axis=1).min() / power.mean()
    assert by_share > 1.5 * by_inlet, (by_share, by_inlet)

    spec = tmp_path / "saltelli.toml"
    spec.write_text(text)
    done = podsim("sweep", "run", str(spec), "--out", str(tmp_path / "s"))
    assert done.returncode == 0, done.stderr
    summary = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert summary["total"] == 32 * 4 and summary["sensitivity_method"].startswith("Sobol'")
    rows = {(r["measure"], r["parameter"]): r for r in summary["sensitivity"]}
    inlet = rows[("compressor_power", "inlet_diameter")]
    share = rows[("compressor_power", "magnets_eds_share")]
    assert share["total"] > inlet["total"] and share["total"] > 0.5
    assert list((tmp_path / "s" / "figures").glob("surface-*.png"))
