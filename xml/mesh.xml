<!-- A triangle mesh standing on a desk, with a label where the ink goes. The
     MeshProp entity adds the mesh (only seen), its label's shell, the convex
     tiles the arm must not run into, and the desk, from the posed mesh. -->
<mujoco model="mesh">
  <asset>
    <material name="ceramic" rgba="0.42 0.55 0.72 1" specular="0.5" shininess="0.6"/>
    <material name="label" rgba="0.97 0.97 0.94 1" specular="0.1"/>
    <material name="wood" rgba="0.55 0.42 0.3 1"/>
  </asset>
  <default>
    <default class="mesh">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
  </default>
  <worldbody>
    <body name="mesh" childclass="mesh"/>
  </worldbody>
</mujoco>
