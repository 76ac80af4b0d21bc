#!/usr/bin/env python3
"""Writes ROS1 bags with Debian's rosbag (python3-rosbag) from a CARMEN ROBOTLASER1 log, and
a CARMEN export of exactly the same scans and poses, for tests/tools/track_command_test.cc.

  carmen_to_bag.py LOG OUT_DIR [--max-scans N] [--mount X,Y,THETA]

LOG's laser poses are taken as the laser's; the robot (base_link) is placed so that the
laser sits at MOUNT (metres, radians) on it: robot = laser o mount^-1. Written to OUT_DIR:
  odom.bag    /scan (sensor_msgs/LaserScan, frame laser), /odom (nav_msgs/Odometry,
              odom -> base_link, one per scan at its stamp), /tf_static (base_link -> laser)
  tf.bag      the same with the poses on /tf (odom -> base_link) instead of /odom
  carmen.log  ROBOTLASER1: the same ranges, angles (float32, as the bag holds them), the
              robot poses, laser = robot o mount (the project's Pose2D::Compose), stamps
              (a log starting at time 0 is shifted by 1000 s: ROS times start after 0).
Exit 3 (with one line) when rosbag or the message modules are missing.
"""
import gzip
import math
import struct
import sys

try:
    import genpy
    import rosbag
    from geometry_msgs.msg import TransformStamped
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import LaserScan
    from tf2_msgs.msg import TFMessage
except ImportError as e:  # the test skips on exit 3
    print("python3-rosbag or the ROS message modules are missing: %s" % e)
    sys.exit(3)


def f32(v):
    return struct.unpack("<f", struct.pack("<f", v))[0]


def normalize(a):
    a = math.remainder(a, 2.0 * math.pi)
    return a + 2.0 * math.pi if a <= -math.pi else a


def compose(p, q):  # p o q, as common/pose2d.h computes it
    c, s = math.cos(p[2]), math.sin(p[2])
    return (c * q[0] - s * q[1] + p[0], s * q[0] + c * q[1] + p[1], normalize(p[2] + q[2]))


def inverse(p):
    c, s = math.cos(p[2]), math.sin(p[2])
    return (-(c * p[0] + s * p[1]), -(-s * p[0] + c * p[1]), normalize(-p[2]))


def quaternion(yaw):
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def records(path, max_scans):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        for line in f:
            w = line.split()
            if not w or w[0] != "ROBOTLASER1":
                continue
            n = int(w[8])
            ranges = [float(v) for v in w[9:9 + n]]
            m = int(w[9 + n])
            i = 10 + n + m
            yield {
                "start": float(w[2]), "res": float(w[4]), "max_range": float(w[5]),
                "ranges": ranges, "laser": tuple(float(v) for v in w[i:i + 3]),
                "stamp": float(w[i + 11]),
            }
            max_scans -= 1
            if max_scans == 0:
                return


def transform(stamp, parent, child, pose):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y = pose[0], pose[1]
    q = quaternion(pose[2])
    t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = q
    return t


def main(argv):
    args = argv[1:]
    max_scans, mount = 0, (0.0, 0.0, 0.0)
    if "--max-scans" in args:
        k = args.index("--max-scans")
        max_scans = int(args[k + 1])
        del args[k:k + 2]
    if "--mount" in args:
        k = args.index("--mount")
        mount = tuple(float(v) for v in args[k + 1].split(","))
        del args[k:k + 2]
    if len(args) != 2:
        print(__doc__)
        return 2
    log, out = args
    scans = list(records(log, max_scans))
    if not scans:
        print("%s: no ROBOTLASER1 record" % log)
        return 1
    # ROS times start after 0 (rosbag's C++ reader drops a message at time 0): a log that
    # starts at 0 (lookout sim) is shifted by 1000 s, in the bags and the export alike.
    if scans[0]["stamp"] < 1:
        for r in scans:
            r["stamp"] += 1000.0
    odom_bag = rosbag.Bag(out + "/odom.bag", "w")
    tf_bag = rosbag.Bag(out + "/tf.bag", "w")
    carmen = open(out + "/carmen.log", "w")
    t0 = genpy.Time(int(scans[0]["stamp"]), 0)
    static = TFMessage(transforms=[transform(t0, "base_link", "laser", mount)])
    odom_bag.write("/tf_static", static, t0)
    tf_bag.write("/tf_static", static, t0)
    for k, r in enumerate(scans):
        sec = int(r["stamp"])
        nsec = min(int(round((r["stamp"] - sec) * 1e9)), 999999999)
        stamp = genpy.Time(sec, nsec)
        t = sec + 1e-9 * nsec  # what a reader of the bag computes
        robot = compose(r["laser"], inverse(mount))
        laser = compose(robot, mount)
        start, res = f32(r["start"]), f32(r["res"])
        ranges = [f32(v) for v in r["ranges"]]
        s = LaserScan()
        s.header.seq, s.header.stamp, s.header.frame_id = k, stamp, "laser"
        s.angle_min, s.angle_increment = start, res
        s.angle_max = start + res * (len(ranges) - 1)
        s.range_min, s.range_max = 0.0, r["max_range"]
        s.ranges = ranges
        o = Odometry()
        o.header.stamp, o.header.frame_id, o.child_frame_id = stamp, "odom", "base_link"
        o.pose.pose.position.x, o.pose.pose.position.y = robot[0], robot[1]
        q = quaternion(robot[2])
        o.pose.pose.orientation.x, o.pose.pose.orientation.y = q[0], q[1]
        o.pose.pose.orientation.z, o.pose.pose.orientation.w = q[2], q[3]
        odom_bag.write("/odom", o, stamp)
        odom_bag.write("/scan", s, stamp)
        tf_bag.write("/tf", TFMessage(transforms=[transform(stamp, "odom", "base_link", robot)]), stamp)
        tf_bag.write("/scan", s, stamp)
        fov = res * (len(ranges) - 1)
        carmen.write("ROBOTLASER1 0 %r %r %r %r 0.01 0 %d %s 0 %r %r %r %r %r %r 0 0 0 0 0 %r lookout %r\n" % (
            start, fov, res, r["max_range"], len(ranges), " ".join(repr(v) for v in ranges),
            laser[0], laser[1], laser[2], robot[0], robot[1], robot[2], t, t))
    odom_bag.close()
    tf_bag.close()
    carmen.close()
    print("%d scans" % len(scans))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
