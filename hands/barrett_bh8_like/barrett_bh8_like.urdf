<?xml version="1.0"?>
<!-- Barrett BH8-282-like three-finger hand, simplified; see README.md. Units: m, rad. -->
<robot name="barrett_bh8_like">
  <link name="palm">
    <collision>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.06"/></geometry>
    </collision>
  </link>
  <joint name="f1_spread" type="revolute">
    <parent link="palm"/>
    <child link="f1_base"/>
    <origin xyz="0 0.025 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="3.14159265" effort="30" velocity="1"/>
  </joint>
  <link name="f1_base"/>
  <joint name="f1_proximal" type="revolute">
    <parent link="f1_base"/>
    <child link="f1_link1"/>
    <origin xyz="0.035 0 0" rpy="0 1.57079633 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.44346095" effort="30" velocity="1"/>
  </joint>
  <link name="f1_link1">
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><capsule radius="0.01" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="f1_distal" type="revolute">
    <parent link="f1_link1"/>
    <child link="f1_link2"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.8413" effort="30" velocity="1"/>
    <mimic joint="f1_proximal" multiplier="0.3443" offset="0"/>
  </joint>
  <link name="f1_link2">
    <collision>
      <origin xyz="0 0 0.0235" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.047"/></geometry>
    </collision>
  </link>
  <joint name="f1_tip_joint" type="fixed">
    <parent link="f1_link2"/>
    <child link="f1_tip"/>
    <origin xyz="0 0 0.056" rpy="0 0 0"/>
  </joint>
  <link name="f1_tip"/>
  <joint name="f2_spread" type="revolute">
    <parent link="palm"/>
    <child link="f2_base"/>
    <origin xyz="0 -0.025 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.14159265" effort="30" velocity="1"/>
    <mimic joint="f1_spread" multiplier="1" offset="0"/>
  </joint>
  <link name="f2_base"/>
  <joint name="f2_proximal" type="revolute">
    <parent link="f2_base"/>
    <child link="f2_link1"/>
    <origin xyz="0.035 0 0" rpy="0 1.57079633 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.44346095" effort="30" velocity="1"/>
  </joint>
  <link name="f2_link1">
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><capsule radius="0.01" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="f2_distal" type="revolute">
    <parent link="f2_link1"/>
    <child link="f2_link2"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.8413" effort="30" velocity="1"/>
    <mimic joint="f2_proximal" multiplier="0.3443" offset="0"/>
  </joint>
  <link name="f2_link2">
    <collision>
      <origin xyz="0 0 0.0235" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.047"/></geometry>
    </collision>
  </link>
  <joint name="f2_tip_joint" type="fixed">
    <parent link="f2_link2"/>
    <child link="f2_tip"/>
    <origin xyz="0 0 0.056" rpy="0 0 0"/>
  </joint>
  <link name="f2_tip"/>
  <joint name="f3_mount" type="fixed">
    <parent link="palm"/>
    <child link="f3_base"/>
    <origin xyz="0 0 0" rpy="0 0 3.14159265"/>
  </joint>
  <link name="f3_base"/>
  <joint name="f3_proximal" type="revolute">
    <parent link="f3_base"/>
    <child link="f3_link1"/>
    <origin xyz="0.035 0 0" rpy="0 1.57079633 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.44346095" effort="30" velocity="1"/>
  </joint>
  <link name="f3_link1">
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><capsule radius="0.01" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="f3_distal" type="revolute">
    <parent link="f3_link1"/>
    <child link="f3_link2"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.8413" effort="30" velocity="1"/>
    <mimic joint="f3_proximal" multiplier="0.3443" offset="0"/>
  </joint>
  <link name="f3_link2">
    <collision>
      <origin xyz="0 0 0.0235" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.047"/></geometry>
    </collision>
  </link>
  <joint name="f3_tip_joint" type="fixed">
    <parent link="f3_link2"/>
    <child link="f3_tip"/>
    <origin xyz="0 0 0.056" rpy="0 0 0"/>
  </joint>
  <link name="f3_tip"/>
</robot>
