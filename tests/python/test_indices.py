"""monorail_vbi.sperling and iso2631 on user arrays, and comfort_csv on a file.

References: Sperling's closed form for one sinusoid, W = 0.896 (A³ F(f)/f)^0.1
with A in cm/s² (seed 001 eq 9, F(f) of seed 001 Table 6), to 1e-9; the
ISO 2631-1:1997 Table 3 weighting factors for a_w of a sinusoid, to 2 %
(the standard's 3-digit table and the start transient of a filter from rest,
as tests/indices/iso2631.rs); and the engine's own summary, which must be
reproduced exactly from the recorded histories."""

import json
import math
import subprocess

import numpy as np
import pytest

import monorail_vbi as mv


def sine(a, f, fs, t_s):
    i = np.arange(round(t_s * fs))
    return a * np.sin(2 * np.pi * f * i / fs)


def f_correction(f, direction):
    # Seed 001 Table 6 / seed 003 Table 4.
    fa, ca, fb, cb = (5.9, 0.325, 20.0, 400.0) if direction == "vertical" else (5.4, 0.8, 26.0, 650.0)
    if f <= 0.5:
        return 0.0
    if f <= fa:
        return ca * f * f
    if f <= fb:
        return cb / (f * f)
    return 1.0


@pytest.mark.parametrize("direction", ["vertical", "lateral"])
@pytest.mark.parametrize("f", [1.5, 4.0, 8.0, 30.0])
def test_sperling_of_a_sinusoid_is_the_closed_form(direction, f):
    # 10 s at 200 Hz: every f here is on a bin of the spectrum (df = 0.1 Hz).
    a = 0.3
    r = mv.sperling(sine(a, f, 200.0, 10.0), 200.0, direction)
    hand = 0.896 * ((a * 100) ** 3 * f_correction(f, direction) / f) ** 0.1
    assert r.w == pytest.approx(hand, rel=1e-9)
    assert r.direction == direction
    assert r.dominant_frequency_hz == pytest.approx(f, rel=1e-12)
    assert r.segments == [r.w] and r.df_hz == pytest.approx(0.1)
    assert isinstance(r, mv.SperlingIndex)


@pytest.mark.parametrize(
    "weighting, f, factor",
    [("Wk", 1.0, 0.482), ("Wk", 5.0, 1.039), ("Wk", 16.0, 0.768), ("Wd", 1.0, 1.011), ("Wd", 8.0, 0.253)],
)
def test_iso2631_weighted_rms_of_a_sinusoid_matches_table_3(weighting, f, factor):
    a = 0.8
    r = mv.iso2631(sine(a, f, 500.0, 60.0), 500.0, weighting)
    assert r.a_w_mps2 == pytest.approx(a / math.sqrt(2) * factor, rel=0.02)
    assert r.weighting == weighting
    assert r.duration_s == pytest.approx(60.0)
    assert r.mtvv_mps2 is not None and r.basic_method_adequate
    assert isinstance(r, mv.Iso2631Result)


def test_inputs_other_than_float64_arrays_are_converted():
    x = sine(0.3, 4.0, 200.0, 10.0)
    ref = mv.sperling(x, 200.0, "vertical")
    assert mv.sperling(list(x), 200, "vertical") == ref
    assert mv.sperling(x[::-1][::-1], 200.0, "vertical") == ref  # a strided view
    r32 = mv.iso2631(x.astype(np.float32), 200.0, "Wk")
    assert r32.a_w_mps2 == pytest.approx(mv.iso2631(x, 200.0, "Wk").a_w_mps2, rel=1e-6)


@pytest.mark.parametrize("car_window", ["bridge", "record"])
def test_indices_of_recorded_histories_equal_the_summary(short_case, car_window):
    # The engine judges the body-centre acceleration with the same functions,
    # over the car's window (docs/outputs.md): Sperling of the window's
    # samples, ISO 2631 of the whole weighted record taken over the window.
    r = mv.run(short_case.with_overrides({"output.car_window": car_window}))
    car = r.car("car0")
    fs = 1.0 / r.sample_dt_s
    s = r.indices["cars"][0]
    w = car.window
    n = len(r.time_s)
    assert (w.start, w.stop) == (0, n) if car_window == "record" else 0 < w.start < w.stop < n
    az = car.body_acc_vertical_mps2[:, 0]
    ay = car.body_acc_lateral_mps2[:, 0]
    assert mv.sperling(az[w], fs, "vertical").w == s["sperling_vertical"]
    assert mv.sperling(ay[w], fs, "lateral").w == s["sperling_lateral"]
    assert mv.iso2631(az, fs, "Wk", window=w).a_w_mps2 == s["iso2631_vertical_weighted_rms_mps2"]
    assert mv.iso2631(ay, fs, "Wd", window=w).a_w_mps2 == s["iso2631_lateral_weighted_rms_mps2"]
    assert mv.iso2631(az, fs, "Wk", window=w).vdv_m_per_s1_75 == s["iso2631_vertical_vdv_m_per_s1_75"]


def test_iso2631_window_weights_the_whole_record():
    # A 2 Hz tone judged over its second half: the whole record is weighted,
    # so the window's a_w is the steady-state value (that of the full record
    # to 1 %: a 20 s record, 0.56 s filter transient), and a window of the
    # whole record is the plain evaluation, exactly.
    fs = 100.0
    a = sine(0.5, 2.0, fs, 20.0)
    full = mv.iso2631(a, fs, "Wk")
    assert mv.iso2631(a, fs, "Wk", window=slice(None)).a_w_mps2 == full.a_w_mps2
    half = mv.iso2631(a, fs, "Wk", window=slice(len(a) // 2, None))
    assert abs(half.a_w_mps2 / full.a_w_mps2 - 1) < 0.01
    for bad in (slice(5, 5), slice(0, None, 2), slice(len(a) + 10, len(a) + 20)):
        with pytest.raises(ValueError, match="window"):
            mv.iso2631(a, fs, "Wk", window=bad)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: mv.sperling([0.1, 0.2], 100.0, "vertical"), "samples"),
        (lambda: mv.sperling([0.1, np.nan, 0.2, 0.1, 0.3], 100.0, "vertical"), "not a finite number"),
        (lambda: mv.sperling(np.ones(100), -5.0, "vertical"), "sampling rate"),
        (lambda: mv.sperling(np.ones(100), 100.0, "up"), "direction"),
        (lambda: mv.sperling(np.ones((10, 10)), 100.0, "vertical"), "1-D"),
        (lambda: mv.iso2631([], 100.0, "Wk"), "samples"),
        (lambda: mv.iso2631(np.ones(100), 100.0, "Wz"), "weighting"),
        (lambda: mv.iso2631([0.0, np.inf], 100.0, "Wk"), "not a finite number"),
    ],
    ids=["short", "nan", "rate", "direction", "2d", "empty", "weighting", "inf"],
)
def test_bad_signals_raise_value_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_comfort_csv_is_the_cli_comfort_and_the_array_indices(tmp_path, cli):
    # Two tones at 100 Hz for 20 s, written with repr so the file holds the
    # samples exactly. References: `monorail-vbi comfort --json` on the same
    # file (exact), and sperling/iso2631 of the same arrays at the rate found
    # from the time column (exact: the same code on the same numbers).
    fs = 100.0
    a, b = sine(0.3, 2.0, fs, 20.0), sine(0.2, 8.0, fs, 20.0)
    lines = ['time_s,"car 1",car2'] + [f"{i / fs!r},{float(x)!r},{float(y)!r}" for i, (x, y) in enumerate(zip(a, b))]
    path = tmp_path / "ride.csv"
    path.write_text("\n".join(lines) + "\n")
    c = mv.comfort_csv(path, "lateral")
    assert isinstance(c, mv.ComfortCsv) and c.fs_hz == pytest.approx(fs, rel=1e-12)
    assert [col.column for col in c.columns] == ["car 1", "car2"]
    out = subprocess.run(
        [str(cli), "comfort", str(path), "--direction", "lateral", "--json"], capture_output=True, text=True, check=True
    )
    assert [mv.ComfortColumn(**r) for r in json.loads(out.stdout)] == c.columns
    for col, acc in zip(c.columns, (a, b)):
        assert col.sperling_w == mv.sperling(acc, c.fs_hz, "lateral").w
        iso = mv.iso2631(acc, c.fs_hz, "Wd")
        assert (col.iso2631_weighted_rms_mps2, col.crest_factor) == (iso.a_w_mps2, iso.crest_factor)
        assert (col.vdv_m_per_s1_75, col.max_abs_mps2) == (iso.vdv_m_per_s1_75, iso.max_abs_mps2)


def test_comfort_csv_names_the_bad_field(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("time_s,a\n0,1\n0.1,abc\n0.2,1\n")
    with pytest.raises(mv.CaseError) as e:
        mv.comfort_csv(path)
    assert e.value.path == "a (line 3)" and "finite number" in str(e.value)
    with pytest.raises(ValueError):
        mv.comfort_csv(path, "sideways")
