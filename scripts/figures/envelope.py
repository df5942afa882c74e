"""Draws a design envelope (`monorail-vbi envelope` → envelope.csv) as a
figure: for each variant, its passing intervals of the searched key as
bars, each upper boundary labelled with the index that governs it.

    python scripts/figures/envelope.py OUT_DIR/envelope.csv FIGURE.svg \
        [--group AXIS] [--label "speed (km/h)"] [--range LO HI] [--axes AXIS ...]

Variants are drawn one per row, grouped by `--group` (an axis column,
e.g. `bridge.piers.heights_m`) when given. Needs matplotlib (not a
dependency of the wheel)."""

import argparse
import csv
import sys


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("figure")
    ap.add_argument("--group", help="axis column that groups the variants")
    ap.add_argument("--label", default=None, help="x axis label (default: the searched key)")
    ap.add_argument("--title", default=None)
    ap.add_argument("--range", nargs=2, type=float, metavar=("LO", "HI"),
                    help="the searched range (drawn in full, failing parts in red)")
    ap.add_argument("--axes", nargs="+", help="axis columns that name a variant (default: all)")
    a = ap.parse_args(argv)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(a.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{a.csv}: no rows")
    fixed = ["variant", "interval", "from", "from_governing", "to", "to_governing",
             "to_failing_value", "to_margin", "runs", "samples", "criterion", "confidence",
             "status", "error"]
    axes = a.axes or [c for c in rows[0] if c not in fixed]
    variants = {}
    for r in rows:
        variants.setdefault(int(r["variant"]), []).append(r)
    order = sorted(variants, key=lambda v: (variants[v][0].get(a.group, "") if a.group else "", v))

    def name(r):
        return ", ".join(f"{k.split('.')[-1]} = {r[k]}" for k in axes)

    fig, ax = plt.subplots(figsize=(9, 0.6 * len(order) + 1.6))
    lo = min(float(r["from"]) for r in rows if r["from"])
    hi = max(float(r["to"]) for r in rows if r["to"])
    if a.range:
        lo, hi = a.range
    for y, v in enumerate(order):
        if a.range:
            ax.barh(y, hi - lo, left=lo, height=0.5, color="tab:red", alpha=0.25)
        for r in variants[v]:
            if r["status"] != "ok":
                ax.text(lo, y, f"  {r['status']}", va="center", fontsize=8, color="crimson")
                continue
            x0, x1 = float(r["from"]), float(r["to"])
            ax.barh(y, x1 - x0, left=x0, height=0.5, color="tab:green", alpha=0.7)
            gov = r["to_governing"]
            if gov and gov != "range-end":
                ax.text(x1, y + 0.32, f"{x1:g}: {gov}", fontsize=7, ha="right", va="bottom")
            else:
                ax.text(x1, y + 0.32, f"{x1:g} (end of range)", fontsize=7, ha="right", va="bottom")
    ax.set_yticks(range(len(order)))
    ax.set_yticklabels([name(variants[v][0]) for v in order], fontsize=8)
    ax.set_ylim(-0.6, len(order) - 0.2)
    ax.set_xlim(lo - 0.02 * (hi - lo), hi + 0.02 * (hi - lo))
    r0 = rows[0]
    crit = r0.get("criterion", "single")
    ax.set_xlabel(a.label or "searched value")
    ax.set_title(a.title or f"passing intervals ({crit}, {r0.get('samples', 1)} samples per evaluation)",
                 fontsize=10)
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.figure)
    print(f"wrote {a.figure}")


if __name__ == "__main__":
    main()
