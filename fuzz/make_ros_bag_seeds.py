#!/usr/bin/env python3
"""Writes the ros_bag fuzzer's seed corpus (fuzz/corpus/ros_bag/) with Debian's rosbag
(python3-rosbag; run with the system python): three small bags, each three 9-beam
sensor_msgs/LaserScan messages on /scan with the robot's poses on /odom (nav_msgs/Odometry)
or on /tf, and the laser mount on /tf_static, one per chunk compression (none, bz2, lz4),
so that the fuzzer starts from every record kind and every path of the reader
(datasets/ros_bag_reader.h). Deterministic: fixed stamps and values.

  /usr/bin/python3 fuzz/make_ros_bag_seeds.py fuzz/corpus/ros_bag
"""
import math
import os
import sys

import genpy
import rosbag
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage


def transform(stamp, parent, child, x, y, yaw):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x = x
    t.transform.translation.y = y
    t.transform.rotation.z = math.sin(yaw / 2)
    t.transform.rotation.w = math.cos(yaw / 2)
    return t


def write(path, compression, poses_on_tf):
    with rosbag.Bag(path, "w", compression=compression) as bag:
        t0 = genpy.Time(1000, 0)
        bag.write("/tf_static", TFMessage([transform(t0, "base_link", "laser", 0.1, 0.0, 0.0)]), t0)
        for k in range(3):
            stamp = t0 + genpy.Duration(0, 25000000 * k)
            x, yaw = 0.02 * k, 0.01 * k
            if poses_on_tf:
                bag.write("/tf", TFMessage([transform(stamp, "odom", "base_link", x, 0.0, yaw)]), stamp)
            else:
                o = Odometry()
                o.header.stamp = stamp
                o.header.frame_id = "odom"
                o.child_frame_id = "base_link"
                o.pose.pose.position.x = x
                o.pose.pose.orientation.z = math.sin(yaw / 2)
                o.pose.pose.orientation.w = math.cos(yaw / 2)
                bag.write("/odom", o, stamp)
            s = LaserScan()
            s.header.stamp = stamp
            s.header.frame_id = "laser"
            s.angle_min, s.angle_increment = -math.pi / 2, math.pi / 8
            s.angle_max = s.angle_min + 8 * s.angle_increment
            s.scan_time, s.time_increment = 0.025, 0.0
            s.range_min, s.range_max = 0.1, 30.0
            # REP 117 readings among the ranges: no return (+inf), invalid (NaN, -inf).
            s.ranges = [2.0 + 0.1 * i + 0.01 * k for i in range(6)] + [float("inf"), float("nan"), float("-inf")]
            s.intensities = []
            bag.write("/scan", s, stamp)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "fuzz/corpus/ros_bag"
    os.makedirs(out, exist_ok=True)
    write(os.path.join(out, "odom_none.bag"), "none", False)
    write(os.path.join(out, "odom_bz2.bag"), "bz2", False)
    write(os.path.join(out, "tf_lz4.bag"), "lz4", True)


if __name__ == "__main__":
    main()
