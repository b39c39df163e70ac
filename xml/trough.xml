<!-- A trough lying on a desk, written inside, with a label where the ink goes. The Trough
     entity adds its wall (only seen), the label's mesh, the convex tiles the arm must not run
     into and the desk, from the cylinder's centre, radius, axis and written length. -->
<mujoco model="trough">
  <asset>
    <material name="glaze" rgba="0.36 0.52 0.62 1" specular="0.4" shininess="0.5"/>
    <material name="label" rgba="0.97 0.97 0.94 1" specular="0.1"/>
    <material name="wood" rgba="0.55 0.42 0.3 1"/>
  </asset>
  <default>
    <default class="trough">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
  </default>
  <worldbody>
    <body name="trough" childclass="trough"/>
  </worldbody>
</mujoco>
