<?xml version="1.0"?>
<!-- ArmDriver driving the arm through the ROS bridge (arm_prob3_ros), with ToolInput in the same
     process: against myp-sim-node, or the robot's own node. Needs ROS_MASTER_URI. -->
<deployment name="prob3_ros_sim">
  <component name="ArmDriver" library="arm_driver" cfg="ArmDriverRos.xml"/>
  <component name="ToolInput" library="tool_input" cfg="ToolInput.xml"/>
</deployment>
