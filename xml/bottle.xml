<!-- A bottle lying on a desk, with a label where the ink goes. The Bottle
     entity adds the bottle, its label's mesh and the desk from the cylinder's
     centre, radius, axis and written length. -->
<mujoco model="bottle">
  <asset>
    <material name="glass" rgba="0.35 0.55 0.42 1" specular="0.6" shininess="0.8"/>
    <material name="label" rgba="0.97 0.97 0.94 1" specular="0.1"/>
    <material name="wood" rgba="0.55 0.42 0.3 1"/>
  </asset>
  <default>
    <default class="bottle">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
  </default>
  <worldbody>
    <body name="bottle" childclass="bottle"/>
  </worldbody>
</mujoco>
