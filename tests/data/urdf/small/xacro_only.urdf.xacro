<?xml version="1.0"?>
<!-- Written for smoothik's tests (no upstream source): a xacro file, which
     must go through xacro before it is URDF. -->
<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="length" value="0.3"/>
  <xacro:macro name="segment" params="name parent">
    <link name="${name}"/>
  </xacro:macro>
  <xacro:segment name="a" parent="base"/>
</robot>
