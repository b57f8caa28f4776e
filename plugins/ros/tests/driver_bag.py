#!/usr/bin/python3
"""Writes a bag the way the devices' own ROS drivers and `rosbag record` leave one, with Python's
rosbag (Debian's python3-rosbag), so that the C++ readers are tested on files another program
wrote. The message classes are generated at run time by genpy from the drivers' .msg
definitions, with the md5 sums genmsg computes for them: nothing here shares code with the C++
writer.

    driver_bag.py SPEC.json OUT.bag --msg PACKAGE=DIR ...
    driver_bag.py --md5 TYPE --msg PACKAGE=DIR ...     (prints genmsg's md5 sum of TYPE)

SPEC (times in seconds after "origin", whole seconds, so that nanoseconds survive; `receive` is
the bag's record time, `stamp` the header stamp, null for an unfilled header):
  "force":  {"topic", "receive": [n], "stamp": [n], "values": [n][26], "type", "segment_type" (optional)}
            fsr_glove/glove (or another type of that shape); the 26 sensors in the driver's 9
            segments (device README)
  "poses":  {"topic", "receive": [n], "quaternions": [n][15][x, y, z, w], "stamp": [n] (optional)}
            geometry_msgs/PoseArray, orientations only; the IMU tracker leaves the header empty
  "imus":   [{"topic", "receive": [n], "stamp": [n], "quaternions": [n][x, y, z, w]}]
            sensor_msgs/Imu, one topic per IMU
  "vicon":  [{"topic", "child", "receive": [n], "stamp": [n], "poses": [n][x, y, z, qx, qy, qz, qw]}]
            geometry_msgs/TransformStamped per body (vicon_bridge)
  "tf":     {"topic", "receive": [n], "stamp": [n], "frames": [n][{"child", "pose"}]}
            tf2_msgs/TFMessage, one message per capture frame, parent "world" (vicon_bridge)
  "status": {"topic", "receive": [n], "data": [n]}   std_msgs/String
"""
import argparse
import json
import sys

import genmsg
import genmsg.msg_loader
import genpy
import genpy.dynamic
import rosbag
import rospy


def message_classes(search_path, types):
    context = genmsg.MsgContext.create_default()
    classes = {}
    for name in types:
        spec = genmsg.msg_loader.load_msg_by_type(context, name, search_path)
        genmsg.msg_loader.load_depends(context, spec, search_path)
        text = genmsg.compute_full_text(context, spec)
        classes.update(genpy.dynamic.generate_dynamic(name, text))  # with the types it depends on
    return classes


ORIGIN = 0


def stamp(seconds):
    if seconds is None:
        return rospy.Time(0)
    whole = int(seconds // 1)
    return rospy.Time(ORIGIN + whole, int(round((seconds - whole) * 1e9)))


def segments_of(values, segment_class):
    # Digits 0-4: two sensors each in force[0], force[1]; palm rows 5-8: four sensors each.
    segments = [segment_class(force=[0.0] * 4) for _ in range(9)]
    for sensor, value in enumerate(values):
        if sensor < 10:
            segments[sensor // 2].force[sensor % 2] = value
        else:
            segments[5 + (sensor - 10) // 4].force[(sensor - 10) % 4] = value
    return segments


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("spec", nargs="?")
    parser.add_argument("bag", nargs="?")
    parser.add_argument("--msg", action="append", default=[], help="PACKAGE=DIR of .msg files")
    parser.add_argument("--md5", help="print the md5 sum of this message type and stop")
    args = parser.parse_args()
    search = {}
    for entry in args.msg:
        package, directory = entry.split("=", 1)
        search.setdefault(package, []).append(directory)
    if args.md5:
        print(message_classes(search, [args.md5])[args.md5]._md5sum)
        return 0
    with open(args.spec) as f:
        spec = json.load(f)
    global ORIGIN
    ORIGIN = int(spec.get("origin", 0))

    force_type = spec.get("force", {}).get("type", "fsr_glove/glove")
    segment_type = spec.get("force", {}).get("segment_type", "fsr_glove/glove_segment")
    needed = {"force": [force_type], "poses": ["geometry_msgs/PoseArray"], "imus": ["sensor_msgs/Imu"],
              "vicon": ["geometry_msgs/TransformStamped"], "tf": ["tf2_msgs/TFMessage"], "status": ["std_msgs/String"]}
    types = sorted({t for key, names in needed.items() if key in spec for t in names})
    M = message_classes(search, types)
    out = []  # (receive time, topic, message)

    if "force" in spec:
        s = spec["force"]
        for k, (r, t, v) in enumerate(zip(s["receive"], s["stamp"], s["values"])):
            m = M[force_type]()
            m.header.seq, m.header.stamp = k, stamp(t)
            m.segments = segments_of(v, M[segment_type])
            out.append((r, s["topic"], m))
    if "poses" in spec:
        s = spec["poses"]
        stamps = s.get("stamp", [None] * len(s["receive"]))
        for r, t, quaternions in zip(s["receive"], stamps, s["quaternions"]):
            m = M["geometry_msgs/PoseArray"]()
            m.header.stamp = stamp(t)
            for q in quaternions:
                pose = M["geometry_msgs/Pose"]()
                pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = q
                m.poses.append(pose)
            out.append((r, s["topic"], m))
    for s in spec.get("imus", []):
        for r, t, q in zip(s["receive"], s["stamp"], s["quaternions"]):
            m = M["sensor_msgs/Imu"]()
            m.header.stamp = stamp(t)
            m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w = q
            out.append((r, s["topic"], m))
    for s in spec.get("vicon", []):
        for k, (r, t, p) in enumerate(zip(s["receive"], s["stamp"], s["poses"])):
            m = M["geometry_msgs/TransformStamped"]()
            fill_transform(m, k, t, s["child"], p)
            out.append((r, s["topic"], m))
    if "tf" in spec:
        s = spec["tf"]
        for k, (r, t, frames) in enumerate(zip(s["receive"], s["stamp"], s["frames"])):
            m = M["tf2_msgs/TFMessage"]()
            for f in frames:
                x = M["geometry_msgs/TransformStamped"]()
                fill_transform(x, k, t, f["child"], f["pose"])
                m.transforms.append(x)
            out.append((r, s["topic"], m))
    if "status" in spec:
        s = spec["status"]
        for r, data in zip(s["receive"], s["data"]):
            out.append((r, s["topic"], M["std_msgs/String"](data=data)))

    out.sort(key=lambda e: e[0])  # rosbag record writes in arrival order
    with rosbag.Bag(args.bag, "w") as bag:
        for r, topic, m in out:
            bag.write(topic, m, stamp(r))
    return 0


def fill_transform(m, seq, t, child, p):
    m.header.seq, m.header.stamp, m.header.frame_id = seq, stamp(t), "world"
    m.child_frame_id = child
    m.transform.translation.x, m.transform.translation.y, m.transform.translation.z = p[0:3]
    m.transform.rotation.x, m.transform.rotation.y, m.transform.rotation.z, m.transform.rotation.w = p[3:7]


if __name__ == "__main__":
    sys.exit(main())
