<?xml version="1.0"?>
<!-- The motion-planning plugin's shipped properties (see docs/planning.md, docs/configuration.md). -->
<functionality plugin="ompl_planning">
  <property name="Planner">RRTConnect</property>
  <property name="PlanningTime">1.0</property>
  <property name="RandomSeed">1</property>
</functionality>
