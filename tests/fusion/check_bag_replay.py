"""The bag path against the in-process run (issue: "a simulator bag replayed through the bag path
gives the same trajectory as the in-process run of the same scenario, within 1e-9 m").

  check_bag_replay.py --cli fire_livwo --scenario S.yaml --mode all --max-time 12 --out DIR

Simulates S into DIR/sim (`fire_livwo sim`), runs the mode on DIR/sim/sim.bag (`run --bag`) and on
the scenario in process (`run --scenario`), and compares trajectory.tum pose by pose: the same
stamps, positions within 1e-9 m, quaternions within 1e-9, and frames.csv's mode and tracking
columns equal. Standard library only.
"""
import argparse
import csv
import os
import subprocess
import sys

TOL = 1e-9


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit("command failed (%d): %s\n%s\n%s" % (p.returncode, " ".join(cmd), p.stdout[-2000:],
                                                     p.stderr[-2000:]))


def poses(path):
    out = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if not line.strip() or line.startswith("#"):
                continue
            v = [float(x) for x in line.split()]
            if len(v) != 8:
                sys.exit("%s:%d: expected 8 values (t x y z qx qy qz qw), got %d" % (path, n, len(v)))
            out.append(v)
    return out


def frame_columns(path, names):
    with open(path) as f:
        return [tuple(r[c] for c in names) for r in csv.DictReader(f)]


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--cli", required=True)
    a.add_argument("--scenario", required=True)
    a.add_argument("--mode", default="all")
    a.add_argument("--max-time", default="12")
    a.add_argument("--out", required=True)
    o = a.parse_args()
    sim, bag, live = (os.path.join(o.out, d) for d in ("sim", "bag", "in_process"))
    common = ["--mode", o.mode, "--max-time", o.max_time, "--no-figures", "--quiet"]
    run([o.cli, "sim", "--scenario", o.scenario, "--out", sim])
    run([o.cli, "run", "--bag", os.path.join(sim, "sim.bag"), "--out", bag] + common)
    run([o.cli, "run", "--scenario", o.scenario, "--out", live] + common)

    pb = poses(os.path.join(bag, "trajectory.tum"))
    pl = poses(os.path.join(live, "trajectory.tum"))
    if len(pb) < 50 or len(pb) != len(pl):
        sys.exit("pose counts differ or too few: bag %d, in process %d" % (len(pb), len(pl)))
    dt = max(abs(x[0] - y[0]) for x, y in zip(pb, pl))
    dp = max(max(abs(x[i] - y[i]) for i in (1, 2, 3)) for x, y in zip(pb, pl))
    dq = max(max(abs(x[i] - y[i]) for i in (4, 5, 6, 7)) for x, y in zip(pb, pl))
    print("%d poses: max |dt| %.3g s, max |dp| %.3g m, max |dq| %.3g" % (len(pb), dt, dp, dq))
    if dt > TOL or dp > TOL or dq > TOL:
        sys.exit("the bag path differs from the in-process run beyond %g" % TOL)
    cols = ("mode", "tracking", "status")
    fb = frame_columns(os.path.join(bag, "frames.csv"), cols)
    fl = frame_columns(os.path.join(live, "frames.csv"), cols)
    if fb != fl:
        first = next(i for i, (x, y) in enumerate(zip(fb, fl)) if x != y) if len(fb) == len(fl) else -1
        sys.exit("frames.csv %s differ (rows %d / %d, first difference at row %d)" %
                 ("/".join(cols), len(fb), len(fl), first))
    modes = sorted(set(r[0] for r in fb))
    print("frames.csv: %d rows, the same mode / tracking / status on each (%s)" %
          (len(fb), ", ".join(modes)))


if __name__ == "__main__":
    main()
