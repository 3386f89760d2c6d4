<!-- Keys of a model attached by an attached model (keys_outer.xml, which
     attaches keys_arm.xml): prefixed by both attaches. -->
<mujoco model="knested">
  <asset>
    <model name="kouter" file="keys_outer.xml"/>
  </asset>
  <worldbody>
    <body name="stand">
      <joint name="turn" axis="0 0 1"/>
      <geom size="0.03"/>
      <attach model="kouter" body="carriage" prefix="o_"/>
    </body>
  </worldbody>
</mujoco>
