<?xml version="1.0"?>
<!-- The main job: the simulated P-Rob 3 moves its tool along a straight line to ToolEnd.
     ArmDriver with the KDL kinematics and the simulated arm; ToolInput in the same process. -->
<deployment name="prob3_sim">
  <component name="ArmDriver" library="arm_driver" cfg="ArmDriver.xml"/>
  <component name="ToolInput" library="tool_input" cfg="ToolInput.xml"/>
</deployment>
