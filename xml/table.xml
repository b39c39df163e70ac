<!-- A desk with a sheet of paper; the paper's top face is the writing plane. -->
<mujoco model="table">
  <asset>
    <material name="wood" rgba="0.55 0.42 0.3 1"/>
    <material name="paper" rgba="0.97 0.97 0.94 1"/>
  </asset>
  <default>
    <default class="table">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
  </default>
  <worldbody>
    <!-- Positions are set by the Table entity from the writing height. -->
    <body name="table" childclass="table">
      <geom name="top" type="box" size="0.6 0.33 0.01" pos="0 0.35 -0.011" material="wood"/>
      <geom name="paper" type="box" size="0.52 0.27 0.0005" pos="0 0.35 -0.0005" material="paper"/>
    </body>
  </worldbody>
</mujoco>
