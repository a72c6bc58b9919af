#!/usr/bin/env python3
# Reads the log of bench/contact_density.sh: per round, the rig and settle ns per particle-step,
# their mean pair contacts per particle-step, each settle's cost line (ns per particle-step
# against contacts per particle-step, from its first 5,000 steps and the 15,000 after) and what
# it predicts at the rig's density; then the ratio rig / Hertz settle, min over min.
import json
import sys

runs = []  # per round
cur = None
for line in open(sys.argv[1]):
    kind, rest = line.split(' ', 1)
    j = json.loads(rest[rest.index('{'):])
    if kind == 'aor':
        cur = {'aor': j, 'load': rest.split()[1]}
        runs.append(cur)
    else:
        st = int(rest.split()[0])
        cur[(kind, st)] = j
def ns(j): return 1e9 * j['cpu_s'] / (j['particles'] * j['steps'])
def line_of(a, b):
    # interval 0-5000 from run a (5000 steps), interval 5000-20000 from b minus a
    c1, d1 = ns(a), a['mean_pair_contacts_per_particle']
    n = a['particles']
    t2 = (b['cpu_s'] - a['cpu_s']) * 1e9 / (n * (b['steps'] - a['steps']))
    d2 = (b['mean_pair_contacts_per_particle'] * b['steps'] - d1 * a['steps']) / (b['steps'] - a['steps'])
    slope = (t2 - c1) / (d2 - d1)
    return (c1, d1, t2, d2, slope, c1 - slope * d1)
rows = []
for r in runs:
    a = r['aor']
    ph = a['phases']
    steps = sum(p['steps'] for p in ph.values())
    dens = sum(p['mean_pair_contacts_per_particle'] * p['steps'] for p in ph.values()) / steps
    wdens = sum(p['mean_wall_contacts_per_particle'] * p['steps'] for p in ph.values()) / steps
    h20, j20 = r[('settle', 20000)], r[('settle--jkr', 20000)]
    hl = line_of(r[('settle', 5000)], h20); jl = line_of(r[('settle--jkr', 5000)], j20)
    rig = a['ns_per_particle_step']
    print(f"load {r['load']}: rig {a['cpu_s']:.1f} s {rig:.2f} ns (pairs {dens:.3f}, walls {wdens:.3f}, aor {a['aor_deg']!r}); "
          f"settle H {h20['cpu_s']:.2f} s {ns(h20):.2f} ns (pairs {h20['mean_pair_contacts_per_particle']:.3f}); "
          f"J {j20['cpu_s']:.2f} s {ns(j20):.2f} ns (pairs {j20['mean_pair_contacts_per_particle']:.3f}); ratio {rig/ns(h20):.3f}")
    print("   Hertz line: (%.2f ns at %.3f, %.2f ns at %.3f) slope %.2f ns per contact, base %.2f -> rig pred %.2f" % (hl[0], hl[1], hl[2], hl[3], hl[4], hl[5], hl[5] + hl[4] * dens))
    print("   JKR   line: (%.2f ns at %.3f, %.2f ns at %.3f) slope %.2f ns per contact, base %.2f -> rig pred %.2f" % (jl[0], jl[1], jl[2], jl[3], jl[4], jl[5], jl[5] + jl[4] * dens))
    for k, p in ph.items():
        print(f"   {k}: {p['ns_per_particle_step']:.2f} ns, pairs {p['mean_pair_contacts_per_particle']:.3f}, Hertz pred {hl[5]+hl[4]*p['mean_pair_contacts_per_particle']:.2f}, JKR pred {jl[5]+jl[4]*p['mean_pair_contacts_per_particle']:.2f}, rebuild every {p['steps']/max(1,p['neighbor_rebuilds']):.0f} steps")
    rows.append((rig, ns(h20), ns(j20)))
if rows:
    print("min rig %.2f, min settle H %.2f, J %.2f: ratio min/min %.3f (JKR settle %.3f)" % (min(r[0] for r in rows), min(r[1] for r in rows), min(r[2] for r in rows), min(r[0] for r in rows)/min(r[1] for r in rows), min(r[0] for r in rows)/min(r[2] for r in rows)))
