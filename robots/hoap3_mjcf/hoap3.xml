<!--
  Fujitsu HOAP-3, seated upper body, as used by Arie et al. (2011) Sec 3.1.

  Numbers (README.md beside this file; from the HOAP-3 manual as quoted in public HOAP-3 URDFs):
  x forward, y left, z up, origin at the chest joint. Shoulders at (-0.035, +-0.111, 0.125);
  upper arm 0.111 m; elbow to hand end 0.171 m; neck pan axis at (-0.035, 0, 0.125), tilt axis
  0.103 m above it and 0.015 m forward; camera 0.06 m in front of the tilt axis. Its fovy is
  60 deg, not the design's ~45: the block stands only ~0.11 m from the camera (the arms reach no
  further) and 60 deg keeps the hands around it in view.
  Masses (kg): chest 3.26; arm links 0.210, 0.234, 0.1965, 0.216; head 0.071 + 0.412.
  Inertias are those of the solid primitive each link is drawn as (cylinder/box formulas).

  The chest is fixed to the chair (the robot sits; no legs). Only the hands (green spheres) have
  collision geoms: the rest of the arm never reaches the block in the taught motions, and leaving
  it out keeps contacts to the ones that matter. Visual geoms are group 2, collision group 3.
  Servos: position actuators (kp 30, critically damped, +-4 N m arms; kp 5 neck) with gravity
  compensation on the moving links, a stand-in for HOAP-3's stiff position servos.
-->
<mujoco model="hoap3">
  <compiler angle="degree" autolimits="true"/>

  <default>
    <default class="hoap3">
      <joint damping="0.05" armature="0.005" limited="true"/>
      <position kp="30" dampratio="1" forcerange="-4 4" inheritrange="1"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom group="3" density="0" condim="4" friction="0.8 0.01 0.001"/>
        <default class="hand">
          <geom type="sphere" size="0.015" contype="2" conaffinity="1"/>
        </default>
      </default>
      <default class="neck">
        <joint damping="0.02" armature="0.002"/>
        <position kp="5" dampratio="1" forcerange="-2 2"/>
      </default>
      <default class="r_roll">
        <joint range="-90 0"/>
      </default>
      <default class="l_roll">
        <joint range="0 90"/>
      </default>
      <default class="pitch">
        <joint axis="0 -1 0" range="-90 140"/>
      </default>
      <default class="yaw">
        <joint axis="0 0 1" range="-90 90"/>
      </default>
      <default class="elbow">
        <joint axis="0 1 0" range="-115 0"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="hoap_white" rgba="0.85 0.85 0.88 1"/>
    <material name="hoap_grey" rgba="0.35 0.36 0.40 1"/>
    <material name="hoap_hand" rgba="0.1 0.8 0.15 1"/>
  </asset>

  <worldbody>
    <!-- Chest joint 0.27 m above the floor: seated on the chair, the bench top 0.11 m above it. -->
    <body name="chest" pos="0 0 0.27" childclass="hoap3">
      <inertial pos="0 0 0.05" mass="3.26" diaginertia="0.0217 0.0136 0.0136"/>
      <geom class="visual" name="chest_visual" type="box" size="0.05 0.1 0.1" pos="-0.035 0 0.03" material="hoap_white"/>
      <geom class="visual" name="pelvis_visual" type="box" size="0.05 0.07 0.04" pos="-0.035 0 -0.1" material="hoap_grey"/>

      <body name="neck_link" pos="-0.035 0 0.125" gravcomp="1">
        <inertial pos="0 0 0.025" mass="0.071" diaginertia="2.2e-5 2.2e-5 1.4e-5"/>
        <joint name="neck_pan" class="neck" axis="0 0 1" range="-60 60"/>
        <geom class="visual" name="neck_visual" type="cylinder" size="0.02 0.025" pos="0 0 0.025" material="hoap_grey"/>
        <body name="head" pos="0.015 0 0.103" gravcomp="1">
          <inertial pos="0 0 0.01" mass="0.412" diaginertia="6.2e-4 6.2e-4 6.9e-4"/>
          <joint name="neck_tilt" class="neck" axis="0 1 0" range="-15 45"/>
          <geom class="visual" name="head_visual" type="box" size="0.05 0.06 0.045" pos="0 0 0.01" material="hoap_white"/>
          <site name="eye_site" pos="0.06 0 0" size="0.005"/>
          <camera name="eye" pos="0.06 0 0" xyaxes="0 -1 0 0 0 1" fovy="60"/>
        </body>
      </body>

      <body name="r_shoulder_link" pos="-0.035 -0.111 0.125" gravcomp="1">
        <inertial pos="0 0 0" mass="0.210" diaginertia="6.1e-5 6.6e-5 6.1e-5"/>
        <joint name="r_shoulder_pitch" class="pitch"/>
        <geom class="visual" type="cylinder" size="0.025 0.02" quat="0.7071068 0.7071068 0 0" material="hoap_grey"/>
        <body name="r_upper_arm_link" gravcomp="1">
          <inertial pos="0 0 -0.025" mass="0.234" diaginertia="7.7e-5 7.7e-5 5.7e-5"/>
          <joint name="r_shoulder_roll" class="r_roll" axis="1 0 0"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.05" size="0.022" material="hoap_white"/>
          <body name="r_yaw_link" pos="0 0 -0.05" gravcomp="1">
            <inertial pos="0 0 -0.03" mass="0.1965" diaginertia="8.1e-5 8.1e-5 3.9e-5"/>
            <joint name="r_upper_arm_yaw" class="yaw"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.061" size="0.02" material="hoap_white"/>
            <body name="r_forearm_link" pos="0 0 -0.061" gravcomp="1">
              <inertial pos="0 0 -0.085" mass="0.216" diaginertia="5.4e-4 5.4e-4 3.5e-5"/>
              <joint name="r_elbow" class="elbow"/>
              <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.14" size="0.016" material="hoap_grey"/>
              <geom class="visual" name="r_hand_visual" type="sphere" size="0.015" pos="0 0 -0.156" material="hoap_hand"/>
              <geom class="hand" name="r_hand_collision" pos="0 0 -0.156"/>
              <site name="r_hand" pos="0 0 -0.156" size="0.005"/>
            </body>
          </body>
        </body>
      </body>

      <body name="l_shoulder_link" pos="-0.035 0.111 0.125" gravcomp="1">
        <inertial pos="0 0 0" mass="0.210" diaginertia="6.1e-5 6.6e-5 6.1e-5"/>
        <joint name="l_shoulder_pitch" class="pitch"/>
        <geom class="visual" type="cylinder" size="0.025 0.02" quat="0.7071068 0.7071068 0 0" material="hoap_grey"/>
        <body name="l_upper_arm_link" gravcomp="1">
          <inertial pos="0 0 -0.025" mass="0.234" diaginertia="7.7e-5 7.7e-5 5.7e-5"/>
          <joint name="l_shoulder_roll" class="l_roll" axis="1 0 0"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.05" size="0.022" material="hoap_white"/>
          <body name="l_yaw_link" pos="0 0 -0.05" gravcomp="1">
            <inertial pos="0 0 -0.03" mass="0.1965" diaginertia="8.1e-5 8.1e-5 3.9e-5"/>
            <joint name="l_upper_arm_yaw" class="yaw"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.061" size="0.02" material="hoap_white"/>
            <body name="l_forearm_link" pos="0 0 -0.061" gravcomp="1">
              <inertial pos="0 0 -0.085" mass="0.216" diaginertia="5.4e-4 5.4e-4 3.5e-5"/>
              <joint name="l_elbow" class="elbow"/>
              <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.14" size="0.016" material="hoap_grey"/>
              <geom class="visual" name="l_hand_visual" type="sphere" size="0.015" pos="0 0 -0.156" material="hoap_hand"/>
              <geom class="hand" name="l_hand_collision" pos="0 0 -0.156"/>
              <site name="l_hand" pos="0 0 -0.156" size="0.005"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- Order = the paper's P vector: right arm 4, left arm 4. -->
    <position class="hoap3" name="r_shoulder_pitch" joint="r_shoulder_pitch"/>
    <position class="hoap3" name="r_shoulder_roll" joint="r_shoulder_roll"/>
    <position class="hoap3" name="r_upper_arm_yaw" joint="r_upper_arm_yaw"/>
    <position class="hoap3" name="r_elbow" joint="r_elbow"/>
    <position class="hoap3" name="l_shoulder_pitch" joint="l_shoulder_pitch"/>
    <position class="hoap3" name="l_shoulder_roll" joint="l_shoulder_roll"/>
    <position class="hoap3" name="l_upper_arm_yaw" joint="l_upper_arm_yaw"/>
    <position class="hoap3" name="l_elbow" joint="l_elbow"/>
    <position class="neck" name="neck_pan" joint="neck_pan"/>
    <position class="neck" name="neck_tilt" joint="neck_tilt"/>
  </actuator>
</mujoco>
