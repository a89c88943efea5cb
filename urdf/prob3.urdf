<?xml version="1.0"?>
<!-- F&P Personal Robotics P-Rob 3: kinematic model written from docs/prob3.md.
     Zero joint angles: arm straight up, tool pointing up (+z). Every joint origin is a pure
     translation along the parent's +z. tcp_link is the tool centre point of a P-Grip.
     Acceleration limits are not part of URDF: they live in the kinematics plugin's cfg.
     No inertial data: the model is for kinematics only (link masses are in docs/prob3.md).
     Collision shapes: the coarse bounding shapes of docs/prob3.md ("Collision shapes"), in
     each link's frame (a cylinder's axis is its z: "cyl y" shapes are turned by pi/2 about x).
     The collision functionality pads every shape (Padding, docs/collision.md).
     Visual shapes: the same shapes, coloured, so a viewer (RViz, the web view) draws exactly what
     the collision check uses. -->
<robot name="prob3">
  <material name="prob3_white"><color rgba="0.92 0.92 0.90 1"/></material>
  <material name="prob3_grey"><color rgba="0.35 0.37 0.40 1"/></material>
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.051" rpy="0 0 0"/>
      <geometry><box size="0.21 0.32 0.10"/></geometry>
      <material name="prob3_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.051" rpy="0 0 0"/>
      <geometry><box size="0.21 0.32 0.10"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.151" rpy="0 0 0"/>
      <geometry><box size="0.21 0.22 0.10"/></geometry>
      <material name="prob3_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.151" rpy="0 0 0"/>
      <geometry><box size="0.21 0.22 0.10"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.173" rpy="0 0 0"/>
      <geometry><cylinder radius="0.090" length="0.10"/></geometry>
      <material name="prob3_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.173" rpy="0 0 0"/>
      <geometry><cylinder radius="0.090" length="0.10"/></geometry>
    </collision>
  </link>
  <link name="prob3_link1">
    <visual>
      <origin xyz="0 0 0.0555" rpy="0 0 0"/>
      <geometry><cylinder radius="0.090" length="0.07"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0555" rpy="0 0 0"/>
      <geometry><cylinder radius="0.090" length="0.07"/></geometry>
    </collision>
    <!-- shoulder motor -->
    <visual>
      <origin xyz="0 0.05 0.1485" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.09"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 0.05 0.1485" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.09"/></geometry>
    </collision>
  </link>
  <joint name="prob3_joint1" type="revolute">
    <parent link="base_link"/>
    <child link="prob3_link1"/>
    <origin xyz="0 0 0.212" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.95903" upper="2.95903" velocity="1.74533" effort="159.6959"/>
  </joint>
  <link name="prob3_link2">
    <!-- shoulder -->
    <visual>
      <origin xyz="0 -0.05 0.005" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.090" length="0.09"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 -0.05 0.005" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.090" length="0.09"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.115" rpy="0 0 0"/>
      <geometry><cylinder radius="0.080" length="0.06"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.115" rpy="0 0 0"/>
      <geometry><cylinder radius="0.080" length="0.06"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.180" rpy="0 0 0"/>
      <geometry><cylinder radius="0.085" length="0.07"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.180" rpy="0 0 0"/>
      <geometry><cylinder radius="0.085" length="0.07"/></geometry>
    </collision>
    <!-- elbow motor -->
    <visual>
      <origin xyz="0 -0.055 0.285" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.070" length="0.10"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 -0.055 0.285" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.070" length="0.10"/></geometry>
    </collision>
  </link>
  <joint name="prob3_joint2" type="revolute">
    <parent link="prob3_link1"/>
    <child link="prob3_link2"/>
    <origin xyz="0 0 0.1505" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.91148" upper="1.91148" velocity="1.74533" effort="159.6959"/>
  </joint>
  <link name="prob3_link3">
    <!-- elbow -->
    <visual>
      <origin xyz="0 0.055 -0.0005" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.070" length="0.10"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 0.055 -0.0005" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.070" length="0.10"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.1225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.080" length="0.09"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.080" length="0.09"/></geometry>
    </collision>
  </link>
  <joint name="prob3_joint3" type="revolute">
    <parent link="prob3_link2"/>
    <child link="prob3_link3"/>
    <origin xyz="0 0 0.29" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.99927" upper="1.99927" velocity="2.44346" effort="80.1455"/>
  </joint>
  <link name="prob3_link4">
    <visual>
      <origin xyz="0 0 0.049" rpy="0 0 0"/>
      <geometry><cylinder radius="0.080" length="0.07"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.049" rpy="0 0 0"/>
      <geometry><cylinder radius="0.080" length="0.07"/></geometry>
    </collision>
    <!-- wrist motor -->
    <visual>
      <origin xyz="0 0.05 0.142" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.069" length="0.09"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 0.05 0.142" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.069" length="0.09"/></geometry>
    </collision>
  </link>
  <joint name="prob3_joint4" type="revolute">
    <parent link="prob3_link3"/>
    <child link="prob3_link4"/>
    <origin xyz="0 0 0.164" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.95153" upper="2.95153" velocity="2.79253" effort="30.1005"/>
  </joint>
  <link name="prob3_link5">
    <!-- wrist -->
    <visual>
      <origin xyz="0 -0.05 -0.0055" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.071" length="0.095"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 -0.05 -0.0055" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.071" length="0.095"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.1045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.073" length="0.07"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.073" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="prob3_joint5" type="revolute">
    <parent link="prob3_link4"/>
    <child link="prob3_link5"/>
    <origin xyz="0 0 0.1455" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9977" upper="1.9977" velocity="2.79253" effort="30.1005"/>
  </joint>
  <link name="prob3_link6">
    <visual>
      <origin xyz="0 0 0.02775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0683" length="0.04"/></geometry>
      <material name="prob3_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.02775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0683" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="prob3_joint6" type="revolute">
    <parent link="prob3_link5"/>
    <child link="prob3_link6"/>
    <origin xyz="0 0 0.129" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.95833" upper="2.95833" velocity="2.79253" effort="16.4816"/>
  </joint>
  <link name="prob3_flange">
    <!-- P-Grip body -->
    <visual>
      <origin xyz="0 0 -0.014" rpy="0 0 0"/>
      <geometry><cylinder radius="0.080" length="0.07"/></geometry>
      <material name="prob3_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.014" rpy="0 0 0"/>
      <geometry><cylinder radius="0.080" length="0.07"/></geometry>
    </collision>
    <!-- P-Grip body -->
    <visual>
      <origin xyz="0 0 0.026" rpy="0 0 0"/>
      <geometry><sphere radius="0.080"/></geometry>
      <material name="prob3_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.026" rpy="0 0 0"/>
      <geometry><sphere radius="0.080"/></geometry>
    </collision>
    <!-- P-Grip fingers, open: a box around both -->
    <visual>
      <origin xyz="0 0 0.1235" rpy="0 0 0"/>
      <geometry><box size="0.04 0.14 0.131"/></geometry>
      <material name="prob3_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1235" rpy="0 0 0"/>
      <geometry><box size="0.04 0.14 0.131"/></geometry>
    </collision>
  </link>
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
</robot>
