<?xml version="1.0"?>
<!-- Written for smoothik's tests (no upstream source): two continuous
     joints (one with a velocity-only <limit>, as ROS files often have)
     around a limited revolute joint. -->
<robot name="continuous_test">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="tip"/>
  <joint name="spin" type="continuous">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="5" velocity="2"/>
  </joint>
  <joint name="arm" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="2"/>
  </joint>
  <joint name="roll" type="continuous">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.25 0 0" rpy="0 0.4 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="tcp" type="fixed">
    <parent link="l3"/>
    <child link="tip"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
  </joint>
</robot>
