<?xml version="1.0"?>
<!-- TcpView: what a viewer draws (docs/rviz.md). The same kinematics and collision cfg as the
     driver's (cfg/ArmDriver.xml), so that the poses and the scene are the ones it uses. A
     deployment puts the outputs on the ros transport for RViz. -->
<component name="TcpView">
  <functionalities>
    <functionality name="Kinematics" cfg="plugins/arm_prob3_kinematics.xml"/>
    <functionality name="Collision" cfg="plugins/fcl_collision.xml"/>
  </functionalities>
  <activity name="TcpViewActivity">
    <subscribers>
      <subscriber name="joint_state" topic="joint_state" semantics="latest"/>
      <subscriber name="joint_trajectory" topic="joint_trajectory" semantics="queue(4)"/>
      <subscriber name="tool_command" topic="tool_command" semantics="queue(8)"/>
    </subscribers>
    <publishers>
      <publisher name="joint_states" topic="joint_states"/>
      <publisher name="robot_description" topic="robot_description"/>
      <publisher name="planned_path" topic="tcp_planned_path"/>
      <publisher name="executed_path" topic="tcp_executed_path"/>
      <publisher name="goal_pose" topic="tcp_goal"/>
      <publisher name="scene_shapes" topic="scene_obstacles"/>
    </publishers>
  </activity>
</component>
