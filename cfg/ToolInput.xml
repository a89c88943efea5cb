<?xml version="1.0"?>
<!-- ToolInput: the goal poses ("x y z roll pitch yaw", m and rad, base frame; ';' separates
     several). The default goal is 0.21 m from the ready pose, tool pointing down. -->
<component name="ToolInput">
  <properties>
    <property name="ToolEnd">0.30 0.20 0.25 3.14159265 0 3.14159265</property>
  </properties>
  <activity name="ToolInputCommandActivity">
    <publishers>
      <publisher name="tool_command" topic="tool_command"/>
    </publishers>
    <subscribers>
      <subscriber name="arm_status" topic="arm_status" semantics="queue(64)"/>
    </subscribers>
  </activity>
</component>
