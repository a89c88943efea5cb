<?xml version="1.0"?>
<!-- JointSpeedWatch: the fastest joint the arm may move; joint_state is the driver's topic. -->
<component name="JointSpeedWatch">
  <activity name="WatchActivity">
    <properties>
      <property name="MaxJointSpeed">1.5</property>
    </properties>
    <subscribers>
      <subscriber name="joint_state" topic="joint_state" semantics="queue(16)"/>
    </subscribers>
    <publishers>
      <publisher name="peak_speed" topic="peak_speed"/>
    </publishers>
  </activity>
</component>
