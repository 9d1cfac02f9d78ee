<?xml version="1.0"?>
<!-- DLR Hand II, simplified kinematics from its published data; see README.md. Units: m, rad. -->
<robot name="dlr_hand_ii">
  <link name="palm">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.02 0.11 0.1"/></geometry>
    </collision>
  </link>
  <joint name="index_abduction" type="revolute">
    <parent link="palm"/>
    <child link="index_knuckle"/>
    <origin xyz="0 -0.039 0.1" rpy="-0.104719755 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.645771823" upper="0.645771823" effort="30" velocity="1"/>
  </joint>
  <link name="index_knuckle"/>
  <joint name="index_flexion" type="revolute">
    <parent link="index_knuckle"/>
    <child link="index_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="30" velocity="1"/>
  </joint>
  <link name="index_proximal">
    <collision>
      <origin xyz="0 0 0.0375" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.075"/></geometry>
    </collision>
  </link>
  <joint name="index_medial" type="revolute">
    <parent link="index_proximal"/>
    <child link="index_middle"/>
    <origin xyz="0 0 0.075" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34906585" upper="1.83259571" effort="30" velocity="1"/>
  </joint>
  <link name="index_middle">
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="index_distal" type="revolute">
    <parent link="index_middle"/>
    <child link="index_distal_link"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34906585" upper="1.83259571" effort="30" velocity="1"/>
    <mimic joint="index_medial" multiplier="1" offset="0"/>
  </joint>
  <link name="index_distal_link">
    <collision>
      <origin xyz="0 0 0.0155" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.031"/></geometry>
    </collision>
  </link>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_distal_link"/>
    <child link="index_tip"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="index_tip"/>
  <joint name="middle_abduction" type="revolute">
    <parent link="palm"/>
    <child link="middle_knuckle"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.645771823" upper="0.645771823" effort="30" velocity="1"/>
  </joint>
  <link name="middle_knuckle"/>
  <joint name="middle_flexion" type="revolute">
    <parent link="middle_knuckle"/>
    <child link="middle_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="30" velocity="1"/>
  </joint>
  <link name="middle_proximal">
    <collision>
      <origin xyz="0 0 0.0375" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.075"/></geometry>
    </collision>
  </link>
  <joint name="middle_medial" type="revolute">
    <parent link="middle_proximal"/>
    <child link="middle_middle"/>
    <origin xyz="0 0 0.075" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34906585" upper="1.83259571" effort="30" velocity="1"/>
  </joint>
  <link name="middle_middle">
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="middle_distal" type="revolute">
    <parent link="middle_middle"/>
    <child link="middle_distal_link"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34906585" upper="1.83259571" effort="30" velocity="1"/>
    <mimic joint="middle_medial" multiplier="1" offset="0"/>
  </joint>
  <link name="middle_distal_link">
    <collision>
      <origin xyz="0 0 0.0155" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.031"/></geometry>
    </collision>
  </link>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_distal_link"/>
    <child link="middle_tip"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="middle_tip"/>
  <joint name="ring_abduction" type="revolute">
    <parent link="palm"/>
    <child link="ring_knuckle"/>
    <origin xyz="0 0.039 0.1" rpy="0.104719755 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.645771823" upper="0.645771823" effort="30" velocity="1"/>
  </joint>
  <link name="ring_knuckle"/>
  <joint name="ring_flexion" type="revolute">
    <parent link="ring_knuckle"/>
    <child link="ring_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="30" velocity="1"/>
  </joint>
  <link name="ring_proximal">
    <collision>
      <origin xyz="0 0 0.0375" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.075"/></geometry>
    </collision>
  </link>
  <joint name="ring_medial" type="revolute">
    <parent link="ring_proximal"/>
    <child link="ring_middle"/>
    <origin xyz="0 0 0.075" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34906585" upper="1.83259571" effort="30" velocity="1"/>
  </joint>
  <link name="ring_middle">
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="ring_distal" type="revolute">
    <parent link="ring_middle"/>
    <child link="ring_distal_link"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34906585" upper="1.83259571" effort="30" velocity="1"/>
    <mimic joint="ring_medial" multiplier="1" offset="0"/>
  </joint>
  <link name="ring_distal_link">
    <collision>
      <origin xyz="0 0 0.0155" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.031"/></geometry>
    </collision>
  </link>
  <joint name="ring_tip_joint" type="fixed">
    <parent link="ring_distal_link"/>
    <child link="ring_tip"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="ring_tip"/>
  <joint name="thumb_palm" type="revolute">
    <parent link="palm"/>
    <child link="thumb_base"/>
    <origin xyz="0.02 -0.03 0.03" rpy="0 -1.57079633 3.14159265"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.57079633" effort="30" velocity="1"/>
  </joint>
  <link name="thumb_base">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.02"/></geometry>
    </collision>
  </link>
  <joint name="thumb_abduction" type="revolute">
    <parent link="thumb_base"/>
    <child link="thumb_knuckle"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.645771823" upper="0.645771823" effort="30" velocity="1"/>
  </joint>
  <link name="thumb_knuckle"/>
  <joint name="thumb_flexion" type="revolute">
    <parent link="thumb_knuckle"/>
    <child link="thumb_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="30" velocity="1"/>
  </joint>
  <link name="thumb_proximal">
    <collision>
      <origin xyz="0 0 0.0375" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.075"/></geometry>
    </collision>
  </link>
  <joint name="thumb_medial" type="revolute">
    <parent link="thumb_proximal"/>
    <child link="thumb_middle"/>
    <origin xyz="0 0 0.075" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34906585" upper="1.83259571" effort="30" velocity="1"/>
  </joint>
  <link name="thumb_middle">
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="thumb_distal" type="revolute">
    <parent link="thumb_middle"/>
    <child link="thumb_distal_link"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34906585" upper="1.83259571" effort="30" velocity="1"/>
    <mimic joint="thumb_medial" multiplier="1" offset="0"/>
  </joint>
  <link name="thumb_distal_link">
    <collision>
      <origin xyz="0 0 0.0155" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.031"/></geometry>
    </collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_distal_link"/>
    <child link="thumb_tip"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="thumb_tip"/>
</robot>
