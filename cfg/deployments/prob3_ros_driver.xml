<?xml version="1.0"?>
<!-- The driver side of a two-process deployment: ArmDriver with the ROS bridge (against the
     robot's node or myp-sim-node), its tool_command, arm_status and joint_state on ROS topics
     (transport "ros"), so that ToolInput can run in another process or on another machine.
     Runs until SIGINT/SIGTERM. Pair it with prob3_ros_input.xml, or prob3_ros_view.xml for the
     web view. Needs ROS_MASTER_URI. -->
<deployment name="prob3_ros_driver">
  <component name="ArmDriver" library="arm_driver" cfg="ArmDriver.xml">
    <activity name="JointControlActivity">
      <publishers>
        <publisher name="joint_state" transport="ros"/>
        <publisher name="arm_status" transport="ros"/>
      </publishers>
      <subscribers>
        <!-- Any process may stop the arm or recover the driver (the web view does). -->
        <subscriber name="stop" transport="ros"/>
        <subscriber name="recover" transport="ros"/>
        <!-- Jogs from a gamepad node, a rospy script or the web view (docs/jogging.md). -->
        <subscriber name="jog_command" transport="ros"/>
      </subscribers>
      <functionalities>
        <functionality name="ArmInterface" plugin="arm_prob3_ros"/>
      </functionalities>
    </activity>
    <activity name="ToolControlActivity">
      <publishers>
        <publisher name="arm_status" transport="ros"/>
        <!-- For a web view in another process (prob3_ros_view.xml): the plans and what is
             sent to the arm. -->
        <publisher name="planned_trajectory" transport="ros"/>
        <publisher name="joint_trajectory" transport="ros"/>
      </publishers>
      <subscribers>
        <subscriber name="tool_command" transport="ros"/>
      </subscribers>
    </activity>
  </component>
</deployment>
