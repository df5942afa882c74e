#!/usr/bin/env python3
"""Largest relative difference between two runs' outputs (docs/performance.md).

    compare_outputs.py A/summary.json B/summary.json
    compare_outputs.py A/results.csv B/results.csv

Every number of the two files is paired by its position (JSON: key path;
CSV: row and column) and compared as |a - b| / max(|a|, |b|) (0 where both
are 0); strings, booleans and nulls must be equal. Prints the count of
numbers compared, the largest relative difference and where it is; exits 1
when the files differ in structure or in a non-number.
"""
import csv
import json
import sys


def flatten_json(v, path, out):
    if isinstance(v, dict):
        for k in sorted(v):
            flatten_json(v[k], f"{path}.{k}", out)
    elif isinstance(v, list):
        for i, x in enumerate(v):
            flatten_json(x, f"{path}[{i}]", out)
    else:
        out[path] = v


def read(path):
    out = {}
    if path.endswith(".csv"):
        with open(path, newline="") as f:
            for i, row in enumerate(csv.DictReader(f)):
                for k, s in row.items():
                    try:
                        out[f"row{i}.{k}"] = float(s) if s != "" else s
                    except ValueError:
                        out[f"row{i}.{k}"] = s
    else:
        with open(path) as f:
            flatten_json(json.load(f), "", out)
    return out


def main():
    a, b = read(sys.argv[1]), read(sys.argv[2])
    if a.keys() != b.keys():
        print("different structure:", sorted(a.keys() ^ b.keys())[:10])
        return 1
    worst, where, n, bad = 0.0, None, 0, []
    for k in a:
        x, y = a[k], b[k]
        num = lambda v: isinstance(v, (int, float)) and not isinstance(v, bool)
        if num(x) and num(y):
            n += 1
            scale = max(abs(x), abs(y))
            rel = abs(x - y) / scale if scale > 0 else 0.0
            if rel > worst:
                worst, where = rel, k
        elif x != y:
            bad.append((k, x, y))
    print(f"{n} numbers, max relative difference {worst:.3g} at {where}")
    for k, x, y in bad[:10]:
        print(f"differs: {k}: {x!r} vs {y!r}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
