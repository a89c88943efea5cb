<?xml version="1.0"?>
<!-- The main job with the closed-form kinematics plugin swapped in: a cfg change only. The
     deployment lays its Kinematics over the one in ArmDriver.xml (both activities use it). -->
<deployment name="prob3_sim_analytic">
  <component name="ArmDriver" library="arm_driver" cfg="ArmDriver.xml">
    <functionalities>
      <functionality name="Kinematics" cfg="plugins/arm_prob3_analytic_kinematics.xml"/>
    </functionalities>
  </component>
  <component name="ToolInput" library="tool_input" cfg="ToolInput.xml"/>
</deployment>
