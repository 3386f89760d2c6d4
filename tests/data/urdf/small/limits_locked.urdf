<?xml version="1.0"?>
<!-- Written for smoothik's tests (no upstream source): joint wheel has a
     <limit> without lower and upper, as the wheels of example-robot-data's
     centauro.urdf; URDF 1.0 (urdfdom) reads them as 0 and 0, so the joint
     is locked at 0. Joint stop has lower == upper == 0.3: locked at 0.3.
     Independent variables: j1, j2. -->
<robot name="limits_locked">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <link name="tip"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="stop" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.3" upper="0.3" effort="10" velocity="1"/>
  </joint>
  <joint name="j2" type="prismatic">
    <parent link="b"/>
    <child link="c"/>
    <origin xyz="0.2 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="10" velocity="1"/>
  </joint>
  <joint name="wheel" type="revolute">
    <parent link="c"/>
    <child link="tip"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="10" velocity="5"/>
  </joint>
</robot>
