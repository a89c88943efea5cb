<?xml version="1.0"?>
<!-- The driver side of a two-process deployment: ArmDriver with the ROS bridge (against the
     robot's node or myp-sim-node), its tool_command, arm_status and joint_state on ROS topics.
     Runs until SIGINT/SIGTERM. Pair it with prob3_ros_input.xml. Needs ROS_MASTER_URI. -->
<deployment name="prob3_ros_driver">
  <component name="ArmDriver" library="arm_driver" cfg="ArmDriverRosTopics.xml"/>
</deployment>
