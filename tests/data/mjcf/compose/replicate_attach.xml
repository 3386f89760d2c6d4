<!-- Replicas of an attached arm for the MJCF composition tests
     (tests/model_mjcf_compose.rs, tests/test_mjcf_compose.py): the arm's
     coupling and exclude come with the attach, then with every replica. -->
<mujoco model="replicated_attach">
  <asset>
    <model name="arm" file="attach_arm.xml"/>
  </asset>
  <worldbody>
    <replicate count="2" offset="0.5 0 0" euler="0 0 60" sep="#">
      <body name="rail" pos="0 0.2 0">
        <joint name="slide" type="slide" axis="1 0 0" range="-0.1 0.1"/>
        <geom size="0.02" contype="0" conaffinity="0"/>
        <attach model="arm" body="shoulder" prefix="arm/"/>
      </body>
    </replicate>
  </worldbody>
</mujoco>
