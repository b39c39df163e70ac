<!-- The written part of a large sphere: a thin spherical cap over the writing
     area. The SphereCap entity fills in the mesh from the sphere's centre,
     radius and side (concave bowl or convex ball). -->
<mujoco model="sphere_cap">
  <asset>
    <material name="surface" rgba="0.96 0.96 0.92 1" specular="0.1"/>
  </asset>
  <default>
    <default class="sphere_cap">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
  </default>
  <worldbody>
    <body name="sphere_cap" childclass="sphere_cap"/>
  </worldbody>
</mujoco>
