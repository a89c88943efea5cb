<?xml version="1.0"?>
<!-- ArmDriver driving the arm through the ROS bridge (arm_prob3_ros), with ToolInput in the same
     process: against myp-sim-node, or the robot's own node. Needs ROS_MASTER_URI. The bridge's
     properties (docs/ros.md) can be given in the <functionality> element. -->
<deployment name="prob3_ros_sim">
  <component name="ArmDriver" library="arm_driver" cfg="ArmDriver.xml">
    <activity name="JointControlActivity">
      <functionalities>
        <functionality name="ArmInterface" plugin="arm_prob3_ros"/>
      </functionalities>
    </activity>
  </component>
  <component name="ToolInput" library="tool_input" cfg="ToolInput.xml"/>
</deployment>
