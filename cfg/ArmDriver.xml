<?xml version="1.0"?>
<!-- ArmDriver: the kinematics plugin fills Kinematics in both activities, the collision plugin
     Collision (every plan, every received trajectory and every setpoint is checked), the
     planning plugin MotionPlanner (JOINT motions around obstacles); the
     ArmInterface is the simulated arm unless a deployment overrides it. -->
<component name="ArmDriver">
  <functionalities>
    <functionality name="Kinematics" cfg="plugins/arm_prob3_kinematics.xml"/>
    <functionality name="Collision" cfg="plugins/fcl_collision.xml"/>
  </functionalities>
  <activity name="JointControlActivity">
    <publishers>
      <publisher name="joint_state" topic="joint_state"/>
      <publisher name="joint_command" topic="joint_command"/>
      <publisher name="arm_status" topic="arm_status"/>
    </publishers>
    <subscribers>
      <subscriber name="joint_trajectory" topic="joint_trajectory" semantics="queue(4)"/>
      <subscriber name="jog_command" topic="jog_command" semantics="queue(8)"/>
    </subscribers>
    <functionalities>
      <functionality name="ArmInterface" cfg="plugins/arm_simulated.xml"/>
    </functionalities>
  </activity>
  <activity name="ToolControlActivity">
    <publishers>
      <publisher name="joint_trajectory" topic="joint_trajectory"/>
      <publisher name="arm_status" topic="arm_status"/>
      <publisher name="planned_trajectory" topic="planned_trajectory"/>
    </publishers>
    <subscribers>
      <subscriber name="tool_command" topic="tool_command" semantics="queue(8)"/>
      <subscriber name="joint_state" topic="joint_state" semantics="latest"/>
    </subscribers>
    <functionalities>
      <functionality name="MotionPlanner" cfg="plugins/ompl_planning.xml"/>
    </functionalities>
  </activity>
</component>
