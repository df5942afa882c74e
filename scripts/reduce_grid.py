"""Writes a reduced copy of a study grid (cases/studies/*.toml) for
scripts/reproduce.sh: fewer irregularity seeds per point and, with
--points, at most that many values of each other axis (first, middle, last),
the title saying so;
with --fidelity, a `solver.fidelity` axis ("multibody", "decoupled", "force")
added: the coupled-against-decoupled map of the study (issue 14 item 4).

    python3 scripts/reduce_grid.py GRID.toml OUT.toml [--seeds N] [--points K]
                                   [--fidelity]

The base case path is made absolute, so OUT.toml can live anywhere. The
sample axes are `irregularity.seed` ({start, count}: count lowered) and an
`irregularity` axis of whole tables (the tables whose seed exceeds start + N - 1
are dropped, with the same entries of the axes zipped to it). Needs Python
>= 3.11 (tomllib)."""

import argparse
import os
import sys
import tomllib


def keep_indices(n, k):
    """At most k of n evenly spread indices, always the first and the last."""
    if k is None or n <= k:
        return list(range(n))
    if k <= 1:
        return [0]
    return sorted({round(i * (n - 1) / (k - 1)) for i in range(k)})


def expand_range(v):
    """{start, stop, step} as the list of its values (as sweep expands it)."""
    n = int(round((v["stop"] - v["start"]) / v["step"])) + 1
    return [v["start"] + i * v["step"] for i in range(n)]


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {v!r} as TOML")


RANGE_KEYS = {"start", "stop", "step", "count"}


def flatten(table, prefix=""):
    """The axes table by dotted key (TOML reads `a.b = v` as nested tables);
    a range ({start, stop, step} or {start, count}) is a value, not a table."""
    out = {}
    for k, v in table.items():
        key = prefix + k
        if isinstance(v, dict) and not set(v) <= RANGE_KEYS:
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


FIDELITIES = ["multibody", "decoupled", "force"]


def reduce(grid, grid_dir, seeds, points, fidelity=False):
    grid = dict(grid)
    grid["base_case"] = os.path.abspath(os.path.join(grid_dir, grid["base_case"]))
    axes = flatten(grid["axes"])
    zips = grid.get("zip", [])
    partner = {k: z for z in zips for k in z}
    done = set()
    for key, val in list(axes.items()):
        if key in done:
            continue
        group = partner.get(key, [key])
        if key == "irregularity.seed" and isinstance(val, dict) and "count" in val:
            if seeds is not None:
                axes[key] = dict(val, count=min(val["count"], seeds))
            done.add(key)
            continue
        if key == "irregularity" and isinstance(val, list) and val and isinstance(val[0], dict):
            if seeds is not None:
                first = min(t.get("seed", 1) for t in val)
                idx = [i for i, t in enumerate(val) if t.get("seed", first) < first + seeds]
            else:
                idx = list(range(len(val)))
            # the other values of the tables (a factor, a kind) are points: thin them too
            labels = [{k: x for k, x in t.items() if k != "seed"} for t in val]
            distinct = []
            for lab in (labels[i] for i in idx):
                if lab not in distinct:
                    distinct.append(lab)
            kept = [distinct[i] for i in keep_indices(len(distinct), points)]
            idx = [i for i in idx if labels[i] in kept]
        else:
            vals = expand_range(val) if isinstance(val, dict) and "step" in val else val
            if not isinstance(vals, list):
                done.update(group)
                continue
            idx = keep_indices(len(vals), points)
            axes[key] = vals
        for k in group:
            v = axes[k]
            v = expand_range(v) if isinstance(v, dict) and "step" in v else v
            axes[k] = [v[i] for i in idx]
        done.update(group)
    cut = [f"{seeds} seed{'s' if seeds != 1 else ''} per point" if seeds is not None else "",
           f"at most {points} values per axis" if points is not None else ""]
    if any(cut):
        grid["title"] = grid.get("title", "") + " [reduced: " + ", ".join(c for c in cut if c) + "]"
    if fidelity and "solver.fidelity" not in axes:
        # after the other axes, so that each fidelity's runs of a point sit side by side
        axes["solver.fidelity"] = FIDELITIES
        grid["title"] = grid.get("title", "") + " (fidelity map: multibody, decoupled, force)"
    grid["axes"] = axes
    return grid


def write(grid, path):
    lines = []
    for k, v in grid.items():
        if k != "axes":
            lines.append(f"{k} = {toml_value(v)}")
    lines.append("")
    lines.append("[axes]")
    for k, v in grid["axes"].items():
        lines.append(f"{k} = {toml_value(v)}")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("grid")
    ap.add_argument("out")
    ap.add_argument("--seeds", type=int, help="irregularity seeds per point (default: as the grid)")
    ap.add_argument("--points", type=int, help="at most this many values per other axis")
    ap.add_argument("--fidelity", action="store_true",
                    help="add a solver.fidelity axis: multibody (the reference), decoupled, force")
    a = ap.parse_args(argv)
    try:
        with open(a.grid, "rb") as f:
            grid = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        sys.exit(f"{a.grid}: {e}")
    write(reduce(grid, os.path.dirname(os.path.abspath(a.grid)), a.seeds, a.points, a.fidelity), a.out)


if __name__ == "__main__":
    main()
