<?xml version="1.0"?>
<!-- The simulated arm's shipped properties (see docs/configuration.md). -->
<functionality plugin="arm_simulated">
  <!-- The ready pose: tool pointing down, 0.395 m in front of the base, 0.214 m high. -->
  <property name="InitialJointPositions">0 0.3 1.3 0 1.5415927 0</property>
  <property name="PositionNoise">0</property>
  <property name="TrackingGain">20</property>
</functionality>
