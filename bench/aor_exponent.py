#!/usr/bin/env python3
"""The coarse-graining exponent K (surface energy x (R / 1.5 mm)^K) against the 1.5 mm heaps, over
every parameter point both were run at (docs/RESOLUTION.md, issue 14 part 1).

Usage: bench/aor_exponent.py [--estimator envelope] [--radius 3] CSV [CSV ...]
  CSV: rows of bench/aor_resolution.sh (default: docs/resolution/aor_resolution.csv and
  docs/resolution/aor_corners.csv). EPSD runs only.

Per point: the 1.5 mm mean (n), and for each K at the coarse radius its mean +- standard error,
the standing columns (a heap that kept >= 90 % of the fill height, `column_stands`) and the bias
(coarse mean - 1.5 mm mean, columns included at the angle they read: that is what a campaign
sees). Per K: the mean and root-mean-square bias, the largest, the points whose bias is beyond
2 standard errors, and the columns. With --paper the EDEM angles of Liu et al.'s PB runs are
printed beside the 1.5 mm means (paper_tables.json of $SOILCAL_SEED_DIR).
"""
import argparse
import collections
import csv
import json
import math
import os
import statistics

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(here)


def load(paths, estimator):
    runs = collections.defaultdict(list)
    for path in paths:
        for r in csv.DictReader(open(path)):
            if r["ok"] != "true" or r.get("rolling", "epsd") != "epsd" or not r.get(estimator + "_deg"):
                continue
            key = (float(r["radius_mm"]), float(r["gamma_exponent"]), r["point"])
            runs[key].append((float(r[estimator + "_deg"]), r.get("column_stands") == "true"))
    return runs


def stats(values):
    m = statistics.mean(values)
    se = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else float("nan")
    return m, se


def point_order(p):
    fixed = {"table6": 0, "gamma-low": 1, "gamma-high": 2}
    return (fixed[p], 0) if p in fixed else (3, int(p.removeprefix("liu-pb")) if p.startswith("liu-pb") else 99)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv", nargs="*")
    ap.add_argument("--estimator", default="envelope")
    ap.add_argument("--radius", type=float, default=3.0)
    ap.add_argument("--reference", type=float, default=1.5)
    ap.add_argument("--paper", action="store_true")
    a = ap.parse_args()
    paths = a.csv or [os.path.join(repo, "docs/resolution", f) for f in ("aor_resolution.csv", "aor_corners.csv")]
    runs = load([p for p in paths if os.path.exists(p)], a.estimator)
    edem = {}
    if a.paper:
        seed_dir = os.environ.get("SOILCAL_SEED_DIR", os.path.join(repo, "..", "shared", "seed"))
        rows = json.load(open(os.path.join(seed_dir, "paper_tables.json")))["pb_runs"]["rows"]
        edem = {f"liu-pb{n + 1}": row[-1] for n, row in enumerate(rows)}

    # the reference at any K (at 1.5 mm the factor is 1 for every K)
    ref = collections.defaultdict(list)
    for (r, _, p), v in runs.items():
        if r == a.reference:
            ref[p] += [x for x, _ in v]
    ks = sorted({k for (r, k, p) in runs if r == a.radius and p in ref})
    points = sorted({p for (r, k, p) in runs if r == a.radius and p in ref}, key=point_order)

    head = "| point | " + ("EDEM | " if a.paper else "") + f"{a.reference:g} mm | "
    head += " | ".join(f"{a.radius:g} mm, K = {k:g}" for k in ks) + " |"
    print(head)
    print("|---" * (head.count("|") - 1) + "|")
    bias = collections.defaultdict(list)
    for p in points:
        rm, rse = stats(ref[p])
        cells = [p] + ([f"{edem[p]:.1f}" if p in edem else "-"] if a.paper else [])
        cells.append(f"{rm:.1f} (n {len(ref[p])})")
        for k in ks:
            v = runs.get((a.radius, k, p), [])
            if not v:
                cells.append("-")
                continue
            m, se = stats([x for x, _ in v])
            cols = sum(c for _, c in v)
            b = m - rm
            se_b = math.sqrt((se if se == se else 0) ** 2 + (rse if rse == rse else 0) ** 2)
            bias[k].append((p, b, se_b, cols, len(v)))
            flag = "**" if se_b > 0 and abs(b) > 2 * se_b else ""
            cells.append(f"{m:.1f} ± {se:.1f}, {flag}{b:+.1f}{flag}" + (f", {cols} of {len(v)} columns" if cols else ""))
        print("| " + " | ".join(cells) + " |")
    print()
    print(f"| {a.radius:g} mm, K | points | mean bias | RMS bias | largest | beyond 2 SE | columns standing |")
    print("|---|---|---|---|---|---|---|")
    for k in ks:
        b = bias[k]
        biases = [x for _, x, _, _, _ in b]
        worst = max(b, key=lambda t: abs(t[1]))
        beyond = [p for p, x, se, _, _ in b if se > 0 and abs(x) > 2 * se]
        cols = sum(c for *_, c, _ in b)
        runs_n = sum(n for *_, n in b)
        print(f"| {k:g} | {len(b)} | {statistics.mean(biases):+.2f} | {math.sqrt(statistics.mean(x * x for x in biases)):.2f} "
              f"| {worst[1]:+.1f} ({worst[0]}) | {len(beyond)} | {cols} of {runs_n} runs |")


if __name__ == "__main__":
    main()
