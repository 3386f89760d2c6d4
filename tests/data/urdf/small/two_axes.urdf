<?xml version="1.0"?>
<!-- Written for smoothik's tests (no upstream source): joint j2 has two
     <axis> elements, as RL_lower_joint of pybullet_data's
     quadruped/spirit40newer.urdf has; urdfdom uses the first (0 1 0).
     Independent variables: j1, j2, j3. -->
<robot name="two_axes">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="tip"/>
  <joint name="j1" type="continuous">
    <parent link="base"/>
    <child link="a"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 1 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="b"/>
    <child link="tip"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1"/>
  </joint>
</robot>
