<?xml version="1.0"?>
<!-- The driver side over DDS (transport "dds", docs/ros2.md): ArmDriver with the simulated arm,
     its joint states on /joint_states as sensor_msgs/msg/JointState, arm_status, the plans and
     the running trajectory for ROS 2 nodes and tools on the same domain (ROS_DOMAIN_ID), and its
     commands from them: tool_command (star_msgs/msg/ToolMotionCommand) and, beside it,
     geometry_msgs/msg/PoseStamped goals on /goal_pose, and jogs (star_msgs/msg/JogCommand on
     /jog_command). Runs until SIGINT/SIGTERM. Pair it with
     prob3_dds_input.xml in another process or on another machine. -->
<deployment name="prob3_dds_driver">
  <!-- The DDS domain: ROS_DOMAIN_ID's unless given here, e.g.
  <transport name="dds"> <property name="DomainId">7</property> </transport> -->
  <component name="ArmDriver" library="arm_driver" cfg="ArmDriver.xml">
    <activity name="JointControlActivity">
      <publishers>
        <publisher name="joint_state" topic="joint_states" transport="dds"/>
        <publisher name="arm_status" transport="dds"/>
      </publishers>
      <subscribers>
        <subscriber name="stop" transport="dds"/>
        <subscriber name="recover" transport="dds"/>
        <subscriber name="jog_command" transport="dds"/>
      </subscribers>
    </activity>
    <activity name="ToolControlActivity">
      <publishers>
        <publisher name="arm_status" transport="dds"/>
        <publisher name="planned_trajectory" transport="dds"/>
        <publisher name="joint_trajectory" transport="dds"/>
      </publishers>
      <subscribers>
        <subscriber name="tool_command" transport="dds"/>
        <!-- In process, from the publisher above, under the ROS 2 name. -->
        <subscriber name="joint_state" topic="joint_states"/>
      </subscribers>
    </activity>
  </component>
</deployment>
