<?xml version="1.0"?>
<!-- Written for smoothik's tests (no upstream source): a two-finger gripper
     as the Panda's, where right_finger mimics left_finger (offset 0.01):
     the chain from base to right_tip does not hold the leader.
     Independent variables on that chain: j1, j2 (and right_finger with
     mimic="follow" or "independent"). -->
<robot name="mimic_off_chain">
  <link name="base"/>
  <link name="a"/>
  <link name="hand"/>
  <link name="left_tip"/>
  <link name="right_tip"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="a"/>
    <child link="hand"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2"/>
  </joint>
  <joint name="left_finger" type="prismatic">
    <parent link="hand"/>
    <child link="left_tip"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04"/>
  </joint>
  <joint name="right_finger" type="prismatic">
    <parent link="hand"/>
    <child link="right_tip"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.05"/>
    <mimic joint="left_finger" offset="0.01"/>
  </joint>
</robot>
