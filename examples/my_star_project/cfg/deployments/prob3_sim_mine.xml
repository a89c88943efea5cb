<?xml version="1.0"?>
<!-- STAR's main job with this repository's kinematics in the driver, watched by JointSpeedWatch.
     ArmDriver.xml and ToolInput.xml are the installed ones (STAR_CFG_PATH); the files of this
     repository are found beside this folder (cfg/). -->
<deployment name="prob3_sim_mine">
  <component name="ArmDriver" library="arm_driver" cfg="ArmDriver.xml">
    <functionalities>
      <functionality name="Kinematics" cfg="plugins/my_kinematics.xml"/>
    </functionalities>
  </component>
  <component name="ToolInput" library="tool_input" cfg="ToolInput.xml"/>
  <component name="JointSpeedWatch" library="joint_speed_watch" cfg="JointSpeedWatch.xml"/>
</deployment>
