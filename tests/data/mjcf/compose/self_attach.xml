<!-- A self-attachment for the MJCF composition tests (tests/model_mjcf_compose.rs,
     tests/test_mjcf_compose.py): a copy of an arm, inside a frame with a
     childclass, onto a slide, with the coupling that names the arm alone. -->
<mujoco model="self">
  <default><joint axis="0 1 0" range="-90 90"/><geom size="0.02"/>
    <default class="red"><joint axis="1 0 0"/></default></default>
  <worldbody>
    <frame childclass="red">
      <body name="arm" pos="0 0 0.1">
        <joint name="a1" axis="0 0 1"/><geom/>
        <body name="fore" pos="0.3 0 0" euler="0 30 0"><joint name="a2"/><geom/>
          <site name="tip" pos="0.2 0 0"/></body></body>
    </frame>
    <body name="post" pos="1 0 0" euler="0 0 90"><joint name="p" type="slide" axis="0 0 1" range="0 1"/><geom/>
      <attach body="arm" prefix="copy_"/>
    </body>
  </worldbody>
  <equality><joint joint1="a2" joint2="a1" polycoef="0 2 0 0 0"/></equality>
</mujoco>
