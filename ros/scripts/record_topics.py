#!/usr/bin/env python3
"""Records what lookout_node publishes, as JSON lines, for tests and for the docs' render.

  record_topics.py OUT.jsonl SECONDS [NODE]     (NODE: the node's name, default lookout_node)

Subscribes to NODE's tracks (geometry_msgs/PoseArray), target (PointStamped),
target_is_person (Bool), pan_command and pan (JointState), grid (OccupancyGrid) and
objects (MarkerArray), and the robot's /odom (nav_msgs/Odometry), and writes one line per message: {"topic", "stamp", "wall", ...}.
Ends after SECONDS of wall time (or at Ctrl-C). Needs rospy and the message modules
(python3-rospy, python3-geometry-msgs, python3-nav-msgs, python3-sensor-msgs,
python3-visualization-msgs): exit 3 with one line when they are missing.
"""
import json
import math
import sys
import threading
import time

try:
    import rospy
    from geometry_msgs.msg import PointStamped, PoseArray
    from nav_msgs.msg import OccupancyGrid, Odometry
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Bool
    from visualization_msgs.msg import MarkerArray
except ImportError as e:
    print("rospy or the ROS message modules are missing: %s" % e)
    sys.exit(3)


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    out_path, seconds = argv[1], float(argv[2])
    node = argv[3] if len(argv) > 3 else "lookout_node"
    out = open(out_path, "w")
    lock = threading.Lock()
    start = time.time()

    def write(topic, stamp, **fields):
        line = {"topic": topic, "stamp": stamp.to_sec(), "wall": time.time() - start}
        line.update(fields)
        with lock:
            out.write(json.dumps(line) + "\n")
            out.flush()

    def tracks(m):
        write("tracks", m.header.stamp, poses=[[p.position.x, p.position.y] for p in m.poses])

    def target(m):
        write("target", m.header.stamp, x=m.point.x, y=m.point.y)

    def person(m):
        write("target_is_person", rospy.Time(0), data=m.data)

    def joint(name):
        return lambda m: write(name, m.header.stamp, name=list(m.name), position=list(m.position))

    def grid(m):
        write("grid", m.header.stamp, width=m.info.width, height=m.info.height, resolution=m.info.resolution,
              origin=[m.info.origin.position.x, m.info.origin.position.y], data=list(m.data))

    def objects(m):
        write("objects", m.markers[0].header.stamp if m.markers else rospy.Time(0),
              markers=[[k.ns, k.id, k.type, k.pose.position.x, k.pose.position.y] for k in m.markers if k.action == 0])

    def odom(m):
        q = m.pose.pose.orientation
        yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        write("odom", m.header.stamp, pose=[m.pose.pose.position.x, m.pose.pose.position.y, yaw])

    rospy.init_node("lookout_recorder", anonymous=True, disable_signals=True)
    rospy.Subscriber("/%s/tracks" % node, PoseArray, tracks, queue_size=100)
    rospy.Subscriber("/%s/target" % node, PointStamped, target, queue_size=100)
    rospy.Subscriber("/%s/target_is_person" % node, Bool, person, queue_size=100)
    rospy.Subscriber("/%s/pan_command" % node, JointState, joint("pan_command"), queue_size=100)
    rospy.Subscriber("/%s/pan" % node, JointState, joint("pan"), queue_size=100)
    rospy.Subscriber("/%s/grid" % node, OccupancyGrid, grid, queue_size=5)
    rospy.Subscriber("/%s/objects" % node, MarkerArray, objects, queue_size=100)
    rospy.Subscriber("/odom", Odometry, odom, queue_size=100)
    try:
        while time.time() - start < seconds and not rospy.is_shutdown():
            time.sleep(0.05)
    except KeyboardInterrupt:
        pass
    rospy.signal_shutdown("done")
    with lock:
        out.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
