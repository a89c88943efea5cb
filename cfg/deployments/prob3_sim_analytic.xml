<?xml version="1.0"?>
<!-- The main job with the closed-form kinematics plugin swapped in: a cfg change only
     (ArmDriverAnalytic.xml differs from ArmDriver.xml in the Kinematics functionality). -->
<deployment name="prob3_sim_analytic">
  <component name="ArmDriver" library="arm_driver" cfg="ArmDriverAnalytic.xml"/>
  <component name="ToolInput" library="tool_input" cfg="ToolInput.xml"/>
</deployment>
