<?xml version="1.0"?>
<!-- The RViz view (scripts/rviz-view.sh, docs/rviz.md): ArmDriver with the simulated arm and
     TcpView in one process, running until SIGINT/SIGTERM. TcpView's outputs go to ROS as RViz
     reads them: robot_description (parameter), /joint_states (robot_state_publisher makes the
     TF), /tcp_planned_path, /tcp_executed_path, /tcp_goal, /scene_obstacles. Goals come over
     ROS on /tool_command, e.g. from prob3_ros_input.xml in another process. Needs
     ROS_MASTER_URI. -->
<deployment name="prob3_rviz">
  <component name="ArmDriver" library="arm_driver" cfg="ArmDriver.xml">
    <activity name="JointControlActivity">
      <publishers>
        <publisher name="arm_status" transport="ros"/>
      </publishers>
    </activity>
    <activity name="ToolControlActivity">
      <publishers>
        <publisher name="arm_status" transport="ros"/>
      </publishers>
      <subscribers>
        <subscriber name="tool_command" transport="ros"/>
      </subscribers>
    </activity>
  </component>
  <component name="TcpView" library="tcp_view" cfg="TcpView.xml">
    <activity name="TcpViewActivity">
      <subscribers>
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
