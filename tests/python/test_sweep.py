"""monorail_vbi.sweep against the CLI: the rows equal the objects of the
`results.jsonl` that `monorail-vbi sweep` writes for the same grid
(reference: the CLI binary, the same core behind another shell; exact),
whatever `jobs`; grids from files, text and dicts; bad axes named before
anything runs; failed cases as rows; the GIL released; Ctrl-C."""

import json
import os
import pickle
import signal
import subprocess
import sys
import threading
import time

import pytest
from conftest import SHORT_CASE, SHORT_GRID
from test_run import ticks_during

import monorail_vbi as mv

AXES = {"train.speed_kmh": [40, 60, 80], "irregularity.seed": [1, 2]}


def cli_sweep(cli, grid, out, *extra):
    args = [str(cli), "sweep", str(grid), "--out", str(out), "--mcap", "none", "--quiet", *extra]
    p = subprocess.run(args, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]


@pytest.fixture(scope="module")
def rows_jobs1():
    return mv.sweep(SHORT_GRID, jobs=1, progress=False)


def test_rows_equal_the_cli_results_jsonl_exactly(cli, tmp_path, rows_jobs1):
    ref = cli_sweep(cli, SHORT_GRID, tmp_path / "out", "--jobs", "2")
    assert len(ref) == 6
    assert rows_jobs1 == ref
    # Same keys in the same order, every float the same double.
    for a, b in zip(rows_jobs1, ref):
        assert list(a) == list(b)
    assert all(r["status"] == "ok" for r in ref)


def test_jobs_2_equals_jobs_1(rows_jobs1):
    assert mv.sweep(SHORT_GRID, jobs=2, progress=False) == rows_jobs1


def test_grid_as_dict_text_and_object_give_the_same_rows(short_case, rows_jobs1):
    as_dict = mv.sweep({"base_case": short_case, "axes": AXES}, jobs=2, progress=False)
    assert as_dict == rows_jobs1  # case ids too: same input hashes
    by_path = mv.sweep({"base_case": str(SHORT_CASE), "axes": AXES}, jobs=2, progress=False)
    assert by_path == rows_jobs1
    text = SHORT_GRID.read_text()
    assert mv.sweep(text.replace('"short.toml"', json.dumps(str(SHORT_CASE))), progress=False) == rows_jobs1
    g = mv.Grid.from_toml(SHORT_GRID)
    assert len(g) == 6 and [k for k, _ in g.axes] == list(AXES)
    assert g.point(3) == {"train.speed_kmh": 60, "irregularity.seed": 2}
    assert g.case(3).get("train.speed_kmh") == 60
    # A grid pickles through its text and resolved base case.
    back = pickle.loads(pickle.dumps(g))
    assert back.hash == g.hash and len(back) == 6
    assert mv.sweep(back, points=[5, 1], progress=False) == [rows_jobs1[1], rows_jobs1[5]]


def test_as_frame_is_a_dataframe_of_the_rows(rows_jobs1):
    pd = pytest.importorskip("pandas")
    df = mv.sweep(SHORT_GRID, jobs=2, progress=False, as_frame=True)
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(rows_jobs1[0])
    assert df["case_id"].tolist() == [r["case_id"] for r in rows_jobs1]
    col = "deflection_vertical_max_m"
    assert df[col].tolist() == [r[col] for r in rows_jobs1]


def test_a_bad_axis_is_a_case_error_naming_it_before_anything_runs(short_case):
    with pytest.raises(mv.CaseError) as e:
        mv.sweep({"base_case": short_case, "axes": {"train.speed_kmhh": [40]}}, progress=False)
    assert e.value.path == "train.speed_kmhh"
    assert "did you mean" in str(e.value)
    # A value out of range is a failed row (the sweep goes on); the strict
    # check refuses it.
    grid = {"base_case": short_case, "axes": {"train.speed_kmh": [40, -5]}}
    with pytest.raises(mv.CaseError) as e:
        mv.Grid.from_dict(grid).validate()
    assert e.value.path == "train.speed_kmh" and "-5" in str(e.value)
    assert mv.Grid.from_dict(grid).validate(strict=False) == 1
    rows = mv.sweep(grid, progress=False)
    assert [r["status"] for r in rows] == ["ok", "failed"]
    assert "axis `train.speed_kmh` = -5" in rows[1]["error"]
    with pytest.raises(mv.CaseError) as e:
        mv.sweep({"base_case": short_case, "axis": AXES}, progress=False)
    assert e.value.path == "axis" and "did you mean `axes`" in str(e.value)
    with pytest.raises(mv.CaseError) as e:
        mv.sweep({"axes": AXES}, progress=False)
    assert e.value.path == "base_case"
    with pytest.raises(TypeError):
        mv.sweep(42)
    with pytest.raises(ValueError, match="jobs"):
        mv.sweep(SHORT_GRID, jobs=0)
    with pytest.raises(mv.CaseError, match="points"):
        mv.sweep(SHORT_GRID, points=[6], progress=False)


def test_a_failing_case_is_a_row_and_the_sweep_goes_on(short_case):
    # A divergence bound of 1 µm is exceeded by the static deflection
    # itself: the solver reports divergence for that case only.
    rows = mv.sweep(
        {"base_case": short_case, "axes": {"solver.divergence_bound_m": [1e-6, 10.0]}},
        jobs=2,
        progress=False,
    )
    assert [r["status"] for r in rows] == ["failed", "ok"]
    assert "diverge" in rows[0]["error"] and rows[0]["deflection_vertical_max_m"] is None
    assert rows[1]["error"] is None and rows[1]["deflection_vertical_max_m"] > 1e-4


def test_the_gil_is_released_during_a_sweep(short_case):
    grid = {"base_case": short_case.with_overrides({"solver.dt_s": 0.0005}), "axes": {"train.speed_kmh": [40, 60]}}
    ticks, seconds = ticks_during(lambda: mv.sweep(grid, jobs=1, progress=False))
    assert seconds > 0.05
    assert ticks > 100, f"the counting thread made {ticks} steps during a {seconds:.3f} s sweep"


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(), reason="signals need the main thread")
def test_ctrl_c_stops_the_sweep_cleanly(short_case):
    # SIGINT while a long sweep runs on one thread: the running case
    # finishes, no other starts, KeyboardInterrupt is raised long before the
    # whole grid could have run (the signal alone, without the waiting
    # thread's check, would only be seen when the sweep returns).
    base = short_case.with_overrides({"solver.dt_s": 0.0005})
    t0 = time.perf_counter()
    one = mv.sweep({"base_case": base, "axes": {"irregularity.seed": [0]}}, jobs=1, progress=False)
    per_case = time.perf_counter() - t0
    assert one[0]["status"] == "ok"
    n = max(20, int(4.0 / per_case))
    grid = {"base_case": base, "axes": {"irregularity.seed": list(range(n))}}
    after = max(0.3, 2 * per_case)
    bound = after + 2 * per_case + 0.3
    assert n * per_case > 2 * bound  # the whole sweep would take far longer
    timer = threading.Timer(after, os.kill, (os.getpid(), signal.SIGINT))
    # Python keeps SIGINT ignored when it starts with it ignored (a shell's background job, e.g.
    # `.ci/run &`): Ctrl-C's own handler, for this test only
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        t0 = time.perf_counter()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            mv.sweep(grid, jobs=1, progress=False)
        stopped = time.perf_counter() - t0
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    assert stopped < bound, (stopped, per_case, n)
    # The module is usable afterwards.
    assert mv.sweep({"base_case": base, "axes": {"irregularity.seed": [0]}}, jobs=1, progress=False) == one


def test_statistics_equal_the_cli_stats_jsonl_and_numpy(cli, tmp_path, rows_jobs1):
    # The grid's seed axis is its sample axis: one group per speed. The
    # CLI's stats.jsonl is the reference (same core, exact); NumPy's mean,
    # std(ddof=1) and quantile (method "linear") the independent one.
    import numpy as np

    cli_sweep(cli, SHORT_GRID, tmp_path / "out")
    ref = [json.loads(line) for line in (tmp_path / "out" / "stats.jsonl").read_text().splitlines()]
    assert mv.Grid.from_toml(SHORT_GRID).statistics_over == ["irregularity.seed"]
    stats = mv.statistics(SHORT_GRID, rows_jobs1)
    assert stats == ref and [list(s) for s in stats] == [list(r) for r in ref]
    assert [s["train.speed_kmh"] for s in stats] == [40, 60, 80]
    col = next(c for c in rows_jobs1[0] if c.endswith("sperling_vertical"))
    for s in stats:
        x = np.array([r[col] for r in rows_jobs1 if r["train.speed_kmh"] == s["train.speed_kmh"]])
        assert s["n_cases"] == s["n_ok"] == len(x) == 2
        assert s[f"{col}_mean"] == pytest.approx(x.mean(), rel=1e-15)
        assert s[f"{col}_std"] == pytest.approx(x.std(ddof=1), rel=1e-12)
        assert s[f"{col}_p95"] == pytest.approx(np.quantile(x, 0.95), rel=1e-15)
    # A DataFrame of the rows gives the same statistics.
    frame = mv.statistics(SHORT_GRID, mv.sweep(SHORT_GRID, jobs=1, progress=False, as_frame=True))
    assert frame == stats


def test_progress_callback_counts_every_case_on_the_calling_thread(rows_jobs1):
    calls = []
    caller = threading.get_ident()

    def progress(done, total):
        assert threading.get_ident() == caller
        calls.append((done, total))

    rows = mv.sweep(SHORT_GRID, jobs=2, progress=progress)
    assert rows == rows_jobs1  # the callback changes nothing
    assert calls and calls[-1] == (6, 6)
    dones = [d for d, _ in calls]
    assert dones == sorted(set(dones)), calls  # increasing, no repeats
    assert all(t == 6 for _, t in calls)


class FakeTqdm:
    """What the documented tqdm idiom uses: ``n`` and ``update(k)``."""

    def __init__(self, total):
        self.total, self.n = total, 0

    def update(self, k):
        self.n += k


def test_tqdm_idiom_of_the_docs_reaches_the_total():
    grid = mv.Grid.from_toml(SHORT_GRID)
    bar = FakeTqdm(total=len(grid))
    mv.sweep(grid, progress=lambda done, total: bar.update(done - bar.n))
    assert bar.n == bar.total == 6


def test_an_exception_in_the_callback_stops_the_sweep():
    def boom(done, total):
        raise ValueError("stop here")

    with pytest.raises(ValueError, match="stop here"):
        mv.sweep(SHORT_GRID, jobs=1, progress=boom)


def test_progress_true_prints_plain_lines_when_stderr_is_not_a_terminal(tmp_path):
    script = (
        "import monorail_vbi as mv, sys\n"
        f"mv.sweep({str(SHORT_GRID)!r}, jobs=1, progress=True)\n"
    )
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    lines = [l for l in p.stderr.splitlines() if l.startswith("sweep: ")]
    assert lines[-1].startswith("sweep: 6/6 cases (100 %), elapsed "), p.stderr
    assert "\r" not in p.stderr and "\x1b" not in p.stderr
