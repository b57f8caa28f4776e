#!/usr/bin/python3
"""Writes the rosbag target's seeds (fuzz/seeds/rosbag/): the smallest bags of each layout the
readers take, a few messages each, written the way the devices' drivers and `rosbag record` leave
them by Python's rosbag (Debian's python3-rosbag) with plugins/ros/tests/driver_bag.py's message
classes, generated from the drivers' definitions (as the ros plugin's tests write their bags).

    fuzz/rosbag_seeds.py [OUT_DIR]      (default fuzz/seeds/rosbag)
"""
import json
import os
import subprocess
import sys
import tempfile

import rosbag
import rospy

HERE = os.path.dirname(os.path.abspath(__file__))
ROS = os.path.join(HERE, "..", "plugins", "ros")
sys.path.insert(0, os.path.join(ROS, "tests"))
import driver_bag  # noqa: E402

MSG = {"fsr_glove": [os.path.join(ROS, "msg", "fsr_glove")],
       "baxter_core_msgs": [os.path.join(ROS, "msg", "baxter_core_msgs")],
       "tf2_msgs": [os.path.join(ROS, "msg", "tf2_msgs")],
       "std_msgs": ["/usr/share/std_msgs/msg"], "geometry_msgs": ["/usr/share/geometry_msgs/msg"],
       "sensor_msgs": ["/usr/share/sensor_msgs/msg"]}
ORIGIN = 1500000000  # a 2017 second, as the lab's bags: a bag cannot hold time 0
IDENTITY = [0.0, 0.0, 0.0, 1.0]


def with_driver_bag(spec, out):
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(dict(spec, origin=ORIGIN), f)
    flags = [f"--msg={package}={d}" for package, dirs in MSG.items() for d in dirs]
    subprocess.run([sys.executable, os.path.join(ROS, "tests", "driver_bag.py"), f.name, out] + flags, check=True)
    os.unlink(f.name)


def glove(out, frames=4):
    # The driver's two unsynchronised topics: forces every 10 ms, unstamped orientations every 20 ms.
    forces = [0.01 * k for k in range(2 * frames)]
    poses = [0.02 * k for k in range(frames)]
    with_driver_bag({
        "force": {"topic": "/force_msg", "receive": forces, "stamp": forces,
                  "values": [[0.5 + 0.01 * s + k for s in range(26)] for k in range(len(forces))]},
        "poses": {"topic": "/tac_glove_imutracker_raw", "receive": poses, "quaternions": [[IDENTITY] * 15] * len(poses)},
        "status": {"topic": "/execution_status", "receive": [0.0, 0.05], "data": ["grasp", ""]},
    }, out)


def vicon(out, tf):
    times = [0.01 * k for k in range(3)]
    bodies = ["wrist/wrist", "bottle/bottle"]
    pose = [0.1, 0.2, 0.3] + IDENTITY
    if tf:
        spec = {"tf": {"topic": "/tf", "receive": times, "stamp": times,
                       "frames": [[{"child": f"vicon/{b}", "pose": pose} for b in bodies]] * len(times)}}
    else:
        spec = {"vicon": [{"topic": f"/vicon/{b}", "child": f"vicon/{b}", "receive": times, "stamp": times,
                           "poses": [pose] * len(times)} for b in bodies]}
    with_driver_bag(spec, out)


def robot(out):
    # Baxter's EndpointState and joint states with the gripper reading, the recorder's status labels.
    M = driver_bag.message_classes(MSG, ["baxter_core_msgs/EndpointState", "sensor_msgs/JointState", "std_msgs/String"])
    joints = [f"left_{j}" for j in ("s0", "s1", "e0", "e1", "w0", "w1", "w2")] + ["left_gripper"]
    with rosbag.Bag(out, "w") as bag:
        for k, label in enumerate(["approach", "approach", "twist", "twist"]):
            t = rospy.Time(ORIGIN, 10000000 * (k + 1))
            if k in (0, 2):
                bag.write("/execution_status", M["std_msgs/String"](data=label), t)
            j = M["sensor_msgs/JointState"]()
            j.header.stamp, j.name = t, joints
            j.position = [0.1 * i for i in range(7)] + [12.0 + 50 * k]
            bag.write("/robot/joint_states", j, t)
            e = M["baxter_core_msgs/EndpointState"]()
            e.header.stamp = t
            e.wrench.force.x, e.wrench.force.z, e.wrench.torque.z = 1.0 + k, -2.0, 0.1 * k
            bag.write("/robot/limb/left/endpoint_state", e, t)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "seeds", "rosbag")
    os.makedirs(out, exist_ok=True)
    glove(os.path.join(out, "glove.bag"))
    vicon(os.path.join(out, "vicon-topics.bag"), tf=False)
    vicon(os.path.join(out, "vicon-tf.bag"), tf=True)
    robot(os.path.join(out, "robot.bag"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
