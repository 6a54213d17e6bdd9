"""Bytes per particle and growth over a run (issue 5, target 4; docs/performance.md, "Memory").

Runs condition 1 (the preset, or with KEY=VALUE overrides) in a fresh Python process at two
flume lengths, reads the resident set (VmRSS, /proc/self/status) after 50 steps, and takes
the slope between the two sizes as the bytes each particle costs. The shorter run then goes
on for STEPS more steps and prints its resident set every STEPS/4 steps, so growth over a run
shows. Linux only (reads /proc).

Usage: python tools/memory_per_particle.py [--steps 8000] [--lengths 0.2 2.0] [KEY=VALUE ...]
"""
import argparse
import json
import subprocess
import sys

from flumesph.cli import parse_sets

CHILD = r"""
import json, sys
from flumesph import Case, Simulation

def rss():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) * 1024

length, steps, overrides = float(sys.argv[1]), int(sys.argv[2]), json.loads(sys.argv[3])
case = Case.preset("condition-1").with_overrides({**overrides, "domain.length": length})
sim = Simulation(case)
n = len(sim.particles()["x"])
sim.advance_to(50 * sim.dt)
out = {"n": n, "rss": [(sim.steps, rss())]}
for k in range(4 if steps else 0):
    sim.advance_to(sim.time + (steps // 4) * sim.dt)
    out["rss"].append((sim.steps, rss()))
print(json.dumps(out))
"""


def run(length: float, steps: int, overrides: dict) -> dict:
    res = subprocess.run([sys.executable, "-c", CHILD, str(length), str(steps), json.dumps(overrides)], capture_output=True, text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=8000, help="steps of the growth check (default 8000)")
    parser.add_argument("--lengths", type=float, nargs=2, default=(0.2, 2.0), help="the two flume lengths, m")
    parser.add_argument("overrides", nargs="*", help="KEY=VALUE case overrides (values as TOML)")
    args = parser.parse_args()
    overrides = parse_sets(args.overrides)
    small = run(args.lengths[0], args.steps, overrides)
    large = run(args.lengths[1], 0, overrides)
    (n1, r1), (n2, r2) = (small["n"], small["rss"][0][1]), (large["n"], large["rss"][0][1])
    print(f"{n1} particles: {r1 / 1e6:.1f} MB; {n2} particles: {r2 / 1e6:.1f} MB; slope {(r2 - r1) / (n2 - n1):.0f} bytes per particle")
    print("growth of the smaller run: " + ", ".join(f"step {s}: {r / 1e6:.2f} MB" for s, r in small["rss"]))


if __name__ == "__main__":
    main()
