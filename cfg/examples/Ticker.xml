<?xml version="1.0"?>
<component name="Ticker">
  <activity name="TickActivity">
    <properties>
      <property name="Period">0.2</property>
      <property name="Count">5</property>
    </properties>
    <publishers>
      <publisher name="ticks" topic="example/ticks"/>
    </publishers>
  </activity>
</component>
