#!/usr/bin/python3
"""Where the AoR's seed scatter comes from: per parameter set with >= 8 seeds in a campaign
database, the envelope angle's seed sd (95 % chi-square interval), the other estimators' sd, and,
standardised within each set, the angle's correlation with the fill height, heap height and base
radius (docs/RESOLUTION.md, "Where the heaps' scatter comes from").

Usage: bench/heap_scatter.py DB   (e.g. the database bench/hidden_effects.sh --keep DIR leaves in DIR)
"""
import collections
import json
import sqlite3
import sys

import numpy as np
from scipy import stats


def sets_of(db_path, min_seeds=8):
    db = sqlite3.connect(db_path)
    rows = db.execute("select point_id, result_json from runs where status = 'done' "
                      "and result_json like '%fill_height_m%'").fetchall()
    by_point = collections.defaultdict(list)
    for point, text in rows:
        r = json.loads(text)
        if "estimators" not in r:
            continue
        e = r["estimators"]
        by_point[point].append((e["envelope"]["deg"], r["fill_height_m"], r["heap_height_m"], r["base_radius_m"],
                                e["views"]["deg"], e["sectors"]["deg"]))
    seen, out = set(), []
    for runs in by_point.values():  # campaigns share runs through the cache: one copy of each set
        a = np.array(runs)
        key = (round(a[:, 0].mean(), 9), len(a))
        if len(a) >= min_seeds and key not in seen:
            seen.add(key)
            out.append(a)
    return out


def sd_interval(ss, df):
    return np.sqrt(ss / stats.chi2.ppf(0.975, df)), np.sqrt(ss / stats.chi2.ppf(0.025, df))


def main(db_path):
    sets = sets_of(db_path)
    if not sets:
        sys.exit("no parameter set with >= 8 finished AoR runs in " + db_path)
    ss_all, df_all, z = 0.0, 0, []
    for a in sets:
        n, sd = len(a), a[:, 0].std(ddof=1)
        lo, hi = sd_interval((n - 1) * sd * sd, n - 1)
        print(f"n {n} envelope {a[:, 0].mean():.2f} sd {sd:.2f} [{lo:.2f}, {hi:.2f}]  views sd {a[:, 4].std(ddof=1):.2f}"
              f"  sectors sd {a[:, 5].std(ddof=1):.2f}  fill {1e3 * a[:, 1].mean():.1f} +- {1e3 * a[:, 1].std(ddof=1):.2f} mm")
        ss_all += (n - 1) * sd * sd
        df_all += n - 1
        z.append((a - a.mean(0)) / a.std(0, ddof=1))
    r = np.corrcoef(np.vstack(z).T)[0]
    lo, hi = sd_interval(ss_all, df_all)
    print(f"pooled sd {np.sqrt(ss_all / df_all):.2f} on {df_all} df [{lo:.2f}, {hi:.2f}]; correlation of the angle with "
          f"fill height {r[1]:.2f}, heap height {r[2]:.2f}, base radius {r[3]:.2f} ({sum(map(len, sets))} heaps)")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
