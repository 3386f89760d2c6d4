<!-- A scene attaching one arm model twice for the MJCF composition tests
     (tests/model_mjcf_compose.rs, tests/test_mjcf_compose.py): a body and
     its subtree inside a frame, and the arm's whole world body; the arm is
     written in radians with fixed-axis Euler angles and its own default
     classes, which the scene's (degrees, joints about x) must not change. -->
<mujoco model="scene">
  <default>
    <joint axis="1 0 0" range="-10 10"/>
    <geom size="0.03" contype="0" conaffinity="0"/>
  </default>
  <asset>
    <model name="arm" file="attach_arm.xml"/>
  </asset>
  <worldbody>
    <body name="table" pos="0.2 0 0.5" euler="0 0 90">
      <joint name="lift" type="slide" axis="0 0 1" range="0 0.3"/>
      <geom/>
      <frame pos="0.1 0 0" euler="0 0 45">
        <attach model="arm" body="shoulder" prefix="left/"/>
      </frame>
      <attach model="arm" prefix="right/"/>
    </body>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0.1  0.5 -0.4 0.3 0.2  0.6 -0.5 0.4 0.3"/>
  </keyframe>
</mujoco>
