#!/usr/bin/env python3
# Reads the log of bench/contact_density.sh. Per round: the rig's and the settles' CPU ns per
# particle-step and mean pair contacts per particle-step; each settle's cost line (ns per
# particle-step against contacts per particle-step, through its short run and the steps its long
# run took after that) and what the line predicts at the rig's density, whole run and per phase.
# Then the ratio rig / Hertz settle, min over min.
# Usage: bench/contact_density.py LOG
import json
import sys
from typing import NamedTuple


class CostLine(NamedTuple):
    base_ns: float     # ns per particle-step at no contact
    per_contact_ns: float

    def at(self, density):
        return self.base_ns + self.per_contact_ns * density


def ns_per_particle_step(run):
    return 1e9 * run['cpu_s'] / (run['particles'] * run['steps'])


def density(run):
    return run['mean_pair_contacts_per_particle']


def cost_line(short, long):
    """The line through the short run and the long run's steps after it (the same start)."""
    extra_steps = long['steps'] - short['steps']
    later_ns = 1e9 * (long['cpu_s'] - short['cpu_s']) / (long['particles'] * extra_steps)
    later_density = (density(long) * long['steps'] - density(short) * short['steps']) / extra_steps
    slope = (later_ns - ns_per_particle_step(short)) / (later_density - density(short))
    return CostLine(ns_per_particle_step(short) - slope * density(short), slope)


def read_rounds(path):
    rounds = []
    for line in open(path):
        kind, rest = line.split(' ', 1)
        run = json.loads(rest[rest.index('{'):])
        if kind == 'aor':
            rounds.append({'aor': run, 'load': rest.split()[1], 'settle': {}, 'settle--jkr': {}})
        else:
            rounds[-1][kind][run['steps']] = run
    return rounds


def settle_pair(runs):
    short, long = (runs[s] for s in sorted(runs))
    return short, long, cost_line(short, long)


def main(path):
    minima = []
    for r in read_rounds(path):
        aor = r['aor']
        phases = aor['phases']
        steps = sum(p['steps'] for p in phases.values())
        rig_density = sum(p['mean_pair_contacts_per_particle'] * p['steps'] for p in phases.values()) / steps
        _, hertz, hertz_line = settle_pair(r['settle'])
        _, jkr, jkr_line = settle_pair(r['settle--jkr'])
        rig = aor['ns_per_particle_step']
        print(f"{r['load']}: rig {rig:.2f} ns at {rig_density:.3f} contacts (aor {aor['aor_deg']!r}); "
              f"settle Hertz {ns_per_particle_step(hertz):.2f} ns at {density(hertz):.3f}, "
              f"JKR {ns_per_particle_step(jkr):.2f} ns at {density(jkr):.3f}; "
              f"rig / Hertz settle {rig / ns_per_particle_step(hertz):.3f}")
        for name, line in (('Hertz', hertz_line), ('JKR', jkr_line)):
            print(f"   {name} line: {line.base_ns:.2f} ns + {line.per_contact_ns:.2f} ns per contact; "
                  f"at the rig's density {line.at(rig_density):.2f} ns")
        for name, p in phases.items():
            d = p['mean_pair_contacts_per_particle']
            print(f"   {name}: {p['ns_per_particle_step']:.2f} ns at {d:.3f}, Hertz line {hertz_line.at(d):.2f}, "
                  f"JKR line {jkr_line.at(d):.2f}, a rebuild every {p['steps'] / max(1, p['neighbor_rebuilds']):.0f} steps")
        minima.append((rig, ns_per_particle_step(hertz), ns_per_particle_step(jkr)))
    if minima:
        rig, hertz, jkr = (min(m[k] for m in minima) for k in range(3))
        print(f"min / min: rig {rig:.2f}, Hertz settle {hertz:.2f}, JKR settle {jkr:.2f} ns; "
              f"rig / Hertz settle {rig / hertz:.3f}, rig / JKR settle {rig / jkr:.3f}")


if __name__ == '__main__':
    main(sys.argv[1])
