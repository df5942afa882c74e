"""`monorail_vbi.envelope`: the same search as `monorail-vbi envelope` (the
CLI's envelope.jsonl is the reference, exact), Monte Carlo criteria, the
output directory and resume, and bad searches."""

import json
import subprocess

import pytest

import monorail_vbi as mv
from conftest import SHORT_CASE

#: Three seeds (the sample axis) of the short case: one Monte Carlo variant.
SEEDS = {"base_case": str(SHORT_CASE), "axes": {"irregularity.seed": [1, 2, 3]}}
GRID_TOML = f'base_case = "{SHORT_CASE}"\n[axes]\nirregularity.seed = [1, 2, 3]\n'


def cli_envelope(cli, grid_path, out, *extra):
    args = [str(cli), "envelope", str(grid_path), "--search", "train.speed_kmh=20..120",
            "--step", "25", "--tolerance", "5", "--out", str(out), *extra]
    p = subprocess.run(args, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return [json.loads(line) for line in (out / "envelope.jsonl").read_text().splitlines()]


def test_rows_equal_the_cli_envelope_jsonl(cli, tmp_path):
    grid_path = tmp_path / "grid.toml"
    grid_path.write_text(GRID_TOML)
    ref = cli_envelope(cli, grid_path, tmp_path / "cli", "--quantile", "0.9")
    rows = mv.envelope(SEEDS, "train.speed_kmh", (20, 120), step=25, tolerance=5, quantile=0.9, jobs=1)
    assert rows == ref and [list(r) for r in rows] == [list(r) for r in ref]
    assert all(r["samples"] == 3 and r["criterion"] == "p90" for r in rows)
    assert all(r["status"] in ("ok", "none-passes") for r in rows)
    # The confidence that the interpolated 90 % value of 3 samples bounds
    # the true one: P(Bin(3, 0.9) <= floor(2 * 0.9) = 1) = 0.028.
    assert rows[0]["confidence"] == pytest.approx(1 - 0.9**3 - 3 * 0.9**2 * 0.1, rel=1e-12)
    frame = mv.envelope(SEEDS, "train.speed_kmh", (20, 120), step=25, tolerance=5, quantile=0.9, as_frame=True)
    assert list(frame.columns) == list(ref[0])
    assert len(frame) == len(ref)


def test_out_writes_the_files_and_resume_reads_the_journal(tmp_path):
    out = tmp_path / "env"
    kw = dict(step=25, tolerance=5, jobs=2, out=out)
    first = mv.envelope(SEEDS, "train.speed_kmh", (20, 120), **kw)
    assert (out / "envelope.csv").is_file() and (out / "envelope.journal.jsonl").is_file()
    with pytest.raises(OSError, match="--resume"):
        mv.envelope(SEEDS, "train.speed_kmh", (20, 120), **kw)
    assert mv.envelope(SEEDS, "train.speed_kmh", (20, 120), resume=True, **kw) == first


def test_bad_searches_raise_before_anything_runs(tmp_path):
    with pytest.raises(ValueError, match="empty"):
        mv.envelope(SEEDS, "train.speed_kmh", (120, 20))
    with pytest.raises(mv.CaseError, match="axis of the grid"):
        mv.envelope(SEEDS, "irregularity.seed", (1, 5))
    with pytest.raises(mv.CaseError, match="did you mean"):
        mv.envelope(SEEDS, "train.speed_kmhh", (20, 120))
    with pytest.raises(mv.CaseError, match="at least 59 samples"):
        mv.envelope(SEEDS, "train.speed_kmh", (20, 120), confidence=0.95)
    single = {"base_case": str(SHORT_CASE), "axes": {"train.speed_kmh": [40]}}
    with pytest.raises(mv.CaseError, match="sample axis"):
        mv.envelope(single, "damping.ratio", (0.01, 0.05), quantile=0.9)
