<?xml version="1.0"?>
<!-- The input side over DDS: ToolInput alone, sending its goals to the ArmDriver of
     prob3_dds_driver.xml in another process (same ROS_DOMAIN_ID); prints the result and exits
     like the main job. -->
<deployment name="prob3_dds_input">
  <component name="ToolInput" library="tool_input" cfg="ToolInput.xml">
    <activity name="ToolInputCommandActivity">
      <publishers>
        <publisher name="tool_command" transport="dds"/>
      </publishers>
      <subscribers>
        <subscriber name="arm_status" transport="dds"/>
      </subscribers>
    </activity>
  </component>
</deployment>
