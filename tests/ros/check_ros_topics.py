#!/usr/bin/python3
"""Listens to fire_livwo_node's output topics and checks them (tests/ros/check_ros_node.sh).

Writes READY_FILE once it hears the node (its latched status), then records until STOP_FILE
appears, then checks: enough odometry messages, all finite with a positive covariance, the
positions within MAX_ERROR_M of the ground truth (TUM, interpolated at the stamps), the path
growing, the mode a known one, the status never 'failed', TF, registered scans, the map and O_G
received. Prints every figure; exit status 0 when all checks pass, 1 otherwise.
"""
import argparse
import bisect
import math
import os
import sys
import time

import rospy
from nav_msgs.msg import Odometry, Path
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64, String, UInt64
from tf2_msgs.msg import TFMessage

KNOWN_MODES = {"full", "lio", "base", "livr", "livw", "livrw", "rio", "all"}


def read_tum(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            v = [float(x) for x in line.split()]
            rows.append((v[0], v[1], v[2], v[3]))
    rows.sort()
    return rows


def interpolate(gt, t):
    ts = [r[0] for r in gt]
    i = bisect.bisect_left(ts, t)
    if i == 0 or i == len(gt):
        return None
    a, b = gt[i - 1], gt[i]
    w = (t - a[0]) / (b[0] - a[0])
    return tuple(a[k] + w * (b[k] - a[k]) for k in (1, 2, 3))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ns", default="/fire_livwo")
    ap.add_argument("--gt", required=True)
    ap.add_argument("--min-odometry", type=int, default=50)
    ap.add_argument("--max-error-m", type=float, default=1.0)
    ap.add_argument("--min-problems", type=int, default=0)
    ap.add_argument("--ready-file", required=True)
    ap.add_argument("--stop-file", required=True)
    ap.add_argument("--timeout-s", type=float, default=240.0)
    args = ap.parse_args(rospy.myargv()[1:])

    rospy.init_node("fire_livwo_check", anonymous=True, disable_signals=True)
    odo, paths, modes, status, scans, maps, o_g, tf = [], [], [], [], [], [], [], []
    ns = args.ns
    rospy.Subscriber(ns + "/odometry", Odometry, odo.append, queue_size=10000)
    rospy.Subscriber(ns + "/path", Path, lambda m: paths.append(len(m.poses)), queue_size=10000)
    rospy.Subscriber(ns + "/mode", String, lambda m: modes.append(m.data), queue_size=10000)
    rospy.Subscriber(ns + "/status", String, lambda m: status.append(m.data), queue_size=10000)
    rospy.Subscriber(ns + "/registered_scan", PointCloud2, lambda m: scans.append(m.width),
                     queue_size=100)
    rospy.Subscriber(ns + "/map", PointCloud2, lambda m: maps.append(m.width), queue_size=10)
    rospy.Subscriber(ns + "/o_g", Float64, lambda m: o_g.append(m.data), queue_size=10000)
    rospy.Subscriber("/tf", TFMessage, lambda m: tf.append(m), queue_size=10000)
    problems = []
    rospy.Subscriber(ns + "/input_problems", UInt64, lambda m: problems.append(m.data),
                     queue_size=100)

    start = time.time()
    while not status:
        if time.time() - start > 60.0:
            print("check: no status message from the node within 60 s")
            return 1
        time.sleep(0.05)
    with open(args.ready_file, "w") as f:
        f.write("ready\n")
    while not os.path.exists(args.stop_file):
        if time.time() - start > args.timeout_s:
            print("check: no stop file within %.0f s" % args.timeout_s)
            return 1
        time.sleep(0.1)
    time.sleep(0.5)  # the last messages in flight

    gt = read_tum(args.gt)
    failures = []

    def check(ok, what):
        print("check: %-60s %s" % (what, "ok" if ok else "FAILED"))
        if not ok:
            failures.append(what)

    n = len(odo)
    check(n >= args.min_odometry, "odometry messages: %d (>= %d)" % (n, args.min_odometry))
    finite = all(
        all(math.isfinite(v) for v in (m.pose.pose.position.x, m.pose.pose.position.y,
                                       m.pose.pose.position.z, m.pose.pose.orientation.w,
                                       m.pose.pose.orientation.x, m.pose.pose.orientation.y,
                                       m.pose.pose.orientation.z, m.twist.twist.linear.x,
                                       m.twist.twist.linear.y, m.twist.twist.linear.z))
        and all(math.isfinite(c) for c in m.pose.covariance)
        and all(m.pose.covariance[7 * i] > 0.0 for i in range(6)) for m in odo)
    check(n > 0 and finite, "odometry finite, pose covariance diagonal > 0")
    frames_ok = all(m.header.frame_id == "odom" and m.child_frame_id == "base_link" for m in odo)
    check(n > 0 and frames_ok, "odometry frames odom -> base_link")
    stamps = [m.header.stamp.to_sec() for m in odo]
    check(n > 0 and all(b > a for a, b in zip(stamps, stamps[1:])), "odometry stamps increasing")
    errors = []
    for m in odo:
        g = interpolate(gt, m.header.stamp.to_sec())
        if g is None:
            continue
        p = m.pose.pose.position
        errors.append(math.sqrt((p.x - g[0]) ** 2 + (p.y - g[1]) ** 2 + (p.z - g[2]) ** 2))
    if errors:
        print("check: position error vs ground truth: mean %.3f m, max %.3f m over %d poses"
              % (sum(errors) / len(errors), max(errors), len(errors)))
    check(len(errors) >= min(n, args.min_odometry) and errors and max(errors) < args.max_error_m,
          "position error < %.2f m at every pose" % args.max_error_m)
    if odo:
        a, b = odo[0].pose.pose.position, odo[-1].pose.pose.position
        travelled = math.sqrt((b.x - a.x) ** 2 + (b.y - a.y) ** 2 + (b.z - a.z) ** 2)
        print("check: first to last pose %.2f m" % travelled)
    grows = len(paths) >= 2 and all(b >= a for a, b in zip(paths, paths[1:])) and \
        paths[-1] > paths[0]
    check(grows, "path grows: %s poses" % (
        "%d -> %d over %d messages" % (paths[0], paths[-1], len(paths)) if paths else "none"))
    check(bool(modes) and set(modes) <= KNOWN_MODES, "mode known: %s" % sorted(set(modes)))
    check(bool(status) and not any(s.startswith("failed") for s in status)
          and "tracking" in status, "status: %s" % sorted(set(status)))
    check(len(tf) >= args.min_odometry and all(
        t.transforms and t.transforms[0].child_frame_id == "base_link" for t in tf),
        "tf odom -> base_link: %d messages" % len(tf))
    check(len(scans) > 0 and max(scans) > 100, "registered scans: %d (largest %d points)"
          % (len(scans), max(scans) if scans else 0))
    check(len(maps) > 0 and max(maps) > 100, "maps: %d (largest %d points)"
          % (len(maps), max(maps) if maps else 0))
    check(len(o_g) >= args.min_odometry and any(math.isfinite(v) for v in o_g),
          "O_G: %d messages" % len(o_g))
    check(max(problems, default=0) >= args.min_problems,
          "input problems counted: %d (>= %d)" % (max(problems, default=0), args.min_problems))
    print("check: %s" % ("all passed" if not failures else "%d FAILED" % len(failures)))
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
