#!/usr/bin/python3
"""Prints what a bag holds as one JSON line, for the ROS tests: per topic its type and count,
the last /joint_state (names, positions) and the states seen on /arm_status.
Usage: read_bag.py BAG"""
import json
import sys

import rosbag


def main(path):
    out = {"topics": {}, "last_joint_state": None, "arm_status_states": []}
    with rosbag.Bag(path) as bag:
        info = bag.get_type_and_topic_info()
        for topic, t in info.topics.items():
            out["topics"][topic] = {"type": t.msg_type, "count": t.message_count}
        for topic, msg, _ in bag.read_messages():
            if topic == "/joint_state":
                out["last_joint_state"] = {"name": list(msg.name),
                                           "position": list(msg.position)}
            elif topic == "/arm_status":
                out["arm_status_states"].append(msg.state)
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1])
