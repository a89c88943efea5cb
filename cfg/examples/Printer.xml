<?xml version="1.0"?>
<component name="Printer">
  <activity name="PrintActivity">
    <properties>
      <property name="Expect">5</property>
    </properties>
    <subscribers>
      <subscriber name="ticks" topic="example/ticks" semantics="queue(16)"/>
    </subscribers>
  </activity>
</component>
