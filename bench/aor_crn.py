#!/usr/bin/env python3
"""Common random numbers on the AoR rig (issue 14, part 3): do two parameter points run with the
same seed (the same rain packing) give correlated angles? Under CRN an effect y(x1) - y(x2) has
variance var1 + var2 - 2 rho sd1 sd2, so CRN pays only if rho > 0 (Chen, Ankenman & Nelson, ACM
TOMACS 22(2), 2012). Reads the resolution study's CSV (bench/aor_resolution.sh), where every
radius / exponent / rolling set ran Table 6 and the PB low / high surface energy with the same
seeds, and prints per pair of points the seed correlation and the variance ratio CRN / independent
of their difference, then the pooled correlation (Fisher z, weights n - 3) with its 95 % interval.
The pairs share points, so the interval is optimistic, not conservative.

Usage: bench/aor_crn.py [CSV] [--estimator envelope]
"""
import csv
import itertools
import math
import statistics
import sys
from collections import defaultdict


def corr(a, b):
    ma, mb = statistics.mean(a), statistics.mean(b)
    sa = math.sqrt(sum((x - ma) ** 2 for x in a))
    sb = math.sqrt(sum((y - mb) ** 2 for y in b))
    return sum((x - ma) * (y - mb) for x, y in zip(a, b)) / (sa * sb)


def main(argv):
    path, estimator = "docs/resolution/aor_resolution.csv", "envelope"
    args = list(argv)
    while args:
        a = args.pop(0)
        if a == "--estimator":
            estimator = args.pop(0)
        else:
            path = a
    sets = defaultdict(lambda: defaultdict(dict))
    for r in csv.DictReader(open(path)):
        if r["ok"] != "true" or not r.get(estimator + "_deg"):
            continue
        key = (r["radius_mm"], r["gamma_exponent"], r.get("rolling") or "epsd")
        sets[key][r["point"]][int(r["seed"])] = float(r[estimator + "_deg"])
    print(f"| radius mm | K | rolling | points | seeds | seed correlation | var(diff) CRN / independent |")
    print("|---|---|---|---|---|---|---|")
    pooled = []
    for key, points in sorted(sets.items()):
        for p1, p2 in itertools.combinations(sorted(points), 2):
            seeds = sorted(set(points[p1]) & set(points[p2]))
            if len(seeds) < 4:
                continue
            a = [points[p1][s] for s in seeds]
            b = [points[p2][s] for s in seeds]
            rho = corr(a, b)
            ratio = statistics.variance([x - y for x, y in zip(a, b)]) / (statistics.variance(a) + statistics.variance(b))
            print(f"| {key[0]} | {key[1]} | {key[2]} | {p1} / {p2} | {len(seeds)} | {rho:+.2f} | {ratio:.2f} |")
            pooled.append((math.atanh(max(min(rho, 0.999), -0.999)), len(seeds)))
    if not pooled:
        print("no pair of points with >= 4 common seeds", file=sys.stderr)
        return 1
    w = sum(n - 3 for _, n in pooled)
    z = sum(zi * (n - 3) for zi, n in pooled) / w
    half = 1.96 / math.sqrt(w)
    lo, mid, hi = math.tanh(z - half), math.tanh(z), math.tanh(z + half)
    print(f"\npooled seed correlation ({estimator}): {mid:+.2f}, 95 % interval [{lo:+.2f}, {hi:+.2f}] over {len(pooled)} pairs;"
          f" variance of an effect under CRN ~ {1 - mid:.2f} x independent ([{1 - hi:.2f}, {1 - lo:.2f}])")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
