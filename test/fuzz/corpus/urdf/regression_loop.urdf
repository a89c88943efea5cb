<?xml version="1.0"?>
<!-- F&P Personal Robotics P-Rob 3: kinematic model written from docs/prob3.md.
     Zero joint angles: arm straight up, tool pointing up (+z). Every joint origin is a pure
     translation along the parent's +z. tcp_link is the tool centre point of a P-Grip.
     Acceleration limits are not part of URDF: they live in the kinematics plugin's cfg.
     No inertial data: the model is for kinematics only (link masses are in docs/prob3.md). -->
<robot name="prob3">
  <link name="base_link"/>
  <link name="prob3_link1"/>
  <joint name="prob3_joint1" type="revolute">
    <parent link="base_link"/>
    <child link="prob3_link1"/>
    <origin xyz="0 0 0.212" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.95903" upper="2.95903" velocity="1.74533" effort="159.6959"/>
  </joint>
  <link name="prob3_link2"/>
  <joint name="prob3_joint2" type="revolute">
    <parent link="prob3_link1"/>
    <child link="prob3_link2"/>
    <origin xyz="0 0 0.1505" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.91148" upper="1.91148" velocity="1.74533" effort="159.6959"/>
  </joint>
  <link name="prob3_link3"/>
  <joint name="prob3_joint3" type="revolute">
    <parent link="prob3_link2"/>
    <child link="prob3_link3"/>
    <origin xyz="0 0 0.29" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.99927" upper="1.99927" velocity="2.44346" effort="80.1455"/>
  </joint>
  <link name="prob3_link4"/>
  <joint name="prob3_joint4" type="revolute">
    <parent link="prob3_link3"/>
    <child link="prob3_link4"/>
    <origin xyz="0 0 0.164" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.95153" upper="2.95153" velocity="2.79253" effort="30.1005"/>
  </joint>
  <link name="prob3_link5"/>
  <joint name="prob3_joint5" type="revolute">
    <parent link="prob3_link4"/>
    <child link="prob3_link5"/>
    <origin xyz="0 0 0.1455" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9977" upper="1.9977" velocity="2.79253" effort="30.1005"/>
  </joint>
  <link name="prob3_link6"/>
  <joint name="prob3_joint6" type="revolute">
    <parent link="prob3_link5"/>
    <child link="prob3_link6"/>
    <origin xyz="0 0 0.129" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.95833" upper="2.95833" velocity="2.79253" effort="16.4816"/>
  </joint>
  <link name="prob3_flange"/>
  <joint name="prob3_flange_joint" type="fixed">
    <parent link="prob3_link6"/>
    <child link="prob3_flange"/>
    <origin xyz="0 0 0.0985" rpy="0 0 0"/>
  </joint>
  <link name="tcp_link"/>
  <joint name="prob3_tcp_joint" type="fixed">
    <parent link="prob3_flange"/>
    <child link="tcp_link"/>
    <origin xyz="0 0 0.189" rpy="0 0 0"/>
  </joint>
  <joint name="loop_joint" type="fixed">
    <parent link="tcp_link"/>
    <child link="prob3_link2"/>
  </joint>
</robot>
