<?xml version="1.0"?>
<!-- A parallel-jaw gripper: 0-80 mm opening, 50 mm fingers; see README.md. Units: m. -->
<robot name="parallel_jaw">
  <link name="base">
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.04 0.12 0.03"/></geometry>
    </collision>
  </link>
  <joint name="left_slide" type="prismatic">
    <parent link="base"/>
    <child link="left_finger"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="30" velocity="1"/>
  </joint>
  <link name="left_finger">
    <collision>
      <origin xyz="0 0.005 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="right_slide" type="prismatic">
    <parent link="base"/>
    <child link="right_finger"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="30" velocity="1"/>
    <mimic joint="left_slide" multiplier="1" offset="0"/>
  </joint>
  <link name="right_finger">
    <collision>
      <origin xyz="0 -0.005 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="left_tip_joint" type="fixed">
    <parent link="left_finger"/>
    <child link="left_pad"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="left_pad"/>
  <joint name="right_tip_joint" type="fixed">
    <parent link="right_finger"/>
    <child link="right_pad"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="right_pad"/>
</robot>
