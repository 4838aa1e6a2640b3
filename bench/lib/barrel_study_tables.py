#!/usr/bin/env python3
"""Markdown tables of the Barrel study (bench/barrel-study) from a sweep's barrel_cells.csv: every cell, sorted
by the grid, and the mean of each measure over the cells with each value of each switch (main effects).
    bench/lib/barrel_study_tables.py barrel_cells.csv > table.md
"""
import csv
import math
import sys
from collections import defaultdict

MEASURES = [("first_sustained_rolling_s", "first rolling [s]", 0),
            ("sustained_reversals_per_10min", "reversals / 10 min", 2),
            ("phi_residual_median", "C residual", 3),
            ("phi_range", "φ range [rad]", 1),
            ("reversal_interval_cv", "interval CV", 2)]


def cell_text(mean, std, digits):
    if math.isnan(mean):
        return "n/a"
    return f"{mean:.{digits}f} ± {std:.{digits}f}" if not math.isnan(std) else f"{mean:.{digits}f}"


def main():
    rows = list(csv.DictReader(open(sys.argv[1])))
    keys = [k for k in rows[0] if k not in ("metric", "n", "mean", "std")]
    cells = defaultdict(dict)
    for r in rows:
        std = float(r["std"]) if r["std"] not in ("", "nan") else math.nan
        cells[tuple(r[k] for k in keys)][r["metric"]] = (float(r["mean"]), std, int(r["n"]))
    short = [k.split(".")[-1] for k in keys]
    print("### Main effects: the mean of each measure over the cells with each value of a switch\n")
    print("| switch | value | cells | " + " | ".join(m[1] for m in MEASURES) + " |")
    print("|---|---|---|" + "---|" * len(MEASURES))
    for i, k in enumerate(keys):
        for v in dict.fromkeys(c[i] for c in cells):
            sel = [c for c in cells if c[i] == v]
            means = []
            for m, _, digits in MEASURES:
                vals = [cells[c][m][0] for c in sel if not math.isnan(cells[c][m][0])]
                means.append(f"{sum(vals) / len(vals):.{digits}f}" if vals else "n/a")
            print(f"| {k} | {v} | {len(sel)} | " + " | ".join(means) + " |")
    n = {cells[c][MEASURES[0][0]][2] for c in cells}
    print(f"\n### Every cell: mean ± std over {'/'.join(map(str, sorted(n)))} seeds\n")
    print("| " + " | ".join(short) + " | " + " | ".join(m[1] for m in MEASURES) + " |")
    print("|" + "---|" * (len(short) + len(MEASURES)))
    for c in cells:
        print("| " + " | ".join(c) + " | " +
              " | ".join(cell_text(*cells[c][m][:2], digits) for m, _, digits in MEASURES) + " |")


if __name__ == "__main__":
    main()
