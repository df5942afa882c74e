"""python -m monorail_vbi.report on a small real sweep (the CLI's results
of tests/python/cases/speeds.toml: 3 speeds x 2 seeds of the short case,
with MCAP summaries, so the limits are read from the cases): the HTML page
names only images that exist and are not empty, both formats are written,
the page needs nothing from the network, the published points and trends
of a papers directory appear; bad input (not a results directory, no rows,
a malformed published-points file) is a clear error with exit status 2."""

import html.parser
import json
import os
import re
import shutil
import subprocess
import sys

import pytest
from conftest import ROOT, SHORT_GRID

from monorail_vbi import report


class Refs(html.parser.HTMLParser):
    """Every src/href of the page."""

    def __init__(self):
        super().__init__()
        self.src, self.href = [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "src" in a:
            self.src.append(a["src"])
        if tag == "a" and "href" in a:
            self.href.append(a["href"])
        if tag in ("script", "link"):
            raise AssertionError(f"the page loads a {tag}: {attrs}")


def linked_files(report_dir, page):
    """The page's images and local links, each asserted to be a file of the report that is not
    empty; returns (images, local links)."""
    refs = Refs()
    refs.feed(page)
    local = [h for h in refs.href if not h.startswith("#")]
    for name in refs.src + local:
        f = report_dir / name
        assert f.is_file() and f.stat().st_size > 1000, name
    return refs.src, local


@pytest.fixture(scope="module")
def sweep_dir(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "short-speeds"
    p = subprocess.run([str(cli), "sweep", str(SHORT_GRID), "--out", str(out), "--quiet", "--jobs", "2"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return out


@pytest.fixture(scope="module")
def papers(tmp_path_factory):
    d = tmp_path_factory.mktemp("papers")
    (d / "short-speeds.paper.csv").write_text(
        "# a test paper\nx,series,column,value,kind,source\n"
        "80,,deflection_vertical_max_m,0.002,point,Test Table 1\n")
    (d / "trends.csv").write_text(
        "grid,series,column,direction,x_min,x_max,source\n"
        "short-speeds,,deck_acc_vertical_max_mps2,rises,,,physics\n")
    return d


def run_module(*args):
    return subprocess.run([sys.executable, "-m", "monorail_vbi.report", *map(str, args)],
                          capture_output=True, text=True)


@pytest.fixture(scope="module")
def first_report(sweep_dir, papers, tmp_path_factory):
    out = tmp_path_factory.mktemp("first") / "report"
    p = run_module(sweep_dir, "--out", out, "--papers", papers, "--note", "a reduced test run")
    assert p.returncode == 0, p.stderr
    return out


def test_the_page_names_only_images_that_exist_and_are_not_empty(first_report):
    out = first_report
    page = (out / "index.html").read_text()
    src, local = linked_files(out, page)
    assert src == ["short-speeds.png"]
    assert local == ["short-speeds.svg"]
    for name in src + local:
        assert not name.startswith(("http:", "https:", "//", "/"))
    assert (out / "short-speeds.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "<svg" in (out / "short-speeds.svg").read_text()[:2000]
    assert "http://" not in page and "https://" not in page
    assert "a reduced test run" in page
    # the published point is compared (paper 2 mm) and the trend checked
    assert "Test Table 1" in page and "2 mm" in page
    md = (out / "comparison.md").read_text()
    assert "| deck acceleration, vertical |  | rises | rises:" in md


def test_one_legend_for_the_figure(first_report):
    # a legend in each of the ten panels covered their curves: one figure legend names each series,
    # the code limit and the published point once (the SVG keeps text as text)
    svg = (first_report / "short-speeds.svg").read_text()
    for entry in ("ours: median, 5–95 %", "code limit", "paper"):
        assert svg.count(f">{entry}</text>") == 1, entry


def test_limits_come_from_the_cases_mcap(sweep_dir):
    st = report.load_study(str(sweep_dir))
    assert st.x_key == "train.speed_kmh" and st.samples == 2
    lim = next(iter(st.limits.values()))
    assert lim["bridge_vertical_acceleration"] == 3.5
    # L/800 of the short case's 22 m span
    assert lim["bridge_vertical_deflection"] == pytest.approx(22.0 / 800)
    # medians equal stats.csv's p50
    stats = report._read_csv(str(sweep_dir / "stats.csv"))
    med = {float(r["train.speed_kmh"]): float(r["deck_acc_vertical_max_mps2_p50"]) for r in stats}
    for (x, _), v in st.points.items():
        assert v["deck_acc_vertical_max_mps2"][0] == med[x]


def test_not_a_results_directory_is_exit_2(tmp_path):
    p = run_module(tmp_path, "--out", tmp_path / "r")
    assert p.returncode == 2
    assert "not a sweep's results directory" in p.stderr and str(tmp_path) in p.stderr
    assert not (tmp_path / "r" / "index.html").exists()
    p = run_module(tmp_path / "missing", "--out", tmp_path / "r")
    assert p.returncode == 2 and "not a directory" in p.stderr


def test_no_ok_rows_and_a_bad_paper_file_are_exit_2(sweep_dir, tmp_path):
    d = tmp_path / "empty"
    d.mkdir()
    (d / "manifest.json").write_text(json.dumps({"grid": {"axes": []}}))
    (d / "results.csv").write_text("case_id,status\n0000-x,failed\n")
    p = run_module(d)
    assert p.returncode == 2 and "no case with status ok" in p.stderr
    bad = tmp_path / "papers"
    bad.mkdir()
    (bad / "short-speeds.paper.csv").write_text("x,series,column,value,kind,source\n80,,sperling_vertical_max,n/a,point,T\n")
    p = run_module(sweep_dir, "--out", tmp_path / "r", "--papers", bad)
    assert p.returncode == 2 and "short-speeds.paper.csv" in p.stderr and "'n/a'" in p.stderr


def sweep_of_short(cli, tmp_path, name, title, axes):
    """The CLI's sweep of a grid over the short case with these `[axes]` lines, into tmp_path/name."""
    grid = tmp_path / f"{name}.toml"
    grid.write_text(f'base_case = "{SHORT_GRID.parent / "short.toml"}"\ntitle = "{title}"\n[axes]\n{axes}')
    out = tmp_path / name
    p = subprocess.run([str(cli), "sweep", str(grid), "--out", str(out), "--quiet", "--jobs", "2"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return out


def test_a_fidelity_map_and_an_update_keep_the_other_studies(cli, first_report, tmp_path):
    # a fidelity axis beside a second series axis (the AAR class here): one line per (class,
    # fidelity), the error table per class against its multibody run; 12 cases of milliseconds
    fid = sweep_of_short(cli, tmp_path, "short-speeds-fidelity", "fidelity map",
                         "train.speed_kmh = [40, 80]\nirregularity.class = [5, 6]\n"
                         'solver.fidelity = ["multibody", "decoupled", "force"]\n')
    st = report.load_study(str(fid))
    assert st.x_key == "train.speed_kmh" and st.fidelity_key == "solver.fidelity"
    assert st.series_key == "irregularity.class" and len(st.series()) == 6
    head, rows = report.fidelity_errors(st)
    assert head[:3] == ["index", "class", "fidelity"] and head[-1] == "largest |error|"
    defl = [r for r in rows if r[0] == "vertical deflection"]
    assert {(r[1], r[2]) for r in defl} == {(s, f) for s in ("5", "6") for f in ("decoupled", "force")}
    # each cell is the relative error against the multibody run of the same point and class
    ref = st.points[(40.0, "5, fidelity = multibody")]["deflection_vertical_max_m"][0]
    v = st.points[(40.0, "5, fidelity = force")]["deflection_vertical_max_m"][0]
    row = next(r for r in defl if r[1:3] == ["5", "force"])
    assert row[3] == f"{(v - ref) / ref:+.0%}"
    # the report of the speed study, then the fidelity map alone with --update: both sections,
    # both notes (each figure costs seconds: the speed study's is the other test's)
    out = tmp_path / "report"
    shutil.copytree(first_report, out)
    p = run_module(fid, "--out", out, "--update", "--note", "second")
    assert p.returncode == 0, p.stderr
    page = (out / "index.html").read_text()
    refs = Refs()
    refs.feed(page)
    assert refs.src == ["short-speeds.png", "short-speeds-fidelity.png"]
    assert "a reduced test run" in page and "second" in page and "largest |error|" in page
    assert "Test Table 1" in page  # the kept section's comparison
    md = (out / "comparison.md").read_text()
    assert md.count("#### short-speeds\n") == 1 and md.count("#### short-speeds-fidelity\n") == 1
    assert md.startswith("a reduced test run\n\nsecond\n\n")


def test_a_one_point_fidelity_map_has_its_error_table_and_names_its_study(cli, tmp_path):
    # a study of one point (one of seed 001's roughness kinds): the fidelity is the map's only axis
    # and so its x axis; the table still gives each cheaper fidelity's error against the multibody
    # run, and the section says which study it maps (3 cases of milliseconds)
    papers = tmp_path / "papers"
    papers.mkdir()
    (papers / "short-point.toml").write_text("# A one-point test study.\n")
    fid = sweep_of_short(cli, tmp_path, "short-point-fidelity", "one-point map",
                         'solver.fidelity = ["multibody", "decoupled", "force"]\n')
    st = report.load_study(str(fid))
    assert st.x_key == "solver.fidelity" and st.fidelity_key is None
    head, rows = report.fidelity_errors(st)
    assert head == ["index", "fidelity", "the one point", "largest |error|"]
    defl = {r[1]: r for r in rows if r[0] == "vertical deflection"}
    assert set(defl) == {"decoupled", "force"}
    ref = st.points[("multibody", "")]["deflection_vertical_max_m"][0]
    v = st.points[("force", "")]["deflection_vertical_max_m"][0]
    assert defl["force"][2] == f"{(v - ref) / ref:+.0%}" and defl["force"][3] == f"{abs(v - ref) / ref:.0%}"
    # the vehicle indices have no force row (a moving force has no car)
    assert {r[1] for r in rows if r[0] == "Sperling index, vertical"} == {"decoupled"}
    out = tmp_path / "report"
    p = run_module(fid, "--out", out, "--papers", papers)
    assert p.returncode == 0, p.stderr
    page = (out / "index.html").read_text()
    assert "The study short-point at solver.fidelity" in page and "<p class=desc>.</p>" not in page
    assert "largest |error|" in page


def test_the_committed_report_and_validation_page_name_only_images_that_exist():
    # docs/report/ is committed (the seed studies, scripts/reproduce.sh): its page and
    # docs/validation.md link only figures that are there, and every study figure has both formats
    docs = ROOT / "docs"
    src, _ = linked_files(docs / "report", (docs / "report" / "index.html").read_text())
    assert src, "the committed report draws no figure"
    for png in src:
        assert (docs / "report" / png).with_suffix(".svg").is_file(), png
    for md in ("validation.md", "report/comparison.md"):
        links = re.findall(r"!\[[^\]]*\]\((report/[^)]+)\)", (docs / md).read_text())
        assert links, md
        for link in links:
            assert (docs / link).is_file(), f"{md}: {link}"

