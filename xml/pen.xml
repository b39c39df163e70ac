<!-- A pen on the flange: its axis is the flange's z axis; the tip site is 0.12 m out. -->
<mujoco model="pen">
  <compiler angle="radian"/>
  <default>
    <default class="pen">
      <geom contype="0" conaffinity="0" group="2"/>
    </default>
  </default>
  <asset>
    <material name="barrel" rgba="0.12 0.16 0.35 1"/>
    <material name="holder" rgba="0.3 0.3 0.3 1"/>
    <material name="nib" rgba="0.85 0.1 0.1 1"/>
  </asset>
  <worldbody>
    <body name="pen" childclass="pen" gravcomp="1">
      <inertial mass="0.03" pos="0 0 0.06" diaginertia="3.7e-5 3.7e-5 1e-6"/>
      <geom name="holder" type="cylinder" size="0.02 0.01" pos="0 0 0.01" material="holder"/>
      <geom name="barrel" type="cylinder" size="0.006 0.045" pos="0 0 0.065" material="barrel"/>
      <geom name="nib" type="capsule" size="0.0015" fromto="0 0 0.11 0 0 0.1185" material="nib"/>
      <site name="tip" pos="0 0 0.12" size="0.002" rgba="1 0 0 1" group="5"/>
    </body>
  </worldbody>
</mujoco>
