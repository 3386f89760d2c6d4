<!-- The arm that attach_scene.xml attaches: radians, fixed-axis Euler
     angles, a childclass above the attached body, a coupling and an
     exclude that come along, and a hand it attaches itself. -->
<mujoco model="arm">
  <compiler angle="radian" eulerseq="XYZ"/>
  <default>
    <geom size="0.02"/>
    <default class="arm">
      <joint axis="0 1 0" range="-2 2"/>
      <default class="roll">
        <joint axis="1 0 0"/>
      </default>
    </default>
  </default>
  <asset>
    <model name="hand" file="attach_hand.xml"/>
  </asset>
  <worldbody>
    <body name="mount" pos="0 0 0.05" childclass="arm">
      <geom/>
      <body name="shoulder" pos="0 0 0.1" euler="0.3 0 0.5">
        <joint name="s"/>
        <geom/>
        <body name="elbow" pos="0.3 0 0">
          <joint name="e" class="roll" ref="0.2"/>
          <geom/>
          <body name="wrist" pos="0.25 0 0" axisangle="0 0 1 0.7">
            <joint name="w" axis="0 0 1"/>
            <geom/>
            <site name="tcp" pos="0 0 0.1"/>
            <attach model="hand" body="palm" prefix="hand_"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint joint1="w" joint2="e" polycoef="0.1 -0.5 0 0 0"/>
  </equality>
  <contact>
    <exclude body1="shoulder" body2="wrist"/>
  </contact>
  <keyframe>
    <key name="arm_home" qpos="0 0 0 0"/>
  </keyframe>
</mujoco>
