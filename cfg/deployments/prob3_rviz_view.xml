<?xml version="1.0"?>
<!-- TcpView alone, for a driver in another process (docs/rviz.md): joint_state,
     joint_trajectory and tool_command come over ROS, everything RViz draws goes out over ROS,
     as in prob3_rviz.xml. Runs until SIGINT/SIGTERM. Needs ROS_MASTER_URI. -->
<deployment name="prob3_rviz_view">
  <component name="TcpView" library="tcp_view" cfg="TcpView.xml">
    <activity name="TcpViewActivity">
      <subscribers>
        <subscriber name="joint_state" transport="ros"/>
        <subscriber name="joint_trajectory" transport="ros"/>
        <subscriber name="tool_command" transport="ros"/>
      </subscribers>
      <publishers>
        <publisher name="joint_states" transport="ros"/>
        <publisher name="robot_description" transport="ros"/>
        <publisher name="planned_path" transport="ros"/>
        <publisher name="executed_path" transport="ros"/>
        <publisher name="goal_pose" transport="ros"/>
        <publisher name="scene_shapes" transport="ros"/>
      </publishers>
    </activity>
  </component>
</deployment>
