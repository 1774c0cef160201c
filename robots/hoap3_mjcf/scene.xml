<!--
  The bench scene of Arie et al. (2011) Sec 3.1 / Fig 9-10: HOAP-3 seated on a chair at a bench,
  a block painted half blue (its left, +y) and half red (its right, -y), and a one-armed human
  demonstrator across the bench with a green glove.

  Block: 4 (x) x 6 (y) x 8 (z) cm, 0.1 kg, friction 0.6, condim 4, standing 0.15 m in front of
  the chest (the design said ~0.19 m; 0.15 m keeps the knock-over after a right move inside the
  0.26 m reach of the left hand). Pushed above 6 cm / (2 * 0.6) = 5 cm it tips, below it slides.

  Demonstrator: a fixed torso and one arm (ball shoulder, hinge elbow) whose hand is pulled by a
  mocap body through a `connect` equality (a position-only weld: the glove is a sphere, so its
  orientation does not matter and the 4-DOF arm stays free to swing its elbow). Its base
  `demonstrator` turns about the vertical axis through the block's nominal position; the
  environment sets that angle (the view) at reset. Only the glove collides.

  Grasps: `grasp` welds the block to the robot's left hand while both hands touch it (the
  two-handed lift, U); `glove_grasp` welds it to the glove (the demonstrator's one-handed lift).
  Both are switched by the environment, with their relative pose taken at the moment of switching.
-->
<mujoco model="hoap3 bench scene">
  <include file="hoap3.xml"/>

  <option timestep="0.002" integrator="implicitfast" cone="elliptic"/>

  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480" azimuth="90" elevation="-15"/>
    <headlight ambient="0.5 0.5 0.5" diffuse="0.4 0.4 0.4"/>
  </visual>

  <default>
    <default class="scene_visual">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
    </default>
    <default class="scene_collision">
      <geom group="3" contype="1" conaffinity="1" condim="4" friction="0.6 0.01 0.001"/>
    </default>
    <default class="demo">
      <joint damping="0.5" armature="0.01"/>
      <default class="demo_visual">
        <geom contype="0" conaffinity="0" group="2" density="0" material="skin"/>
      </default>
    </default>
  </default>

  <asset>
    <texture type="skybox" builtin="flat" rgb1="0.9 0.9 0.92" rgb2="0.9 0.9 0.92" width="32" height="32"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.55 0.55 0.58" rgb2="0.5 0.5 0.53" width="64" height="64"/>
    <material name="floor" texture="grid" texrepeat="8 8"/>
    <material name="wood" rgba="0.72 0.58 0.42 1"/>
    <material name="chair" rgba="0.30 0.22 0.16 1"/>
    <material name="block_blue" rgba="0.1 0.2 0.9 1"/>
    <material name="block_red" rgba="0.9 0.1 0.1 1"/>
    <material name="skin" rgba="0.85 0.7 0.6 1"/>
    <material name="shirt" rgba="0.55 0.55 0.45 1"/>
    <material name="glove" rgba="0.1 0.8 0.15 1"/>
  </asset>

  <worldbody>
    <light name="top" pos="0.2 0 1.5" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" class="scene_visual" type="plane" size="1.5 1.5 0.05" material="floor"/>

    <!-- Chair: seat, back, legs (visual only: the chest is fixed). -->
    <geom name="chair_seat" class="scene_visual" type="box" size="0.12 0.13 0.02" pos="-0.05 0 0.14" material="chair"/>
    <geom name="chair_back" class="scene_visual" type="box" size="0.015 0.13 0.2" pos="-0.17 0 0.34" material="chair"/>
    <geom name="chair_leg" class="scene_visual" type="box" size="0.1 0.1 0.06" pos="-0.05 0 0.06" material="chair"/>

    <!-- Bench: top surface at z = 0.38, front edge 5 cm in front of the chest. -->
    <body name="bench" pos="0.25 0 0.36">
      <geom name="bench_top" class="scene_collision" type="box" size="0.2 0.35 0.02"/>
      <geom name="bench_top_visual" class="scene_visual" type="box" size="0.2 0.35 0.02" material="wood"/>
      <geom class="scene_visual" type="box" size="0.015 0.015 0.17" pos="-0.18 0.32 -0.19" material="wood"/>
      <geom class="scene_visual" type="box" size="0.015 0.015 0.17" pos="-0.18 -0.32 -0.19" material="wood"/>
      <geom class="scene_visual" type="box" size="0.015 0.015 0.17" pos="0.18 0.32 -0.19" material="wood"/>
      <geom class="scene_visual" type="box" size="0.015 0.015 0.17" pos="0.18 -0.32 -0.19" material="wood"/>
    </body>

    <body name="block" pos="0.11 0.017 0.42">
      <freejoint name="block"/>
      <inertial pos="0 0 0" mass="0.1" diaginertia="6.67e-5 6.67e-5 2.67e-5"/>
      <geom name="block_collision" class="scene_collision" type="box" size="0.02 0.02 0.04"/>
      <geom name="block_blue" class="scene_visual" type="box" size="0.02 0.01 0.04" pos="0 0.01 0" material="block_blue"/>
      <geom name="block_red" class="scene_visual" type="box" size="0.02 0.01 0.04" pos="0 -0.01 0" material="block_red"/>
      <site name="block_center" pos="0 0 0" size="0.004"/>
    </body>

    <!-- Demonstrator: base on the block's vertical axis, torso 0.38 m across the bench. -->
    <body name="demonstrator" pos="0.12 0.017 0.38" childclass="demo">
      <body name="demo_torso" pos="0.40 0 0">
        <geom class="demo_visual" name="demo_torso_visual" type="box" size="0.08 0.17 0.25" pos="0.02 0 0.25" material="shirt"/>
        <geom class="demo_visual" name="demo_head_visual" type="sphere" size="0.09" pos="0.02 0 0.62"/>
        <body name="demo_upper_arm" pos="-0.02 0.2 0.42" gravcomp="1">
          <inertial pos="0 0 -0.14" mass="1.5" diaginertia="0.01 0.01 0.002"/>
          <joint name="demo_shoulder" type="ball" damping="0.3"/>
          <geom class="demo_visual" type="capsule" fromto="0 0 0 0 0 -0.28" size="0.035" material="shirt"/>
          <body name="demo_forearm" pos="0 0 -0.28" gravcomp="1">
            <inertial pos="0 0 -0.13" mass="1.0" diaginertia="0.006 0.006 0.001"/>
            <joint name="demo_elbow" type="hinge" axis="0 1 0" range="0 150" limited="true" damping="0.3"/>
            <geom class="demo_visual" type="capsule" fromto="0 0 0 0 0 -0.24" size="0.028"/>
            <body name="demo_hand" pos="0 0 -0.265" gravcomp="1">
              <inertial pos="0 0 0" mass="0.3" diaginertia="1e-4 1e-4 1e-4"/>
              <geom name="glove_visual" class="demo_visual" type="sphere" size="0.025" material="glove"/>
              <geom name="glove_collision" type="sphere" size="0.025" group="3" contype="2" conaffinity="1" condim="4" friction="0.8 0.01 0.001"/>
              <site name="glove" pos="0 0 0" size="0.005"/>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- At the glove's qpos0 position: `connect` keeps the offset it compiles with. -->
    <body name="demo_target" mocap="true" pos="0.5 0.217 0.255">
      <site name="demo_target" size="0.005" group="4"/>
    </body>
  </worldbody>

  <equality>
    <connect name="demo_drive" body1="demo_hand" body2="demo_target" anchor="0 0 0" solref="0.01 1"/>
    <weld name="grasp" body1="l_forearm_link" body2="block" active="false" solref="0.01 1"/>
    <weld name="glove_grasp" body1="demo_hand" body2="block" active="false" solref="0.01 1"/>
  </equality>

  <keyframe>
    <!-- Arms at home (hands in front of the shoulders, clear of the block), head looking at the
         block, block standing at offset 0, demonstrator's glove parked at its chest. -->
    <key name="home"
      qpos="0 0.5236  0.69813 -0.20944 0 -1.9199  0.69813 0.20944 0 -1.9199
            0.11 0.017 0.42 1 0 0 0  0.94543 -0.13524 -0.2761 -0.10785 1.8833"
      ctrl="0.69813 -0.20944 0 -1.9199 0.69813 0.20944 0 -1.9199 0 0.5236"
      mpos="0.39 0.187 0.5"/>
  </keyframe>

  <contact>
    <exclude body1="bench" body2="demo_hand"/>
  </contact>
</mujoco>
