"""The seed-study report: index-against-parameter figures of one or more
sweeps, with the code limits, Monte Carlo bands and the papers' published
points, and a one-page HTML index that opens offline.

    python -m monorail_vbi.report RESULTS_DIR [RESULTS_DIR ...] [--out DIR]
        [--papers cases/studies] [--note TEXT] [--update]

For each results directory (what ``monorail-vbi sweep`` writes:
``manifest.json``, ``results.csv`` and, for a Monte Carlo grid,
``stats.csv``) one figure of the headline indices against the grid's
varying axis (the first of its non-sample axes with more than one value; a
second one draws one line per value). Where the sweep has samples per point
(``stats.csv``) the line is the median and the band the 5-95 % range; the
code limit of each index (read from the cases' MCAP ``indices`` metadata, so
a case's own limits and L/800 of its span are drawn) is a dashed red line.
Sweeps of one point each whose names share their first two words
(``seed001-irregularity-aar6``, ``seed001-irregularity-iso-b``) are drawn
together, one category per sweep (the rest of the name).

A sweep with a ``solver.fidelity`` axis (a fidelity map: ``scripts/reproduce.sh
--fidelity``, ``cases/studies/seed001-speed-fidelity.toml``) draws one line per
fidelity (multibody solid, decoupled dashed, force dotted; one colour per value
of the other series axis) and gets a table of the error of each cheaper
fidelity's median against the coupled (``multibody``) one, per point, with the
largest magnitude over the points. The map of a one-point study (the fidelity
its only axis) is drawn against the fidelity, its table at that one point.

With ``--update`` the sections of a report already in ``--out`` whose
studies are not among the results directories are kept, with its notes, so a
rerun of some studies replaces their sections only. Sections are in the order
of the study names.

With ``--papers DIR`` the published points of ``DIR/<study>.paper.csv`` are
overlaid and compared (paper, ours, relative difference), and the trend
directions of ``DIR/trends.csv`` are checked against our medians; the grid's
header comment (``DIR/<study>.toml``) is quoted as the study's description.

Writes ``DIR/<study>.png``, ``.svg``, ``index.html`` (relative image links:
the directory opens offline, no script, no CDN) and ``comparison.md`` (the
same tables in Markdown, for docs/validation.md). Exit status 2 with a
message naming the path on bad input (not a results directory, no rows).

Needs matplotlib and, for the limit lines, the ``mcap`` reader
(``pip install ".[report]"``); it does not need the compiled extension.
"""

from __future__ import annotations

import argparse
import csv
import html
import json
import math
import os
import re
import sys
import textwrap
from typing import Dict, List, Optional, Sequence, Tuple

__all__ = ["build", "load_study", "main", "ReportError", "Study", "INDICES"]


class ReportError(Exception):
    """Bad input to the report (a path that is not a sweep's results, a
    malformed published-points file); the CLI prints it and exits with 2."""


# (results column, label, unit shown, scale from SI to the unit shown, index kind of the MCAP rows)
INDICES: List[Tuple[str, str, str, float, Optional[str]]] = [
    ("deflection_vertical_max_m", "vertical deflection", "mm", 1e3, "bridge_vertical_deflection"),
    ("deflection_lateral_max_m", "lateral deflection", "mm", 1e3, "bridge_lateral_deflection"),
    ("deck_acc_vertical_max_mps2", "deck acceleration, vertical", "m/s²", 1.0, "bridge_vertical_acceleration"),
    ("deck_acc_lateral_max_mps2", "deck acceleration, lateral", "m/s²", 1.0, "bridge_lateral_acceleration"),
    ("impact_coefficient_max", "impact coefficient", "–", 1.0, None),
    ("wheel_load_reduction_max", "wheel-load reduction ΔP/P", "–", 1.0, "wheel_load_reduction_rate"),
    ("body_acc_vertical_max_mps2", "car-body acceleration, vertical", "m/s²", 1.0, "body_vertical_acceleration"),
    ("body_acc_lateral_max_mps2", "car-body acceleration, lateral", "m/s²", 1.0, "body_lateral_acceleration"),
    ("sperling_vertical_max", "Sperling index, vertical", "–", 1.0, "sperling_vertical"),
    ("sperling_lateral_max", "Sperling index, lateral", "–", 1.0, "sperling_lateral"),
]

# Axis labels with units (the key's unit suffix otherwise).
AXIS_LABELS = {
    "train.speed_kmh": "speed (km/h)",
    "train.passenger_load": "passenger load",
    "train.cars": "cars",
    "bridge.piers.heights_m": "pier height (m)",
    "bridge.spans_m": "span (m)",
    "bridge.curve.radius_m": "curve radius (m)",
    "bridge.bearings.vertical_n_per_m": "vertical bearing stiffness (MN/m)",
    "bridge.bearings.lateral_n_per_m": "lateral bearing stiffness (MN/m)",
    "irregularity.amplitude_scale": "irregularity amplitude factor",
    "vehicle.tyres.running.stiffness_n_per_m": "running-tyre stiffness (MN/m)",
}
AXIS_SCALE = {
    "bridge.bearings.vertical_n_per_m": 1e-6,
    "bridge.bearings.lateral_n_per_m": 1e-6,
    "vehicle.tyres.running.stiffness_n_per_m": 1e-6,
}
# The natural order of text axes (trends "rise" along it).
FIDELITY_KEY = "solver.fidelity"
CATEGORY_ORDER = ["none", "lee-kim", "aar6", "iso-a", "iso-b", "empty", "standard", "overload"]
FLAT_TOLERANCE = 0.15
# the reference of a fidelity map first, then the cheaper models (line styles of the figure)
FIDELITY_STYLE = {"multibody": "o-", "decoupled": "s--", "force": "^:", "sprung-mass": "d-."}


def _num(s: str) -> float:
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def _read_csv(path: str) -> List[Dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    return list(csv.DictReader(lines))


def _axis_value(text: str) -> Tuple[object, str]:
    """An axis value as a plot coordinate: numbers as numbers, one-element
    lists (`[7.0]`) and lists of equal values (`[22.0, 22.0]`) as that
    number, a text ending in a number (a title naming a factor,
    `Lee-Kim x 0.25`) as that number, other text as text."""
    t = text.strip()
    v = _num(t)
    if not math.isnan(v):
        return v, t
    if t.startswith("["):
        try:
            vals = json.loads(t)
            if vals and all(isinstance(x, (int, float)) for x in vals) and len(set(vals)) == 1:
                return float(vals[0]), t
        except ValueError:
            pass
    m = re.match(r"^(.*?)(-?\d+(?:\.\d+)?)\s*$", t)
    if m and m.group(1).strip():
        return float(m.group(2)), m.group(1).strip()
    return t, t


class Study:
    """One figure: a sweep (or several one-point sweeps drawn as categories)."""

    def __init__(self, name: str):
        self.name = name
        self.title = ""
        self.x_key = ""
        self.x_label = ""
        self.series_key: Optional[str] = None
        # a `solver.fidelity` axis (a fidelity map): each series is (group, fidelity), the group
        # being the value of the other series axis ("" without one)
        self.fidelity_key: Optional[str] = None
        self.fidelity_of: Dict[str, Tuple[str, str]] = {}
        # (x, series) -> {column: (median, p05, p95, n)}
        self.points: Dict[Tuple[object, str], Dict[str, Tuple[float, float, float, int]]] = {}
        self.limits: Dict[Tuple[object, str], Dict[str, float]] = {}
        self.categorical = False
        self.samples = 1
        self.dirs: List[str] = []

    def xs(self) -> List[object]:
        xs = []
        for x, _ in self.points:
            if x not in xs:
                xs.append(x)
        if self.categorical:
            return sorted(xs, key=lambda c: (CATEGORY_ORDER.index(c) if c in CATEGORY_ORDER else len(CATEGORY_ORDER), xs.index(c)))
        return sorted(xs)

    def series(self) -> List[str]:
        out: List[str] = []
        for _, s in self.points:
            if s not in out:
                out.append(s)
        return out


def _load_dir(path: str) -> Tuple[dict, List[Dict[str, str]], Optional[List[Dict[str, str]]]]:
    man = os.path.join(path, "manifest.json")
    res = os.path.join(path, "results.csv")
    if not os.path.isdir(path):
        raise ReportError(f"{path}: not a directory (expected a sweep's results: manifest.json, results.csv)")
    if not (os.path.isfile(man) and os.path.isfile(res)):
        raise ReportError(f"{path}: not a sweep's results directory (no manifest.json or results.csv; run `monorail-vbi sweep GRID --out {path}`)")
    try:
        with open(man, encoding="utf-8") as f:
            manifest = json.load(f)
        rows = _read_csv(res)
    except (OSError, ValueError, csv.Error) as e:
        raise ReportError(f"{path}: cannot read the results: {e}") from e
    if "grid" not in manifest or "axes" not in manifest["grid"]:
        raise ReportError(f"{man}: no grid axes (not a sweep manifest)")
    ok = [r for r in rows if r.get("status") == "ok"]
    if not ok:
        raise ReportError(f"{res}: no case with status ok ({len(rows)} rows)")
    st = os.path.join(path, "stats.csv")
    stats = _read_csv(st) if os.path.isfile(st) else None
    # a stats.csv left by an earlier sweep of another grid in the same directory (a grid without
    # sample axes writes none) does not describe these results
    if stats is not None and sum(int(_num(r.get("n_cases", "0"))) for r in stats) != len(rows):
        stats = None
    return manifest, ok, stats


def _limits_of_case(path: str, case_id: str) -> Dict[str, float]:
    """The smallest limit of each index kind of one case (its MCAP's
    `indices` metadata); empty when the file or the mcap reader is missing."""
    f_path = os.path.join(path, "cases", case_id + ".mcap")
    try:
        from mcap.reader import make_reader
    except ImportError:
        return {}
    out: Dict[str, float] = {}
    try:
        with open(f_path, "rb") as f:
            for m in make_reader(f).iter_metadata():
                if m.name != "indices":
                    continue
                for v in m.metadata.values():
                    row = json.loads(v)
                    if "limit" in row:
                        k = row["kind"]
                        out[k] = min(out.get(k, math.inf), float(row["limit"]))
    except (OSError, ValueError, Exception):  # a damaged file costs its limit line only
        return out
    return out


def _quantiles(vals: Sequence[float]) -> Tuple[float, float, float]:
    import numpy as np

    a = np.asarray([v for v in vals if math.isfinite(v)], dtype=float)
    if a.size == 0:
        return math.nan, math.nan, math.nan
    p05, p50, p95 = np.quantile(a, [0.05, 0.5, 0.95])  # linear: stats.csv's definition
    return float(p50), float(p05), float(p95)


def load_study(path: str, name: Optional[str] = None) -> Study:
    """A sweep's results as a Study (see the module doc for the axis rules)."""
    manifest, rows, stats = _load_dir(path)
    grid = manifest["grid"]
    st = Study(name or os.path.basename(os.path.normpath(path)))
    st.title = grid.get("title", "")
    st.dirs = [path]
    axes = [a["key"] for a in grid["axes"]]
    groups = grid.get("groups") or [[k] for k in axes]
    if stats is not None:
        sample = [k for k in axes if k not in stats[0]]
    else:
        sample = []
    # a zip group is drawn against its first key that is not a sample axis (pier heights zipped
    # with the widths; the title that labels each irregularity table)
    other = [[k for k in g if k not in sample] for g in groups]
    varying = []
    for g in other:
        if g and len({r.get(g[0], "") for r in rows}) > 1:
            varying.append(g[0])
    # a fidelity axis is never the x axis (unless it is the only one): its values are series
    fid = FIDELITY_KEY if FIDELITY_KEY in varying and len(varying) > 1 else None
    if fid:
        varying.remove(fid)
    st.x_key = varying[0] if varying else ""
    group_key = varying[1] if len(varying) > 1 else None
    st.fidelity_key = fid
    st.series_key = group_key if group_key else fid

    def key_of(r: Dict[str, str]) -> Tuple[object, str]:
        x = _axis_value(r.get(st.x_key, "")) if st.x_key else ("", "")
        g = r.get(group_key, "") if group_key else ""
        if not fid:
            return x[0], g
        f = r.get(fid, "")
        s = f"{g}, fidelity = {f}" if group_key else f
        st.fidelity_of[s] = (g, f)
        return x[0], s

    if st.x_key:
        raw = [_axis_value(r[st.x_key]) for r in rows]
        st.categorical = any(isinstance(v, str) for v, _ in raw)
        label = AXIS_LABELS.get(st.x_key)
        if label is None:
            prefixes = {p for v, p in raw if not isinstance(v, str)}
            pre = prefixes.pop() if len(prefixes) == 1 else None
            label = st.x_key if pre is None else (f"amplitude factor ({pre[:-2]})" if pre.endswith(" x") else pre)
        st.x_label = label
        if st.categorical:
            st.x_label = AXIS_LABELS.get(st.x_key, st.x_key)
    by_key: Dict[Tuple[object, str], List[Dict[str, str]]] = {}
    for r in rows:
        by_key.setdefault(key_of(r), []).append(r)
    scale = AXIS_SCALE.get(st.x_key, 1.0)
    for k, rs in by_key.items():
        x = k[0] * scale if isinstance(k[0], float) else k[0]
        vals: Dict[str, Tuple[float, float, float, int]] = {}
        srow = None
        if stats is not None:
            for s in stats:
                if key_of(s) == k:
                    srow = s
                    break
        for col, *_ in INDICES:
            if srow is not None and f"{col}_p50" in srow:
                vals[col] = (_num(srow[f"{col}_p50"]), _num(srow[f"{col}_p05"]), _num(srow[f"{col}_p95"]), int(_num(srow.get("n_ok", "1"))))
            elif col in rs[0]:
                med, lo, hi = _quantiles([_num(r[col]) for r in rs])
                vals[col] = (med, lo, hi, len(rs))
        st.points[(x, k[1])] = vals
        st.limits[(x, k[1])] = _limits_of_case(path, rs[0]["case_id"])
        st.samples = max(st.samples, len(rs))
    return st


def merge_categories(name: str, parts: List[Tuple[str, Study]]) -> Study:
    """One-point sweeps drawn as the categories of one figure."""
    st = Study(name)
    st.categorical = True
    st.x_label = "irregularity" if "irregularity" in name else "case"
    titles = [p.title for _, p in parts]
    common = os.path.commonprefix(titles)
    common = common[: common.rfind(":") + 1] if ":" in common else ""
    st.title = f"{common} one sweep per case: {', '.join(c for c, _ in parts)}".strip()
    for cat, p in parts:
        st.dirs += p.dirs
        st.samples = max(st.samples, p.samples)
        for (_, s), v in p.points.items():
            st.points[(cat, s)] = v
        for (_, s), v in p.limits.items():
            st.limits[(cat, s)] = v
    return st


def _paper_points(papers: Optional[str], study: str) -> List[Dict[str, str]]:
    if not papers:
        return []
    p = os.path.join(papers, study + ".paper.csv")
    if not os.path.isfile(p):
        return []
    rows = _read_csv(p)
    for r in rows:
        for k in ("x", "column", "value", "source"):
            if k not in r:
                raise ReportError(f"{p}: no column {k!r} (expected x,series,column,value,kind,source)")
        if math.isnan(_num(r["value"])):
            raise ReportError(f"{p}: value {r['value']!r} of {r['column']} is not a number")
    return rows


def _paper_x(st: Study, text: str) -> object:
    if st.categorical:
        return text
    return _num(text) * AXIS_SCALE.get(st.x_key, 1.0)


def _grid_header(papers: Optional[str], study: str) -> str:
    if not papers:
        return ""
    for p in (os.path.join(papers, study + ".toml"), os.path.join(papers, "smooth", study + ".toml")):
        if os.path.isfile(p):
            with open(p, encoding="utf-8") as f:
                lines = []
                for ln in f:
                    if not ln.startswith("#"):
                        break
                    t = ln[1:].strip()
                    if t.startswith("cargo run") or t.startswith("monorail-vbi"):
                        continue
                    lines.append(t)
            return " ".join(x for x in lines if x)
    return ""


def draw(st: Study, papers: List[Dict[str, str]], out: str) -> List[str]:
    """The study's figure as PNG and SVG; returns the file names."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.legend_handler import HandlerTuple

    # text as text in the SVG (smaller, searchable) and no dates or random ids: the same results
    # give the same files
    plt.rcParams["svg.fonttype"] = "none"
    plt.rcParams["svg.hashsalt"] = "monorail-vbi"
    cols = [c for c in INDICES if any(math.isfinite(v.get(c[0], (math.nan,))[0]) for v in st.points.values())]
    n = len(cols)
    ncol = 2
    nrow = (n + 1) // 2
    fig, axs = plt.subplots(nrow, ncol, figsize=(11, 2.7 * nrow + 0.9), squeeze=False)
    xs = st.xs()
    pos = {x: i for i, x in enumerate(xs)} if st.categorical else {x: x for x in xs}
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    groups = [] if not st.fidelity_key else list(dict.fromkeys(g for g, _ in st.fidelity_of.values()))
    legend: Dict[str, object] = {}
    for i, (col, label, unit, scale, _kind) in enumerate(cols):
        ax = axs[i // ncol][i % ncol]
        for j, s in enumerate(st.series()):
            pts = [(pos[x], st.points[(x, s)].get(col)) for x in xs if (x, s) in st.points]
            pts = [(p, v) for p, v in pts if v is not None and math.isfinite(v[0])]
            if not pts:
                continue
            c = colors[j % len(colors)]
            style = "o-"
            if st.fidelity_key and s in st.fidelity_of:
                g, f = st.fidelity_of[s]
                # one colour per group; without a second series axis one per fidelity
                c = colors[(groups.index(g) if len(groups) > 1 else j) % len(colors)]
                style = FIDELITY_STYLE.get(f, "o-")
            px = [p for p, _ in pts]
            name = f"{st.series_key.split('.')[-1]} = {s}" if st.series_key else "ours"
            nmax = max(v[3] for _, v in pts)
            (line,) = ax.plot(px, [v[0] * scale for _, v in pts], style, color=c, ms=4, lw=1.5)
            if nmax > 1:
                band = ax.fill_between(px, [v[1] * scale for _, v in pts], [v[2] * scale for _, v in pts],
                                       color=c, alpha=0.2, lw=0)
                legend.setdefault(f"{name}: median, 5–95 %", (line, band))
            else:
                legend.setdefault(name, line)
        lim = [(pos[x], st.limits.get((x, s), {}).get(_kind)) for x in xs for s in st.series()[:1]]
        lim = [(p, v) for p, v in lim if v is not None]
        if lim:
            (line,) = ax.plot([p for p, _ in lim], [v * scale for _, v in lim], "--", color="crimson", lw=1.2,
                              drawstyle="steps-mid" if len(lim) > 1 else "default")
            legend.setdefault("code limit", line)
            if len(lim) == 1:
                ax.axhline(lim[0][1] * scale, ls="--", color="crimson", lw=1.2)
        for p in papers:
            if p["column"] != col:
                continue
            x = _paper_x(st, p["x"])
            if x not in pos:
                continue
            marker = "v" if p.get("kind") == "max" else "*"
            ser = p.get("series", "") or ""
            sers = st.series()
            face = colors[sers.index(ser) % len(colors)] if ser in sers and len(sers) > 1 else "black"
            name = "paper (max)" if p.get("kind") == "max" else "paper"
            (mark,) = ax.plot([pos[x]], [_num(p["value"]) * scale], marker, color=face, mec="black", ms=10)
            legend.setdefault(f"{name}, {ser}" if face != "black" else name, mark)
        ax.set_title(label, fontsize=10)
        ax.set_ylabel(f"{label.split(',')[0]} ({unit})" if unit != "–" else label.split(",")[0], fontsize=8)
        ax.set_xlabel(st.x_label, fontsize=9)
        if st.categorical:
            ax.set_xticks(range(len(xs)))
            ax.set_xticklabels([str(x) for x in xs], fontsize=8)
        ax.grid(True, alpha=0.3)
        ax.margins(y=0.1)
        ax.set_ylim(bottom=0 if col != "impact_coefficient_max" else None)
    for k in range(n, nrow * ncol):
        axs[k // ncol][k % ncol].axis("off")
    # one legend for the whole figure, below the panels: a legend in every panel covered its curves
    lcol = min(3, max(1, len(legend)))
    lrows = -(-len(legend) // lcol)
    height = fig.get_figheight()
    bottom = (0.22 * lrows + 0.2) / height
    if legend:
        fig.legend(list(legend.values()), list(legend.keys()), loc="lower center", ncol=lcol, fontsize=8,
                   frameon=False, handler_map={tuple: HandlerTuple(ndivide=1)})
    sub = f" — median and 5–95 % of {st.samples} irregularity samples per point" if st.samples > 1 else ""
    # long titles (a reduced fidelity map's) wrapped to the figure's width
    title = textwrap.fill(f"{st.name}: {st.title}", 140) + f"\n{sub.strip(' —')}"
    fig.suptitle(title, fontsize=10)
    # room for the title's lines above the panels and for the legend below them
    top = 1 - 0.16 * sum(1 for line in title.split("\n") if line.strip()) / height
    fig.tight_layout(rect=(0, bottom if legend else 0, 1, top))
    names = []
    for ext in ("png", "svg"):
        f = f"{st.name}.{ext}"
        meta = {"Date": None} if ext == "svg" else {"Software": None}
        fig.savefig(os.path.join(out, f), dpi=90 if ext == "png" else None, metadata=meta)
        names.append(f)
    plt.close(fig)
    return names


def compare(st: Study, papers: List[Dict[str, str]]) -> List[List[str]]:
    """Rows: index, point, paper, ours (median [5-95 %]), relative difference, source."""
    rows = []
    units = {c[0]: (c[1], c[2], c[3]) for c in INDICES}
    for p in papers:
        col = p["column"]
        x = _paper_x(st, p["x"])
        key = (x, p.get("series", "") or "")
        if key not in st.points:
            key = next((k for k in st.points if k[0] == x), key)
        v = st.points.get(key, {}).get(col)
        label, unit, scale = units.get(col, (col, "", 1.0))
        paper = _num(p["value"])
        point = f"{p['x']}" + (f", {p['series']}" if p.get("series") else "")
        if v is None or not math.isfinite(v[0]):
            rows.append([label, point, _fmt(paper * scale, unit), "not run", "–", p["source"]])
            continue
        rel = (v[0] - paper) / paper if paper else math.nan
        ours = _fmt(v[0] * scale, unit)
        if v[3] > 1:
            ours += f" [{_fmt(v[1] * scale, '')}–{_fmt(v[2] * scale, '')}]"
        rows.append([label, point, _fmt(paper * scale, unit), ours, f"{rel:+.0%}", p["source"]])
    return rows


def _fmt(v: float, unit: str) -> str:
    s = f"{v:.3g}"
    return f"{s} {unit}" if unit and unit != "–" else s


def trends(st: Study, rules: List[Dict[str, str]]) -> List[List[str]]:
    """Rows: index, series, paper's direction, ours (first -> last median), agrees?, source."""
    out = []
    units = {c[0]: (c[1], c[2], c[3]) for c in INDICES}
    for r in rules:
        col = r["column"]
        s = r.get("series", "") or ""
        xs = st.xs()
        lo, hi = _num(r.get("x_min", "")), _num(r.get("x_max", ""))
        if not st.categorical:
            xs = [x for x in xs if (math.isnan(lo) or x >= lo) and (math.isnan(hi) or x <= hi)]
        series = [ser for ser in st.series() if ser == s or (not s and len(st.series()) == 1)]
        if not series and st.series():
            series = [ser for ser in st.series() if _num(ser) == _num(s)]
        vals = [st.points[(x, series[0])].get(col, (math.nan,))[0] for x in xs if series and (x, series[0]) in st.points]
        vals = [v for v in vals if math.isfinite(v)]
        label, unit, scale = units.get(col, (col, "", 1.0))
        if len(vals) < 2:
            out.append([label, s, r["direction"], "not run", "–", r["source"]])
            continue
        a, b = vals[0], vals[-1]
        change = (b - a) / abs(a) if a else math.inf
        if abs(change) <= FLAT_TOLERANCE:
            ours = "flat"
        else:
            ours = "rises" if b > a else "falls"
        if ours == r["direction"]:
            agree = "yes"
        elif r["direction"] != "flat" and ours == "flat" and (b - a) * (1 if r["direction"] == "rises" else -1) > 0:
            agree = f"weakly (within ±{FLAT_TOLERANCE:.0%}, same sign)"
        else:
            agree = "**no**"
        text = f"{_fmt(a * scale, unit)} → {_fmt(b * scale, unit)} ({change:+.0%})"
        out.append([label, s, r["direction"], f"{ours}: {text}", agree, r["source"]])
    return out


def fidelity_errors(st: Study, reference: str = "multibody") -> Tuple[List[str], List[List[str]]]:
    """For a study with a `solver.fidelity` axis: the relative error of each
    other fidelity's median against the reference's, per point and per value
    of the study's other series axis, and the largest magnitude over the
    points (the coupled-against-decoupled map; empty when the study has no
    such axis or no reference runs)."""
    if not st.fidelity_key and st.x_key == FIDELITY_KEY:
        return _one_point_fidelity_errors(st, reference)
    if not st.fidelity_key:
        return [], []
    xs = st.xs()
    by_group: Dict[str, Dict[str, str]] = {}
    for s, (g, f) in st.fidelity_of.items():
        by_group.setdefault(g, {})[f] = s
    grouped = any(g for g in by_group)
    head = ["index"] + ([st.series_key.split(".")[-1]] if grouped else []) + ["fidelity"]
    head += [f"{x:g}" if isinstance(x, float) else str(x) for x in xs] + ["largest |error|"]
    head[len(head) - len(xs) - 1] += f" ({st.x_label})"
    rows = []
    for col, label, *_ in INDICES:
        for g, fids in by_group.items():
            if reference not in fids:
                continue
            for f, s in fids.items():
                if f == reference:
                    continue
                cells, worst = [], -1.0
                for x in xs:
                    ref = st.points.get((x, fids[reference]), {}).get(col, (math.nan,))[0]
                    v = st.points.get((x, s), {}).get(col, (math.nan,))[0]
                    if math.isfinite(v) and math.isfinite(ref) and ref:
                        e = (v - ref) / ref
                        worst = max(worst, abs(e))
                        cells.append(f"{e:+.0%}")
                    else:
                        cells.append("–")
                if worst >= 0:
                    rows.append([label] + ([g] if grouped else []) + [f] + cells + [f"{worst:.0%}"])
    return head, rows


def _one_point_fidelity_errors(st: Study, reference: str) -> Tuple[List[str], List[List[str]]]:
    """The map of a one-point study (one of seed 001's roughness kinds): the fidelity is its only
    axis, so load_study draws it as the x axis; the error of each cheaper fidelity's median at that
    one point against the reference's, in the table form of the other maps."""
    ref = st.points.get((reference, ""), {})
    rows = []
    for col, label, *_ in INDICES:
        r = ref.get(col, (math.nan,))[0]
        for f in st.xs():
            if f == reference:
                continue
            v = st.points.get((f, ""), {}).get(col, (math.nan,))[0]
            if math.isfinite(v) and math.isfinite(r) and r:
                e = (v - r) / r
                rows.append([label, str(f), f"{e:+.0%}", f"{abs(e):.0%}"])
    return (["index", "fidelity", "the one point", "largest |error|"], rows) if ref else ([], [])


def _md_table(head: List[str], rows: List[List[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in rows]
    return "\n".join(lines)


def _html_table(head: List[str], rows: List[List[str]]) -> str:
    h = "".join(f"<th>{html.escape(c)}</th>" for c in head)
    b = "".join("<tr>" + "".join(f"<td>{html.escape(c).replace('**no**', '<b>no</b>')}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{h}</tr>{b}</table>"


COMPARE_HEAD = ["index", "point", "paper", "ours, median [5–95 %]", "ours − paper", "source"]
TREND_HEAD = ["index", "series", "paper", "ours (first → last point)", "agrees", "source"]


SECTION_START = '<h2 id="'
MD_START = "#### "


def _old_sections(out: str) -> Tuple[List[str], Dict[str, str], Dict[str, str]]:
    """The notes and the per-study sections (HTML, Markdown) of a report
    already in `out` (what `build` wrote there), for `update`."""
    index, cmp_md = os.path.join(out, "index.html"), os.path.join(out, "comparison.md")
    if not os.path.isfile(index):
        return [], {}, {}
    try:
        with open(index, encoding="utf-8") as f:
            page = f.read()
        md_text = open(cmp_md, encoding="utf-8").read() if os.path.isfile(cmp_md) else ""
    except OSError as e:
        raise ReportError(f"{out}: cannot read the report to update: {e}") from e
    notes = [html.unescape(m) for m in re.findall(r"<p class=note>(.*?)</p>", page, re.S)]
    body = page.split("</body>")[0]
    sections = {}
    for part in body.split(SECTION_START)[1:]:
        name = html.unescape(part.split('"', 1)[0])
        sections[name] = SECTION_START + part.rstrip("\n")
    md = {}
    for part in ("\n" + md_text).split("\n" + MD_START)[1:]:
        name = part.split("\n", 1)[0].strip()
        md[name] = MD_START + part.rstrip("\n") + "\n"
    return notes, sections, md


def build(dirs: List[str], out: str, papers: Optional[str] = None, note: str = "", update: bool = False) -> str:
    """Draws every study of `dirs` into `out`; returns the path of index.html.
    With `update`, the sections of the studies of a report already in `out`
    that are not among `dirs` are kept (a partial rerun), and its notes too."""
    if not dirs:
        raise ReportError("no results directory given")
    loaded = [(os.path.basename(os.path.normpath(d)), load_study(d)) for d in dirs]
    studies: List[Study] = []
    single: Dict[str, List[Tuple[str, Study]]] = {}
    for name, st in loaded:
        if not st.x_key:
            parts = name.split("-")
            single.setdefault("-".join(parts[:2]), []).append(("-".join(parts[2:]) or name, st))
        else:
            studies.append(st)
    for group, parts in single.items():
        studies.append(merge_categories(group, parts) if len(parts) > 1 else parts[0][1])
    old_notes, old_html, old_md = _old_sections(out) if update else ([], {}, {})
    rules_all = _read_csv(os.path.join(papers, "trends.csv")) if papers and os.path.isfile(os.path.join(papers, "trends.csv")) else []
    # every input read before anything is written
    paper_pts = {st.name: _paper_points(papers, st.name) for st in studies}
    os.makedirs(out, exist_ok=True)
    body: Dict[str, str] = dict(old_html)
    md_parts: Dict[str, str] = dict(old_md)
    for st in studies:
        md: List[str] = []
        pts = paper_pts[st.name]
        files = draw(st, pts, out)
        cmp_rows = compare(st, pts)
        tr_rows = trends(st, [r for r in rules_all if r["grid"] == st.name])
        desc = _grid_header(papers, st.name) if not st.name.startswith("seed001-irregularity") or st.x_key else ""
        if not desc and FIDELITY_KEY in (st.fidelity_key, st.x_key) and st.name.endswith("-fidelity"):
            base = _grid_header(papers, st.name[: -len("-fidelity")])
            desc = (f"The study {st.name[: -len('-fidelity')]} at solver.fidelity = multibody (the coupled "
                    f"reference), decoupled and force (scripts/reproduce.sh --fidelity). {base}") if base else ""
        if not desc and papers:
            desc = " ".join(_grid_header(papers, os.path.basename(os.path.normpath(d))).split(". ")[0] + "." for d in st.dirs[:1])
        sec = [f'<h2 id="{html.escape(st.name)}">{html.escape(st.name)}</h2>',
               f"<p><b>{html.escape(st.title)}</b> ({st.samples} sample{'s' if st.samples > 1 else ''} per point; "
               f"results: {', '.join(html.escape(os.path.basename(os.path.normpath(d))) for d in st.dirs)})</p>"]
        if desc:
            sec.append(f"<p class=desc>{html.escape(desc)}</p>")
        sec.append(f'<p><a href="{files[1]}"><img src="{files[0]}" alt="{html.escape(st.name)}: indices against {html.escape(st.x_label)}"></a></p>')
        md.append(f"#### {st.name}\n\n![{st.name}](report/{files[0]})\n")
        if cmp_rows:
            sec.append("<h3>Published values</h3>" + _html_table(COMPARE_HEAD, cmp_rows))
            md.append(_md_table(COMPARE_HEAD, cmp_rows) + "\n")
        if tr_rows:
            sec.append("<h3>Trends</h3>" + _html_table(TREND_HEAD, tr_rows))
            md.append(_md_table(TREND_HEAD, tr_rows) + "\n")
        fh, fr = fidelity_errors(st)
        if fr:
            sec.append("<h3>Error of the cheaper fidelities against the coupled (multibody) run, median over the seeds</h3>"
                       + _html_table(fh, fr))
            md.append(_md_table(fh, fr) + "\n")
        body[st.name] = "\n".join(sec)
        md_parts[st.name] = "\n".join(md)
    names = sorted(body)
    notes = list(old_notes)
    if note and note not in notes:
        notes.append(note)
    toc = " · ".join(f'<a href="#{html.escape(n)}">{html.escape(n)}</a>' for n in names)
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>monorail-vbi seed-study report</title>
<style>body{{font-family:sans-serif;max-width:1150px;margin:1em auto;padding:0 1em;color:#222}}
img{{max-width:100%;border:1px solid #ddd}} table{{border-collapse:collapse;font-size:0.85em;margin:0.5em 0}}
td,th{{border:1px solid #ccc;padding:2px 6px;text-align:left}} th{{background:#f3f3f3}}
.note{{background:#fff4d6;border:1px solid #e0c060;padding:0.5em}} .desc{{font-size:0.9em;color:#444}}</style>
</head><body>
<h1>monorail-vbi: the seed studies</h1>
<p>Made by <code>python -m monorail_vbi.report</code> from the sweeps of <code>cases/studies/</code>
(<code>scripts/reproduce.sh</code>). Each figure: the median over the irregularity samples of every
grid point (line), their 5–95 % range (band), the code limit (red dashed) and the papers' published
values (black: ★ a value at that point, ▼ a maximum over the study the paper states, drawn where
the paper puts it). Every number of the papers is from the extracted texts in
<code>/work/shared/seeds/</code> (files <code>cases/studies/*.paper.csv</code>, with the table or
figure). Click a figure for its SVG.</p>
{''.join(f'<p class=note>{html.escape(n)}</p>' for n in notes)}
<p>{toc}</p>
{''.join(body[n] for n in names)}
</body></html>
"""
    index = os.path.join(out, "index.html")
    with open(index, "w", encoding="utf-8") as f:
        f.write(page)
    with open(os.path.join(out, "comparison.md"), "w", encoding="utf-8") as f:
        f.write("".join(f"{n}\n\n" for n in notes) + "\n".join(md_parts[n] for n in names))
    return index


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m monorail_vbi.report", description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="+", help="sweep results directories (monorail-vbi sweep --out DIR)")
    ap.add_argument("--out", default="report", help="output directory (default: ./report)")
    ap.add_argument("--papers", help="directory of <study>.paper.csv, trends.csv and the grids (cases/studies)")
    ap.add_argument("--note", default="", help="a note shown at the top of the page (e.g. a reduced run)")
    ap.add_argument("--update", action="store_true",
                    help="keep the sections (and notes) of the report already in --out whose studies are not given")
    a = ap.parse_args(argv)
    try:
        index = build(a.results, a.out, a.papers, a.note, a.update)
    except ReportError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except ImportError as e:
        print(f"error: the report needs matplotlib and numpy ({e}); pip install \".[report]\"", file=sys.stderr)
        return 2
    print(index)
    return 0


if __name__ == "__main__":
    sys.exit(main())
