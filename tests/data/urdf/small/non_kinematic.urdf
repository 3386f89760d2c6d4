<?xml version="1.0"?>
<!-- Written for smoothik's tests (no upstream source): a 3-joint chain whose
     links and joints carry every element that kinematics does not read, in
     the odd forms found in the wild (an empty <texture/> as in icub.urdf, a
     material without colour, geometry without sizes, a transmission, gazebo
     tags, unknown elements). The import must ignore them all.
     Independent variables: j1, j2, j3. -->
<robot name="non_kinematic" xmlns:sensor="http://example.invalid/sensor">
  <material name="skin"><texture/></material>
  <material name="empty"/>
  <material><color rgba="not a colour"/></material>
  <link name="base">
    <inertial><mass/><inertia ixx="x"/></inertial>
    <visual><geometry><mesh/></geometry><material name="skin"><texture /></material></visual>
    <collision><geometry><box size="1 2"/></geometry></collision>
  </link>
  <link name="a">
    <visual><origin xyz="bad"/><geometry/></visual>
    <sensor:camera name="cam"/>
    <whatever>text <nested/></whatever>
  </link>
  <link name="b"/>
  <link name="tip"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2"/>
    <dynamics damping="lots"/>
    <calibration rising="?"/>
    <safety_controller soft_lower_limit="-"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0.4 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="" velocity=""/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="b"/>
    <child link="tip"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2"/>
  </joint>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type>
    <joint name="j1"><hardwareInterface>Effort</hardwareInterface></joint>
  </transmission>
  <gazebo reference="a"><material>Gazebo/Grey</material><mu1>0.2</mu1></gazebo>
  <gazebo><plugin name="p" filename=""/></gazebo>
  <unknown_top_level attribute="1 2 3"/>
</robot>
