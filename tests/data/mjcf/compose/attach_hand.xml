<!-- The hand that attach_arm.xml attaches: degrees (MJCF's default) inside
     an arm written in radians. -->
<mujoco model="hand">
  <default>
    <geom size="0.01" contype="0" conaffinity="0"/>
    <joint type="slide" axis="0 1 0" range="0 0.05"/>
  </default>
  <worldbody>
    <body name="palm" pos="0 0 0.12" euler="0 90 0">
      <geom/>
      <body name="finger" pos="0.03 0 0" euler="0 0 30">
        <joint name="slide"/>
        <geom/>
        <site name="pad" pos="0 0.01 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
