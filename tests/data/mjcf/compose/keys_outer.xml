<!-- A model that attaches keys_arm.xml and has a key of its own, attached
     in turn by keys_nested.xml. -->
<mujoco model="kouter">
  <compiler angle="radian"/>
  <asset>
    <model name="karm" file="keys_arm.xml"/>
  </asset>
  <worldbody>
    <body name="carriage">
      <joint name="slide" type="slide" axis="0 1 0"/>
      <geom size="0.03"/>
      <attach model="karm" body="base" prefix="a_"/>
    </body>
  </worldbody>
  <keyframe>
    <key name="outer" qpos="0.3 0.2 0.1 0.04"/>
  </keyframe>
</mujoco>
