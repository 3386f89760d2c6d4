<?xml version="1.0"?>
<!-- Written for smoothik's tests (no upstream source): mimic joints whose
     leaders come before and after them, a mimic of a mimic, a continuous
     mimic joint, non-unit axes and fixed joints in between.
     Independent variables: lead, wrist. -->
<robot name="mimic_test">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <link name="d"/>
  <link name="e"/>
  <link name="f"/>
  <link name="tip"/>
  <joint name="lead" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <origin xyz="0 0 0.3" rpy="0 0 0.2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="follow" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0.4 0 0" rpy="0.3 0 0"/>
    <axis xyz="0 1 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="lead" multiplier="-0.5" offset="0.25"/>
  </joint>
  <joint name="bend" type="fixed">
    <parent link="b"/>
    <child link="c"/>
    <origin xyz="0 0.1 0" rpy="0 -0.7 0.1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="c"/>
    <child link="d"/>
    <origin xyz="0.2 0 0.05" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" effort="1" velocity="1"/>
    <mimic joint="wrist" multiplier="0.1" offset="0.02"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="d"/>
    <child link="e"/>
    <origin xyz="0 0 0.15" rpy="0.1 0.2 0.3"/>
    <axis xyz="0 2 0"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <joint name="echo" type="continuous">
    <parent link="e"/>
    <child link="f"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <mimic joint="follow" multiplier="2" offset="-0.1"/>
  </joint>
  <joint name="tcp" type="fixed">
    <parent link="f"/>
    <child link="tip"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
</robot>
