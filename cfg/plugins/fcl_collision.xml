<?xml version="1.0"?>
<!-- The collision plugin's shipped properties (see docs/collision.md, docs/configuration.md). -->
<functionality plugin="fcl_collision">
  <property name="Urdf">prob3.urdf</property>
  <property name="BaseLink">base_link</property>
  <property name="TipLink">tcp_link</property>
  <property name="Scene">scenes/default.xml</property>
  <property name="Padding">0.01</property>
  <property name="Resolution">0.01</property>
  <property name="ExcludedPairs"></property>
</functionality>
