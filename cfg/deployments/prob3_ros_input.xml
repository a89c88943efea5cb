<?xml version="1.0"?>
<!-- The input side of a two-process deployment: ToolInput alone, sending its goals over ROS to
     the ArmDriver of prob3_ros_driver.xml; prints the result and exits like the main job. -->
<deployment name="prob3_ros_input">
  <component name="ToolInput" library="tool_input" cfg="ToolInput.xml">
    <activity name="ToolInputCommandActivity">
      <publishers>
        <publisher name="tool_command" transport="ros"/>
      </publishers>
      <subscribers>
        <subscriber name="arm_status" transport="ros"/>
      </subscribers>
    </activity>
  </component>
</deployment>
