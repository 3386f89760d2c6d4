<!-- Replicated arms for the MJCF composition tests (tests/model_mjcf_compose.rs,
     tests/test_mjcf_compose.py): nested replicates with rotations in a moving
     Euler sequence, a frame between them, default classes, a coupling that the
     replicas copy and one they leave alone. -->
<mujoco model="replicated">
  <compiler eulerseq="zyx"/>
  <default>
    <joint axis="0 0 1" range="-170 170"/>
    <geom size="0.02" contype="0" conaffinity="0"/>
    <default class="wrist">
      <joint axis="0 1 0"/>
    </default>
  </default>
  <worldbody>
    <replicate count="3" offset="0.4 0.1 0.05" euler="25 10 5" sep="_">
      <body name="base" pos="0 0 0.1">
        <joint name="j1"/>
        <geom/>
        <body name="upper" pos="0 0 0.3" euler="0 20 0">
          <joint name="j2" class="wrist" ref="15"/>
          <geom/>
          <frame pos="0.1 0 0.2" euler="10 0 0">
            <body name="fore">
              <joint name="j3" axis="1 0 0"/>
              <geom/>
              <replicate count="2" offset="0 0 0.1" euler="0 0 30" sep="-">
                <body name="finger" pos="0.05 0 0">
                  <joint name="f" type="slide" axis="0 0 1" range="0 0.04"/>
                  <geom/>
                  <site name="pad" pos="0.02 0 0"/>
                </body>
              </replicate>
              <site name="tcp" pos="0 0 0.15"/>
            </body>
          </frame>
        </body>
      </body>
    </replicate>
    <body name="other" pos="0 -1 0">
      <joint name="o1"/>
      <geom/>
      <body name="other2" pos="0.3 0 0">
        <joint name="o2"/>
        <geom/>
        <body name="other3" pos="0.2 0 0">
          <joint name="o3"/>
          <geom/>
          <site name="other_tip" pos="0.1 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint joint1="j3" joint2="j2" polycoef="0 0.5 0 0 0"/>
    <joint joint1="o3" joint2="o2" polycoef="0.1 -1 0 0 0"/>
  </equality>
  <keyframe>
    <key name="bent" qpos="0.1 0.2 0.3 0.01 0.02  0.4 0.5 0.6 0.03 0.04  0.7 0.8 0.9 0.01 0.02  0.1 0.2 0.3"/>
  </keyframe>
</mujoco>
