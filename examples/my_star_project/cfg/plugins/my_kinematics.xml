<?xml version="1.0"?>
<!-- my_kinematics' properties: the shipped URDF's chain, the shared line rules' defaults. -->
<functionality plugin="my_kinematics">
  <property name="Urdf">prob3.urdf</property>
  <property name="BaseLink">base_link</property>
  <property name="TipLink">tcp_link</property>
  <property name="MaxIterations">500</property>
  <property name="Epsilon">1e-5</property>
  <property name="GoalEpsilon">1e-8</property>
</functionality>
