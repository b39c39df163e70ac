<!-- UR5e arm, built from Universal Robots' published DH parameters and inertias
     (see docs/model.md). Primitive geometry only; position servos with gravity
     compensation. Joint zero positions and signs equal UR's. -->
<mujoco model="ur5e">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="ur5e">
      <joint axis="0 1 0" range="-6.28319 6.28319" armature="0.1" actuatorgravcomp="true"/>
      <!-- Visual only: the pen is position-controlled against a virtual surface. -->
      <geom contype="0" conaffinity="0" group="2" material="linkgray"/>
      <position ctrlrange="-6.28319 6.28319"/>
      <default class="size3">
        <position kp="2000" kv="400" forcerange="-150 150"/>
        <default class="size3_limited">
          <joint range="-3.14159 3.14159"/>
          <position ctrlrange="-3.14159 3.14159"/>
        </default>
      </default>
      <default class="size1">
        <position kp="500" kv="100" forcerange="-28 28"/>
      </default>
      <default class="cap">
        <geom material="urblue"/>
      </default>
      <default class="joint_housing">
        <geom material="jointgray"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="urblue" rgba="0.49 0.678 0.8 1"/>
    <material name="linkgray" rgba="0.82 0.82 0.82 1"/>
    <material name="jointgray" rgba="0.278 0.278 0.278 1"/>
  </asset>

  <worldbody>
    <body name="base" quat="0 0 0 -1" childclass="ur5e" gravcomp="1">
      <inertial mass="4.0" pos="0 0 0" diaginertia="0.00443333 0.00443333 0.0072"/>
      <geom name="base_housing" class="joint_housing" type="cylinder" size="0.075 0.043" pos="0 0 0.043"/>
      <body name="shoulder_link" pos="0 0 0.163" gravcomp="1">
        <inertial mass="3.7" pos="0 0 0" diaginertia="0.0102675 0.0102675 0.00666"/>
        <joint name="shoulder_pan" class="size3" axis="0 0 1"/>
        <geom name="shoulder_housing" class="cap" type="cylinder" size="0.06 0.075" pos="0 0 -0.015"/>
        <geom name="shoulder_lift_housing" class="joint_housing" type="cylinder" size="0.06 0.06" pos="0 0.075 0" zaxis="0 1 0"/>
        <body name="upper_arm_link" pos="0 0.138 0" quat="1 0 1 0" gravcomp="1">
          <inertial mass="8.393" pos="0 0 0.2125" diaginertia="0.133886 0.133886 0.0151074"/>
          <joint name="shoulder_lift" class="size3"/>
          <geom name="upper_arm" type="capsule" size="0.045" fromto="0 0 0.06 0 0 0.37"/>
          <geom name="elbow_housing" class="cap" type="cylinder" size="0.06 0.06" pos="0 -0.07 0.425" zaxis="0 1 0"/>
          <body name="forearm_link" pos="0 -0.131 0.425" gravcomp="1">
            <inertial mass="2.275" pos="0 0 0.196" diaginertia="0.0311796 0.0311796 0.004095"/>
            <joint name="elbow" class="size3_limited"/>
            <geom name="forearm" type="capsule" size="0.035" fromto="0 0 0.06 0 0 0.345"/>
            <geom name="wrist_1_housing" class="joint_housing" type="cylinder" size="0.045 0.05" pos="0 0.065 0.392" zaxis="0 1 0"/>
            <body name="wrist_1_link" pos="0 0 0.392" quat="1 0 1 0" gravcomp="1">
              <inertial mass="1.219" pos="0 0.127 0" diaginertia="0.0025599 0.0025599 0.0021942"/>
              <joint name="wrist_1" class="size1"/>
              <geom name="wrist_2_housing" class="cap" type="cylinder" size="0.045 0.05" pos="0 0.127 0"/>
              <body name="wrist_2_link" pos="0 0.127 0" gravcomp="1">
                <inertial mass="1.219" pos="0 0 0.1" diaginertia="0.0025599 0.0025599 0.0021942"/>
                <joint name="wrist_2" class="size1" axis="0 0 1"/>
                <geom name="wrist_3_housing" class="joint_housing" type="cylinder" size="0.045 0.05" pos="0 0.05 0.1" zaxis="0 1 0"/>
                <body name="wrist_3_link" pos="0 0 0.1" gravcomp="1">
                  <inertial mass="0.1889" pos="0 0.0771683 0" quat="1 0 0 1" diaginertia="0.000132134 9.90863e-05 9.90863e-05"/>
                  <joint name="wrist_3" class="size1"/>
                  <geom name="flange_plate" class="cap" type="cylinder" size="0.032 0.01" pos="0 0.09 0" zaxis="0 1 0"/>
                  <!-- z out of the flange: tools attach here. -->
                  <site name="flange" pos="0 0.1 0" quat="-1 1 0 0" size="0.005" group="5"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="shoulder_pan" class="size3" joint="shoulder_pan"/>
    <position name="shoulder_lift" class="size3" joint="shoulder_lift"/>
    <position name="elbow" class="size3_limited" joint="elbow"/>
    <position name="wrist_1" class="size1" joint="wrist_1"/>
    <position name="wrist_2" class="size1" joint="wrist_2"/>
    <position name="wrist_3" class="size1" joint="wrist_3"/>
  </actuator>
</mujoco>
