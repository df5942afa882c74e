"""monorail_vbi.run against the CLI: the same case gives the same
summary.json byte for byte and the same MCAP bytes (reference: the
`monorail-vbi run` binary, the same core behind another shell; exact), the
documented shapes and dtypes, access by name, pandas, the GIL released."""

import json
import subprocess
import threading
import time

import numpy as np
import pytest
from conftest import CASES, SHORT_CASE

import monorail_vbi as mv


def cli_run(cli, case_path, out_dir, *sets, mcap="none"):
    args = [str(cli), "run", str(case_path), "--out", str(out_dir), "--mcap", mcap]
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return (out_dir / "summary.json").read_text()


@pytest.fixture(scope="module")
def short_result(short_case):
    return mv.run(short_case)


def test_run_equals_the_cli_summary_json_exactly(cli, tmp_path, short_result):
    text = cli_run(cli, SHORT_CASE, tmp_path)
    assert short_result.summary_json == text
    assert short_result.indices == json.loads(text)


def test_run_with_overrides_equals_cli_set(cli, tmp_path, short_case):
    text = cli_run(cli, SHORT_CASE, tmp_path, "train.speed_kmh=45", "solver.fidelity=sprung-mass")
    r = mv.run(short_case.with_overrides({"train.speed_kmh": 45, "solver.fidelity": "sprung-mass"}))
    assert r.summary_json == text
    assert r.fidelity == "sprung-mass"


def test_run_of_the_chongqing_case_equals_the_cli(cli, tmp_path):
    # The shipped case: 3 x 22 m, two beams, piers, 4 cars, AAR class 6.
    path = CASES / "chongqing-pc-22m.toml"
    text = cli_run(cli, path, tmp_path)
    r = mv.run(path)
    assert r.summary_json == text
    assert len(r.cars) == 4 and len(r.points) == 2 * 3 * 5


def test_run_accepts_a_path(short_result):
    assert mv.run(str(SHORT_CASE)).summary_json == short_result.summary_json


def test_write_mcap_equals_the_cli_log(cli, tmp_path, short_result):
    cli_run(cli, SHORT_CASE, tmp_path / "cli", mcap="full")
    log = short_result.write_mcap(tmp_path / "py.mcap")
    assert (tmp_path / "py.mcap").read_bytes() == (tmp_path / "cli" / "run.mcap").read_bytes()
    assert log["bytes"] == (tmp_path / "py.mcap").stat().st_size
    assert log["messages_per_topic"]["/indices"] == 1
    small = short_result.write_mcap(tmp_path / "small.mcap", level="summary")
    assert small["message_count"] < log["message_count"]
    # Both files pass the independent reader's checks (Python mcap and
    # jsonschema, as the samples of cargo test do).
    from test_mcap_samples import CHECKS

    for path in (tmp_path / "py.mcap", tmp_path / "small.mcap"):
        for check in CHECKS:
            check(path)
    with pytest.raises(ValueError, match="level"):
        short_result.write_mcap(tmp_path / "x.mcap", level="everything")


def test_arrays_have_the_documented_shapes_and_dtypes(short_result):
    r = short_result
    n = len(r.time_s)
    assert n > 100
    for a in (r.time_s, r.position_m, r.speed_mps):
        assert a.dtype == np.float64 and a.shape == (n,)
    assert np.all(np.diff(r.time_s) > 0)
    np.testing.assert_allclose(np.diff(r.time_s), r.sample_dt_s, rtol=1e-9)
    np.testing.assert_allclose(r.speed_mps, 60 / 3.6, rtol=1e-12)
    assert r.n_steps == r.indices["n_steps"] and r.dt_s == r.indices["dt_s"]
    # Points: 5 per span (start, q1, mid, q3, end), 8 histories each.
    assert [p.name for p in r.points] == ["s0-start", "s0-q1", "s0-mid", "s0-q3", "s0-end"]
    for p in r.points:
        for q in mv.POINT_QUANTITIES:
            a = getattr(p, q)
            assert a.dtype == np.float64 and a.shape == (n,), q
    mid = r.point("s0-mid")
    assert mid.role == "mid" and mid.x_m == 11.0
    # The summary's peaks are those of the arrays.
    ps = next(p for p in r.indices["points"] if p["point"] == "s0-mid")
    assert ps["disp_vertical_max_abs_m"] == np.abs(mid.disp_vertical_m).max()
    # Cars: (n_samples, n_channels), one column per name.
    (car,) = r.cars
    assert car is r.car("car0")
    for arr, names in [
        (car.dof_disp, car.dof_names),
        (car.dof_acc, car.dof_names),
        (car.body_acc_vertical_mps2, car.body_point_names),
        (car.body_acc_lateral_mps2, car.body_point_names),
        (car.tyre_force_n, car.tyre_names),
    ]:
        assert arr.dtype == np.float64 and arr.shape == (n, len(names)) and arr.flags.c_contiguous
    assert len(car.dof_names) == 13  # seed 003: 13-DOF single-axle car
    assert car.body_point_names[0] == "centre"
    cs = r.indices["cars"][0]
    # The car indices are judged while the car is on the bridge
    # (output.car_window = "bridge"): a strict part of the record here.
    w = car.window
    assert 0 < w.start < w.stop < n and w.stop - w.start == cs["window"]["samples"]
    assert r.time_s[w.start] == cs["window"]["t_start_s"] and r.time_s[w.stop - 1] == cs["window"]["t_end_s"]
    assert cs["body_acc_vertical_max_abs_mps2"] == np.abs(car.body_acc_vertical_mps2[w, 0]).max()
    assert cs["tyre_force_min_n"] == car.tyre_force_n[w].min()
    np.testing.assert_array_equal(car.dof("body.z"), car.dof_disp[:, car.dof_names.index("body.z")])
    # Statics: positions x points.
    st = r.statics
    m = len(st["position_m"])
    assert st["disp_vertical_m"].shape == (m, len(r.points))
    assert st["disp_vertical_max_abs_m"].shape == (len(r.points),)
    assert ps["static_disp_vertical_max_abs_m"] == st["disp_vertical_max_abs_m"][2]


def test_histories_by_name_and_as_a_dataframe(short_result):
    r = short_result
    names = r.names()
    assert names[:3] == ["time_s", "position_m", "speed_mps"]
    assert len(names) == len(set(names))
    np.testing.assert_array_equal(r["bridge/0/s0-mid/acc_vertical_mps2"], r.point("s0-mid").acc_vertical_mps2)
    np.testing.assert_array_equal(r["vehicle/car0/tyre/running_front_left/force_n"], r.car("car0").tyre_force_n[:, 0])
    np.testing.assert_array_equal(
        r["vehicle/car0/body/centre/acc_vertical_mps2"], r.car("car0").body_acc_vertical_mps2[:, 0]
    )
    assert r["vehicle/car0/dof/body.z/acc"].shape == r.time_s.shape
    with pytest.raises(KeyError, match="names"):
        r["bridge/0/nowhere/disp_vertical_m"]
    with pytest.raises(KeyError):
        r.point("s9-mid")
    with pytest.raises(KeyError):
        r.car("car7")
    pd = pytest.importorskip("pandas")
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert df.index.name == "time_s" and list(df.columns) == names[1:]
    assert df.shape == (len(r.time_s), len(names) - 1)
    np.testing.assert_array_equal(df.index.to_numpy(), r.time_s)
    np.testing.assert_array_equal(df["bridge/0/s0-mid/disp_vertical_m"].to_numpy(), r.point("s0-mid").disp_vertical_m)


def test_run_needs_a_train(tmp_path):
    text = SHORT_CASE.read_text().split("[train]")[0]
    case = mv.Case.from_toml_str(text, label="no-train.toml", base_dir=SHORT_CASE.parent)
    with pytest.raises(mv.CaseError) as e:
        mv.run(case)
    assert "train" in str(e.value)


def test_run_rejects_other_types():
    with pytest.raises(TypeError):
        mv.run(42)


def ticks_during(call):
    """Runs `call` in the main thread while another thread counts; returns
    the counter's ticks in the middle 80 % of the call's wall time."""
    stamps, stop = [], threading.Event()

    def count():
        while not stop.is_set():
            stamps.append(time.perf_counter())

    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.02)
    t0 = time.perf_counter()
    call()
    t1 = time.perf_counter()
    stop.set()
    t.join()
    lo, hi = t0 + 0.1 * (t1 - t0), t1 - 0.1 * (t1 - t0)
    return sum(lo < s < hi for s in stamps), t1 - t0


def test_the_gil_is_released_during_run(short_case):
    # A finer step makes the run last long enough to see the other thread.
    case = short_case.with_overrides({"solver.dt_s": 0.0002})
    ticks, seconds = ticks_during(lambda: mv.run(case))
    assert seconds > 0.05
    assert ticks > 100, f"the counting thread made {ticks} steps during a {seconds:.3f} s run"


def test_the_gil_test_detects_a_held_gil():
    # Self-test: sorting a large list in C holds the GIL throughout, and the
    # same measurement then sees (almost) no ticks.
    data = list(np.random.default_rng(1).random(1_000_000))
    ticks, seconds = ticks_during(lambda: sorted(data))
    assert seconds > 0.05
    assert ticks < 10


def test_every_history_name_carries_its_unit(short_result):
    r = short_result
    units = ("_s", "_m", "_mps", "_mps2", "_rad", "_radps2", "_n")
    for name in r.names():
        assert name.endswith(units), name
    car = r.car("car0")
    j = car.dof_names.index("body.z")
    np.testing.assert_array_equal(r["vehicle/car0/dof/body.z/disp_m"], car.dof_disp[:, j])
    np.testing.assert_array_equal(r["vehicle/car0/dof/body.z/acc_mps2"], car.dof_acc[:, j])
    roll = car.dof_names.index("body.roll")
    np.testing.assert_array_equal(r["vehicle/car0/dof/body.roll/disp_rad"], car.dof_disp[:, roll])
    # The names before units were added still work, with a warning.
    with pytest.warns(DeprecationWarning, match="acc_mps2"):
        old = r["vehicle/car0/dof/body.z/acc"]
    np.testing.assert_array_equal(old, car.dof_acc[:, j])
    assert "vehicle/car0/dof/body.z/acc" not in r.names()
