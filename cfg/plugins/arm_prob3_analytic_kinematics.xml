<?xml version="1.0"?>
<!-- The closed-form kinematics plugin's shipped properties (see docs/configuration.md). -->
<functionality plugin="arm_prob3_analytic_kinematics">
  <property name="Urdf">prob3.urdf</property>
  <property name="BaseLink">base_link</property>
  <property name="TipLink">tcp_link</property>
  <property name="EqRadius">0.2</property>
  <property name="PathStep">0.001</property>
  <property name="RotationStep">0.01</property>
  <property name="PathTolerance">0.001</property>
  <property name="RotationTolerance">0.01</property>
  <property name="MaxRestarts">10</property>
  <property name="RestartPerturbation">0.05</property>
  <property name="MaxSubdivisions">4</property>
  <property name="MaxToolSpeed">0.25</property>
  <property name="MaxToolAcceleration">0.5</property>
  <property name="MaxToolJerk">5</property>
  <property name="LimitMargin">0.8</property>
  <property name="JointAccelerationLimits">2.61799 2.61799 4.36332 3.49066 3.49066 6.98132</property>
  <property name="JointJerkLimits">26.1799 26.1799 43.6332 34.9066 34.9066 69.8132</property>
</functionality>
