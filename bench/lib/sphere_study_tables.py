#!/usr/bin/env python3
"""Markdown tables of the Sphere study (bench/sphere-study) from `gso analyse sphere`'s sphere_cells.csv: the
main effects (the mean of each measure over the cells at each value of a switch) and every cell.
    bench/lib/sphere_study_tables.py sphere_cells.csv > table.md
The cell directories are named DISSIPATION_spinDAMPING_SERVO_SIGN_START by bench/sphere-study: the physics
switches in all combinations at the original's sign and the program's start, and the sign and the start in all
combinations at one physics cell.
"""
import csv
import math
import re
import sys

CELL = re.compile(r"^(?P<dissipation>[a-z]+)_spin(?P<spin_damping>[0-9.]+)_(?P<servo>pid_[0-9]{4}_[0-9]{2})"
                  r"_(?P<sign>original|mirrored)_(?P<start>identity|random)$")
PHYSICS = ("dissipation", "spin_damping", "servo")
GUIDED = ("speed_paper", "speed_code", "spin_paper")
BASE = {"sign": "original", "start": "identity"}


def num(text):
    return float(text) if text not in ("", "nan") else math.nan


def fmt(v, digits):
    return "n/a" if math.isnan(v) else f"{v:.{digits}f}"


def fmt_p(p):
    if math.isnan(p):
        return "n/a"
    return f"{p:.2g}" if p >= 1e-4 else "<1e-4"


def mean(values):
    values = [v for v in values if not math.isnan(v)]
    return sum(values) / len(values) if values else math.nan


def geometric_mean(values):
    values = [v for v in values if not math.isnan(v) and v > 0]
    return math.exp(sum(map(math.log, values)) / len(values)) if values else math.nan


def main():
    cells = {}
    for row in csv.DictReader(open(sys.argv[1])):
        m = CELL.match(row["cell"])
        if not m:
            sys.exit(f"{sys.argv[1]}: cell '{row['cell']}' is not named DISSIPATION_spinDAMPING_SERVO_SIGN_START")
        cells.setdefault(row["cell"], {"switches": m.groupdict()})[row["group"]] = row
    order = {"viscous": 0, "slip": 1, "foam": 2, "none": 3}
    every = sorted(cells, key=lambda c: (cells[c]["switches"]["sign"] != "original",
                                         cells[c]["switches"]["start"] != "identity",
                                         order.get(cells[c]["switches"]["dissipation"], 9),
                                         float(cells[c]["switches"]["spin_damping"]), cells[c]["switches"]["servo"]))
    names = [c for c in every if all(cells[c]["switches"][k] == v for k, v in BASE.items())]
    variants = [c for c in every if c not in names]

    def get(cell, group, field):
        return num(cells[cell][group][field]) if group in cells[cell] else math.nan

    runs = sorted({cells[c]["unguided"]["n"] for c in every})
    minutes = "/".join(sorted({f'{num(cells[c]["unguided"]["duration_s"]) / 60:g}' for c in every}))
    print(f"The Sphere study (bench/sphere-study): every cell's unguided runs against runs guided by"
          f" each reward (the same seeds), {minutes} simulated minutes each; ratio = guided mean / unguided mean of the"
          " rewarded measure (|v| for speed, |w_z| for spin), p from Welch's t-test, g = Hedges' g."
          f" Runs per group: {'/'.join(runs)}. Made by `gso analyse sphere` and bench/lib/sphere_study_tables.py.\n")

    measures = [("unguided \\|v\\| [m/s]", lambda c: get(c, "unguided", "mean_speed"), 2, mean),
                ("unguided \\|w_z\\| [rad/s]", lambda c: get(c, "unguided", "mean_abs_omega_z"), 2, mean),
                ("unguided spinning", lambda c: get(c, "unguided", "spin_fraction"), 3, mean)]
    for g in GUIDED:
        measures.append((f"{g} ratio", lambda c, g=g: get(c, g, "ratio"), 2, geometric_mean))
    measures += [("unguided start [s] (median)", lambda c: get(c, "unguided", "first_rolling_median_s"), 0, mean),
                 ("unguided slipping", lambda c: get(c, "unguided", "slip_fraction"), 3, mean),
                 ("unguided airborne", lambda c: get(c, "unguided", "airborne_fraction"), 3, mean)]
    print("### Main effects of the physics: the mean of each measure over the cells at each value of a switch\n")
    print("Every combination of the three physics switches at the original's sign and the program's start, so each"
          " main effect is averaged over equal numbers of cells at the other switches' values. Ratios are averaged"
          " as geometric means, the other measures as arithmetic means. Spinning: the fraction of control steps with"
          " |w_z| > 3 rad/s.\n")
    print("| switch | value | cells | " + " | ".join(m[0] for m in measures) + " |")
    print("|---|---|---|" + "---|" * len(measures))
    for s in PHYSICS:
        for v in dict.fromkeys(cells[c]["switches"][s] for c in names):
            sel = [c for c in names if cells[c]["switches"][s] == v]
            print(f"| {s} | {v} | {len(sel)} | " +
                  " | ".join(fmt(avg([f(c) for c in sel]), d) for _, f, d, avg in measures) + " |")
    print("\nThe reward's effect is the difference between the paper and code columns above.\n")

    if variants:
        physics = {tuple(cells[c]["switches"][k] for k in PHYSICS) for c in variants}
        group = [c for c in every if tuple(cells[c]["switches"][k] for k in PHYSICS) in physics]
        print("### The sign and the start, at " +
              ", ".join(f"{k} {v}" for k, v in zip(PHYSICS, sorted(physics)[0])) + "\n")
        print("The unguided runs' mean paper reward, mean |v|/3 - 1 and mean |w_z|/3 - 1 (the paper: \"for the average"
              " velocity of the normal runs the reward is about zero\", Sec. 5.1), is the check of the constant 3.\n")
        print("| sign | start | unguided \\|v\\| [m/s] | its speed reward | unguided \\|w_z\\| [rad/s] | its spin reward "
              "| unguided spinning | speed ratio, paper r | p | speed ratio, code r | p | spin ratio | p |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for c in group:
            sw = cells[c]["switches"]
            v, w = get(c, "unguided", "mean_speed"), get(c, "unguided", "mean_abs_omega_z")
            text = [sw["sign"], sw["start"], fmt(v, 2), fmt(v / 3 - 1, 2), fmt(w, 2), fmt(w / 3 - 1, 2),
                    fmt(get(c, "unguided", "spin_fraction"), 3)]
            for g in GUIDED:
                text += [fmt(get(c, g, "ratio"), 2), fmt_p(get(c, g, "p"))]
            print("| " + " | ".join(text) + " |")
        print()

    for kind, unit, field in (("speed", "m/s", "mean_speed"), ("spin", "rad/s", "mean_abs_omega_z")):
        print(f"### Every cell: {kind} (mean ± std of the run means, {unit})\n")
        forms = [f for f in ("paper", "code") if f"{kind}_{f}" in GUIDED]
        print("| dissipation | spin damping | servo | sign | start | unguided | " +
              " | ".join(f"guided, {f} r | ratio | p | g" for f in forms) + " |")
        print("|---|---|---|---|---|---|" + "---|---|---|---|" * len(forms))
        for c in every:
            sw = cells[c]["switches"]
            std = field.replace("mean_", "std_")
            text = [sw["dissipation"], sw["spin_damping"], sw["servo"], sw["sign"], sw["start"],
                    f"{fmt(get(c, 'unguided', field), 2)} ± {fmt(get(c, 'unguided', std), 2)}"]
            for form in forms:
                g = f"{kind}_{form}"
                text += [f"{fmt(get(c, g, field), 2)} ± {fmt(get(c, g, std), 2)}", fmt(get(c, g, "ratio"), 2),
                         fmt_p(get(c, g, "p")), fmt(get(c, g, "hedges_g"), 2)]
            print("| " + " | ".join(text) + " |")
        print()

    print("### Every cell: the start and the contact (unguided runs; the guided runs' in sphere_cells.csv)\n")
    print("A run starts at the first whole minute whose mean |v| exceeds 0.5 m/s; one that never does counts at"
          " its duration. Slipping: a touching point faster than 1 cm/s; airborne: no contact.\n")
    print("| dissipation | spin damping | servo | sign | start | start [s], median | never started | slipping | "
          "airborne | slip power [W] | spinning |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for c in every:
        sw = cells[c]["switches"]
        print(f"| {sw['dissipation']} | {sw['spin_damping']} | {sw['servo']} | {sw['sign']} | {sw['start']} | "
              f"{fmt(get(c, 'unguided', 'first_rolling_median_s'), 0)} | "
              f"{cells[c]['unguided']['never_rolling']} | {fmt(get(c, 'unguided', 'slip_fraction'), 3)} | "
              f"{fmt(get(c, 'unguided', 'airborne_fraction'), 3)} | {fmt(get(c, 'unguided', 'mean_slip_power'), 3)} | "
              f"{fmt(get(c, 'unguided', 'spin_fraction'), 3)} |")


if __name__ == "__main__":
    main()
