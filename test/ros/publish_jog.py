#!/usr/bin/python3
"""Jogs the arm from a ROS process of its own, as a gamepad node or a user's script would:
publishes star_manipulation_msgs/JogCommand on /jog_command at RATE Hz for SECONDS, then stops
publishing (the driver's deadman then stops the arm). The message class is made from the .msg
file at run time (genpy.dynamic), so no generated Python package has to be installed.
Prints, as its last line, the wall-clock time of the last jog it published.

Usage: publish_jog.py MSG_FILE FRAME SPEED SECONDS RATE VALUE...
  FRAME joint: one velocity (rad/s) per joint; base or tool: vx vy vz (m/s) wx wy wz (rad/s)."""
import sys
import time

import genpy.dynamic
import rospy

TYPE = "star_manipulation_msgs/JogCommand"


def main(argv):
    if len(argv) < 7:
        sys.exit(__doc__)
    msg_file, frame, speed, seconds, rate = argv[1], argv[2], float(argv[3]), float(argv[4]), \
        float(argv[5])
    values = [float(v) for v in argv[6:]]
    with open(msg_file) as f:
        JogCommand = genpy.dynamic.generate_dynamic(TYPE, f.read())[TYPE]
    rospy.init_node("publish_jog", anonymous=True, disable_signals=True, disable_rosout=True)
    pub = rospy.Publisher("/jog_command", JogCommand, queue_size=1)
    # A message published before the driver's subscription is connected is lost: wait for it.
    deadline = time.monotonic() + 20
    while pub.get_num_connections() == 0:
        if time.monotonic() > deadline:
            sys.exit("publish_jog.py: nobody subscribes to /jog_command")
        time.sleep(0.02)
    msg = JogCommand()
    msg.frame = {"joint": JogCommand.JOINT, "base": JogCommand.BASE, "tool": JogCommand.TOOL}[frame]
    if frame == "joint":
        msg.velocities = values
    else:
        msg.twist = values
    msg.speed = speed
    msg.source = "publish_jog.py"
    period, start, sent, last = 1.0 / rate, time.monotonic(), 0, 0.0
    while time.monotonic() - start < seconds:
        last = time.time()
        msg.issued_at = rospy.Time.from_sec(last)
        pub.publish(msg)
        sent += 1
        # On a fixed grid: a late tick does not push the later ones back.
        time.sleep(max(0.0, start + sent * period - time.monotonic()))
    print("published %d jogs, the last at %.6f" % (sent, last), flush=True)


if __name__ == "__main__":
    main(sys.argv)
