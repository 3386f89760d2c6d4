<!-- Attached models' keyframes (tests/model_mjcf_compose.rs,
     tests/test_mjcf_compose.py): the scene's own keys (written before the
     world body, one unnamed), then keys_arm.xml's, attached by a body and
     its subtree (x_), by its whole world body (y_) and inside a replicate
     (z_: MuJoCo gives the keys to the first replica). -->
<mujoco model="kscene">
  <compiler angle="radian"/>
  <asset>
    <model name="karm" file="keys_arm.xml"/>
  </asset>
  <keyframe>
    <key name="scene_home" qpos="0.1"/>
    <key/>
  </keyframe>
  <worldbody>
    <body name="table">
      <joint name="lift" type="slide" axis="0 0 1"/>
      <geom size="0.03"/>
      <attach model="karm" body="base" prefix="x_"/>
    </body>
    <body name="other" pos="1 0 0">
      <attach model="karm" prefix="y_"/>
    </body>
    <replicate count="2" offset="0 1 0">
      <attach model="karm" body="base" prefix="z_"/>
    </replicate>
  </worldbody>
</mujoco>
