<?xml version="1.0"?>
<!-- Written for smoothik's tests (no upstream source): joint knee's lower
     limit is "-1.57." (line 20), as in pybullet_data's
     biped/biped2d_pybullet.urdf; urdfdom refuses it too. -->
<robot name="bad_float">
  <link name="base"/>
  <link name="a"/>
  <link name="tip"/>
  <joint name="hip" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57" upper="1.57"/>
  </joint>
  <joint name="knee" type="revolute">
    <parent link="a"/>
    <child link="tip"/>
    <origin xyz="0 0 -0.4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57." upper="0"/>
  </joint>
</robot>
