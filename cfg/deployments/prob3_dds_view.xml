<?xml version="1.0"?>
<!-- TcpView alone, for the driver of prob3_dds_driver.xml in another process (docs/ros2.md):
     the joint states, the running trajectory and the commands come over DDS; the planned and
     the executed tool paths (nav_msgs/msg/Path), the goal (geometry_msgs/msg/PoseStamped) and
     robot_description (std_msgs/msg/String) go out over DDS for RViz 2. Its joint_states stays
     in process: the driver publishes /joint_states itself, and a second publisher there is
     refused. Runs until SIGINT/SIGTERM. -->
<deployment name="prob3_dds_view">
  <component name="TcpView" library="tcp_view" cfg="TcpView.xml">
    <activity name="TcpViewActivity">
      <subscribers>
        <subscriber name="joint_state" topic="joint_states" transport="dds"/>
        <subscriber name="joint_trajectory" transport="dds"/>
        <subscriber name="tool_command" transport="dds"/>
      </subscribers>
      <publishers>
        <publisher name="joint_states" topic="view_joint_states"/>
        <publisher name="robot_description" transport="dds"/>
        <publisher name="planned_path" transport="dds"/>
        <publisher name="executed_path" transport="dds"/>
        <publisher name="goal_pose" transport="dds"/>
      </publishers>
    </activity>
  </component>
</deployment>
