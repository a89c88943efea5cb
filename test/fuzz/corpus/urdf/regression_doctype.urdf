<?xml version="1.0"?>
<!DOCTYPE robot [ <!ENTITY z "0.5"> ]>
<robot name="one">
  <link name="base_link"/>
  <link name="tcp_link"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="tcp_link"/>
    <origin xyz="0 0 &z;" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
