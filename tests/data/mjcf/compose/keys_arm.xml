<!-- The arm of the attached-keyframe tests (keys_scene.xml, keys_outer.xml):
     degrees (MuJoCo's default), a ball joint off the chain ahead of it in
     qpos, refs, a joint written after its body's child body (MuJoCo orders
     it first), and keys that are full, short and unnamed. -->
<mujoco model="karm">
  <worldbody>
    <body name="side" pos="0 0.3 0">
      <joint name="side_ball" type="ball"/>
      <geom size="0.02"/>
    </body>
    <body name="base" pos="0 0 0.1">
      <joint name="k1" axis="0 0 1" ref="10"/>
      <geom size="0.02"/>
      <body name="link" pos="0.3 0 0">
        <geom size="0.02"/>
        <body name="tip" pos="0.2 0 0">
          <joint name="k3" type="slide" axis="1 0 0" ref="0.05"/>
          <geom size="0.02"/>
          <site name="tcp" pos="0.05 0 0"/>
        </body>
        <joint name="k2" axis="0 1 0"/>
      </body>
    </body>
  </worldbody>
  <keyframe>
    <key name="full" qpos="1 0 0 0  0.4 -0.3 0.02"/>
    <key name="short" qpos="1 0 0 0  0.25"/>
    <key qpos="0.7071 0.7071 0 0  -0.5 0.6 0.01"/>
  </keyframe>
</mujoco>
