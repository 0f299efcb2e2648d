<!--
  wbl_mujoco humanoid: the project's own torque-controlled humanoid (written for wbl_mujoco).

  Size: 1.71 m tall with straight legs (1.69 m at home), 62.8 kg; at the home keyframe the CoM is
  0.921 m and the pelvis origin 0.914 m above the soles. Leg: hip joint to sole 0.86 m (thigh 0.40,
  shank 0.40, ankle 0.06); hip joints 0.18 m apart; shoulders 0.38 m apart; arm: shoulder to palm
  centre 0.64 m; grasp sites 2.03 m above the soles with the arms straight up at home.
  Frames: x forward, y left, z up. All joint angles are in radians; at qpos = 0 the robot stands
  with straight legs and the arms hanging down.

  The same file is read by MuJoCo and by Pinocchio (pin.buildModelFromMJCF(path): the free joint
  becomes Pinocchio's free flyer; sites become operational frames):
  - the robot is the first (and only) body under <worldbody>; there is no floor, light or
    <include> in this file (scenes add them; see wbl_mujoco.robot.flat_ground for a test floor);
  - every body has an explicit <inertial> (diagonal, aligned with the body frame), so both
    libraries use identical inertias independent of geom-derived inertia;
  - joint armature and damping are written on each joint (no joint defaults classes).

  Joint sign conventions (right-hand rule about the listed axis):
  - hip/ankle/waist/shoulder "pitch" and knee/elbow about +y: negative hip_pitch swings the thigh
    forward, positive knee bends the knee (shank back), negative shoulder_pitch raises the arm
    forward (-pi: straight up), negative elbow flexes the forearm forward;
  - "roll" about +x: positive moves a left limb outward (left), negative a right limb outward;
  - "yaw" about +z.
  Ankle pitch range [-1.2, 0.7] rad (negative: dorsiflexion, the shank leaning forward over a
  flat sole): the walking gait's crouch (CoM 0.73 m, flat soles, no toe-off) needs 1.0-1.05 rad
  of dorsiflexion in late stance of a 0.6 m step; with -0.9 the pelvis pitched 45-50 deg to
  make up for it (see WALK_COM_HEIGHT in wbl_mujoco/control/driver.py).

  Collision filtering (contype / conaffinity bit masks; MuJoCo collides two geoms when
  (contype1 & conaffinity2) or (contype2 & conaffinity1) is non-zero; parent-child pairs are
  filtered by MuJoCo anyway):
    bit 0 (1): the world. Scene geoms (floor, stairs, handles, human) must have bit 0 set in both
               contype and conaffinity (MuJoCo's default 1/1 does).
    bit 1 (2): left leg     -> contype 2, conaffinity 1|4 = 5  (world and right leg)
    bit 2 (4): right leg    -> contype 4, conaffinity 1|2 = 3  (world and left leg)
    bit 3 (8): upper body (pelvis, torso, head, arms, hands) -> contype 8, conaffinity 1 (world)
  So the two legs can collide with each other (crossing steps), nothing collides with the pelvis,
  torso or arms of the robot itself, and every link, hands included, collides with the world.

  Feet: the sole plane is 0.06 m below the ankle joint; the sole is 0.24 m x 0.11 m, from 0.085 m
  behind to 0.155 m in front of the ankle. Four corner spheres (radius 0.01) per foot rest exactly
  on the sole plane and are the only geoms touching flat ground (the foot box ends 4 mm above the
  sole). The corner geoms have stiff contacts (solref 0.004 1, solimp 0.95 0.99 0.001), friction
  1.0 and priority 1, so their contact parameters win over scene geoms of priority 0 (a scene
  geom with priority >= 1 would override them). Corner names: <side>_foot_c0 toe-left,
  c1 toe-right, c2 heel-right, c3 heel-left.

  Sites: <side>_sole (sole centre, on the sole plane, z up), <side>_grasp (palm centre, 0.08 m
  below the wrist), head. Keyframe "home": standing, knees 0.4 rad, corners exactly on z = 0.
-->
<mujoco model="wbl_humanoid">
  <compiler angle="radian" autolimits="true" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="implicitfast" cone="elliptic" impratio="10"/>

  <default>
    <geom condim="3" friction="1.0 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001"/>
    <motor gear="1" ctrllimited="true"/>
    <default class="left_leg">
      <geom contype="2" conaffinity="5" rgba="0.30 0.45 0.70 1"/>
    </default>
    <default class="right_leg">
      <geom contype="4" conaffinity="3" rgba="0.30 0.45 0.70 1"/>
    </default>
    <default class="upper">
      <geom contype="8" conaffinity="1" rgba="0.75 0.75 0.78 1"/>
    </default>
    <default class="left_corner">
      <geom type="sphere" size="0.01" contype="2" conaffinity="5" priority="1" solref="0.004 1"
            solimp="0.95 0.99 0.001" friction="1.0 0.005 0.0001" rgba="0.9 0.3 0.2 1"/>
    </default>
    <default class="right_corner">
      <geom type="sphere" size="0.01" contype="4" conaffinity="3" priority="1" solref="0.004 1"
            solimp="0.95 0.99 0.001" friction="1.0 0.005 0.0001" rgba="0.9 0.3 0.2 1"/>
    </default>
  </default>

  <worldbody>
    <body name="pelvis" pos="0 0 0.91405326">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="8.0" diaginertia="0.0581 0.0301 0.0621"/>
      <geom name="pelvis" class="upper" type="box" size="0.08 0.12 0.06" rgba="0.35 0.35 0.40 1"/>
      <camera name="track" mode="trackcom" pos="0 -3.4 0.15" xyaxes="1 0 0 0 0.05 1"/>

      <!-- ============================ left leg ============================ -->
      <body name="left_hip_yaw_link" pos="0 0.09 -0.02">
        <joint name="left_hip_yaw" type="hinge" axis="0 0 1" range="-0.8 0.8"
               actuatorfrcrange="-250 250" armature="0.05" damping="0.8"/>
        <inertial pos="0 0 -0.02" mass="1.0" diaginertia="0.002 0.002 0.002"/>
        <body name="left_hip_roll_link" pos="0 0 -0.05">
          <joint name="left_hip_roll" type="hinge" axis="1 0 0" range="-0.5 0.8"
                 actuatorfrcrange="-250 250" armature="0.05" damping="0.8"/>
          <inertial pos="0 0 0" mass="1.0" diaginertia="0.002 0.002 0.002"/>
          <body name="left_thigh" pos="0 0 0">
            <joint name="left_hip_pitch" type="hinge" axis="0 1 0" range="-2.4 0.9"
                   actuatorfrcrange="-300 300" armature="0.05" damping="0.8"/>
            <inertial pos="0 0 -0.17" mass="6.0" diaginertia="0.0854 0.0854 0.0108"/>
            <geom name="left_thigh" class="left_leg" type="capsule" fromto="0 0 -0.06 0 0 -0.34"
                  size="0.06"/>
            <body name="left_shank" pos="0 0 -0.40">
              <joint name="left_knee" type="hinge" axis="0 1 0" range="0 2.6"
                     actuatorfrcrange="-300 300" armature="0.05" damping="0.8"/>
              <inertial pos="0 0 -0.16" mass="3.5" diaginertia="0.04844 0.04844 0.003544"/>
              <geom name="left_shank" class="left_leg" type="capsule" fromto="0 0 -0.05 0 0 -0.34"
                    size="0.045"/>
              <body name="left_ankle_link" pos="0 0 -0.40">
                <joint name="left_ankle_pitch" type="hinge" axis="0 1 0" range="-1.2 0.7"
                       actuatorfrcrange="-150 150" armature="0.03" damping="0.5"/>
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.0003 0.0003 0.0003"/>
                <body name="left_foot" pos="0 0 0">
                  <joint name="left_ankle_roll" type="hinge" axis="1 0 0" range="-0.4 0.4"
                         actuatorfrcrange="-150 150" armature="0.03" damping="0.5"/>
                  <inertial pos="0.035 0 -0.035" mass="1.0" diaginertia="0.001308 0.0051 0.005808"/>
                  <geom name="left_foot" class="left_leg" type="box" pos="0.035 0 -0.031"
                        size="0.12 0.055 0.025" rgba="0.20 0.22 0.28 1"/>
                  <geom name="left_foot_c0" class="left_corner" pos="0.145 0.045 -0.05"/>
                  <geom name="left_foot_c1" class="left_corner" pos="0.145 -0.045 -0.05"/>
                  <geom name="left_foot_c2" class="left_corner" pos="-0.075 -0.045 -0.05"/>
                  <geom name="left_foot_c3" class="left_corner" pos="-0.075 0.045 -0.05"/>
                  <site name="left_sole" pos="0.035 0 -0.06" size="0.01" rgba="1 1 0 0.5"/>
                  <site name="left_toe" pos="0.145 0 -0.06" size="0.008" rgba="1 0.5 0 0.5"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- ============================ right leg =========================== -->
      <body name="right_hip_yaw_link" pos="0 -0.09 -0.02">
        <joint name="right_hip_yaw" type="hinge" axis="0 0 1" range="-0.8 0.8"
               actuatorfrcrange="-250 250" armature="0.05" damping="0.8"/>
        <inertial pos="0 0 -0.02" mass="1.0" diaginertia="0.002 0.002 0.002"/>
        <body name="right_hip_roll_link" pos="0 0 -0.05">
          <joint name="right_hip_roll" type="hinge" axis="1 0 0" range="-0.8 0.5"
                 actuatorfrcrange="-250 250" armature="0.05" damping="0.8"/>
          <inertial pos="0 0 0" mass="1.0" diaginertia="0.002 0.002 0.002"/>
          <body name="right_thigh" pos="0 0 0">
            <joint name="right_hip_pitch" type="hinge" axis="0 1 0" range="-2.4 0.9"
                   actuatorfrcrange="-300 300" armature="0.05" damping="0.8"/>
            <inertial pos="0 0 -0.17" mass="6.0" diaginertia="0.0854 0.0854 0.0108"/>
            <geom name="right_thigh" class="right_leg" type="capsule" fromto="0 0 -0.06 0 0 -0.34"
                  size="0.06"/>
            <body name="right_shank" pos="0 0 -0.40">
              <joint name="right_knee" type="hinge" axis="0 1 0" range="0 2.6"
                     actuatorfrcrange="-300 300" armature="0.05" damping="0.8"/>
              <inertial pos="0 0 -0.16" mass="3.5" diaginertia="0.04844 0.04844 0.003544"/>
              <geom name="right_shank" class="right_leg" type="capsule" fromto="0 0 -0.05 0 0 -0.34"
                    size="0.045"/>
              <body name="right_ankle_link" pos="0 0 -0.40">
                <joint name="right_ankle_pitch" type="hinge" axis="0 1 0" range="-1.2 0.7"
                       actuatorfrcrange="-150 150" armature="0.03" damping="0.5"/>
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.0003 0.0003 0.0003"/>
                <body name="right_foot" pos="0 0 0">
                  <joint name="right_ankle_roll" type="hinge" axis="1 0 0" range="-0.4 0.4"
                         actuatorfrcrange="-150 150" armature="0.03" damping="0.5"/>
                  <inertial pos="0.035 0 -0.035" mass="1.0" diaginertia="0.001308 0.0051 0.005808"/>
                  <geom name="right_foot" class="right_leg" type="box" pos="0.035 0 -0.031"
                        size="0.12 0.055 0.025" rgba="0.20 0.22 0.28 1"/>
                  <geom name="right_foot_c0" class="right_corner" pos="0.145 0.045 -0.05"/>
                  <geom name="right_foot_c1" class="right_corner" pos="0.145 -0.045 -0.05"/>
                  <geom name="right_foot_c2" class="right_corner" pos="-0.075 -0.045 -0.05"/>
                  <geom name="right_foot_c3" class="right_corner" pos="-0.075 0.045 -0.05"/>
                  <site name="right_sole" pos="0.035 0 -0.06" size="0.01" rgba="1 1 0 0.5"/>
                  <site name="right_toe" pos="0.145 0 -0.06" size="0.008" rgba="1 0.5 0 0.5"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- ======================== waist, torso, head ====================== -->
      <body name="waist_link" pos="0 0 0.10">
        <joint name="waist_yaw" type="hinge" axis="0 0 1" range="-1.0 1.0"
               actuatorfrcrange="-150 150" armature="0.05" damping="0.8"/>
        <inertial pos="0 0 0" mass="1.0" diaginertia="0.002 0.002 0.002"/>
        <body name="torso" pos="0 0 0">
          <joint name="waist_pitch" type="hinge" axis="0 1 0" range="-0.4 1.2"
                 actuatorfrcrange="-150 150" armature="0.05" damping="0.8"/>
          <inertial pos="0 0 0.30" mass="18.0" diaginertia="0.7645 0.6917 0.1821"/>
          <geom name="torso" class="upper" type="box" pos="0 0 0.22" size="0.10 0.15 0.20"/>
          <geom name="neck" class="upper" type="capsule" fromto="0 0 0.42 0 0 0.48" size="0.04"/>
          <geom name="head" class="upper" type="sphere" pos="0 0 0.58" size="0.10"/>
          <!-- visual only: a visor marks the front of the head -->
          <geom name="visor" type="box" pos="0.08 0 0.60" size="0.03 0.07 0.025" contype="0"
                conaffinity="0" group="1" rgba="0.10 0.12 0.18 1"/>
          <site name="head" pos="0 0 0.58" size="0.01" rgba="1 1 0 0"/>

          <!-- ========================== left arm ========================== -->
          <body name="left_shoulder_link" pos="0 0.19 0.38">
            <joint name="left_shoulder_pitch" type="hinge" axis="0 1 0" range="-3.2 1.0"
                   actuatorfrcrange="-100 100" armature="0.03" damping="0.5"/>
            <inertial pos="0 0 0" mass="0.8" diaginertia="0.001 0.001 0.001"/>
            <body name="left_shoulder_roll_link" pos="0 0 0">
              <joint name="left_shoulder_roll" type="hinge" axis="1 0 0" range="-0.3 2.8"
                     actuatorfrcrange="-100 100" armature="0.03" damping="0.5"/>
              <inertial pos="0 0 0" mass="0.8" diaginertia="0.001 0.001 0.001"/>
              <body name="left_upper_arm" pos="0 0 0">
                <joint name="left_shoulder_yaw" type="hinge" axis="0 0 1" range="-1.6 1.6"
                       actuatorfrcrange="-100 100" armature="0.03" damping="0.5"/>
                <inertial pos="0 0 -0.13" mass="1.8" diaginertia="0.01334 0.01334 0.00144"/>
                <geom name="left_upper_arm" class="upper" type="capsule"
                      fromto="0 0 -0.03 0 0 -0.26" size="0.04"/>
                <body name="left_forearm" pos="0 0 -0.29">
                  <joint name="left_elbow" type="hinge" axis="0 1 0" range="-2.6 0"
                         actuatorfrcrange="-60 60" armature="0.02" damping="0.5"/>
                  <inertial pos="0 0 -0.12" mass="1.2" diaginertia="0.007658 0.007658 0.000735"/>
                  <geom name="left_forearm" class="upper" type="capsule"
                        fromto="0 0 -0.02 0 0 -0.25" size="0.035"/>
                  <body name="left_hand" pos="0 0 -0.27">
                    <inertial pos="0 0 -0.07" mass="0.5" diaginertia="0.0009 0.0008 0.0003"/>
                    <geom name="left_hand" class="upper" type="box" pos="0 0 -0.075"
                          size="0.04 0.02 0.06" rgba="0.20 0.22 0.28 1"/>
                    <site name="left_grasp" pos="0 0 -0.08" size="0.012" rgba="0 1 0 0.6"/>
                  </body>
                </body>
              </body>
            </body>
          </body>

          <!-- ========================== right arm ========================= -->
          <body name="right_shoulder_link" pos="0 -0.19 0.38">
            <joint name="right_shoulder_pitch" type="hinge" axis="0 1 0" range="-3.2 1.0"
                   actuatorfrcrange="-100 100" armature="0.03" damping="0.5"/>
            <inertial pos="0 0 0" mass="0.8" diaginertia="0.001 0.001 0.001"/>
            <body name="right_shoulder_roll_link" pos="0 0 0">
              <joint name="right_shoulder_roll" type="hinge" axis="1 0 0" range="-2.8 0.3"
                     actuatorfrcrange="-100 100" armature="0.03" damping="0.5"/>
              <inertial pos="0 0 0" mass="0.8" diaginertia="0.001 0.001 0.001"/>
              <body name="right_upper_arm" pos="0 0 0">
                <joint name="right_shoulder_yaw" type="hinge" axis="0 0 1" range="-1.6 1.6"
                       actuatorfrcrange="-100 100" armature="0.03" damping="0.5"/>
                <inertial pos="0 0 -0.13" mass="1.8" diaginertia="0.01334 0.01334 0.00144"/>
                <geom name="right_upper_arm" class="upper" type="capsule"
                      fromto="0 0 -0.03 0 0 -0.26" size="0.04"/>
                <body name="right_forearm" pos="0 0 -0.29">
                  <joint name="right_elbow" type="hinge" axis="0 1 0" range="-2.6 0"
                         actuatorfrcrange="-60 60" armature="0.02" damping="0.5"/>
                  <inertial pos="0 0 -0.12" mass="1.2" diaginertia="0.007658 0.007658 0.000735"/>
                  <geom name="right_forearm" class="upper" type="capsule"
                        fromto="0 0 -0.02 0 0 -0.25" size="0.035"/>
                  <body name="right_hand" pos="0 0 -0.27">
                    <inertial pos="0 0 -0.07" mass="0.5" diaginertia="0.0009 0.0008 0.0003"/>
                    <geom name="right_hand" class="upper" type="box" pos="0 0 -0.075"
                          size="0.04 0.02 0.06" rgba="0.20 0.22 0.28 1"/>
                    <site name="right_grasp" pos="0 0 -0.08" size="0.012" rgba="0 1 0 0.6"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="left_hip_yaw" joint="left_hip_yaw" ctrlrange="-250 250"/>
    <motor name="left_hip_roll" joint="left_hip_roll" ctrlrange="-250 250"/>
    <motor name="left_hip_pitch" joint="left_hip_pitch" ctrlrange="-300 300"/>
    <motor name="left_knee" joint="left_knee" ctrlrange="-300 300"/>
    <motor name="left_ankle_pitch" joint="left_ankle_pitch" ctrlrange="-150 150"/>
    <motor name="left_ankle_roll" joint="left_ankle_roll" ctrlrange="-150 150"/>
    <motor name="right_hip_yaw" joint="right_hip_yaw" ctrlrange="-250 250"/>
    <motor name="right_hip_roll" joint="right_hip_roll" ctrlrange="-250 250"/>
    <motor name="right_hip_pitch" joint="right_hip_pitch" ctrlrange="-300 300"/>
    <motor name="right_knee" joint="right_knee" ctrlrange="-300 300"/>
    <motor name="right_ankle_pitch" joint="right_ankle_pitch" ctrlrange="-150 150"/>
    <motor name="right_ankle_roll" joint="right_ankle_roll" ctrlrange="-150 150"/>
    <motor name="waist_yaw" joint="waist_yaw" ctrlrange="-150 150"/>
    <motor name="waist_pitch" joint="waist_pitch" ctrlrange="-150 150"/>
    <motor name="left_shoulder_pitch" joint="left_shoulder_pitch" ctrlrange="-100 100"/>
    <motor name="left_shoulder_roll" joint="left_shoulder_roll" ctrlrange="-100 100"/>
    <motor name="left_shoulder_yaw" joint="left_shoulder_yaw" ctrlrange="-100 100"/>
    <motor name="left_elbow" joint="left_elbow" ctrlrange="-60 60"/>
    <motor name="right_shoulder_pitch" joint="right_shoulder_pitch" ctrlrange="-100 100"/>
    <motor name="right_shoulder_roll" joint="right_shoulder_roll" ctrlrange="-100 100"/>
    <motor name="right_shoulder_yaw" joint="right_shoulder_yaw" ctrlrange="-100 100"/>
    <motor name="right_elbow" joint="right_elbow" ctrlrange="-60 60"/>
  </actuator>

  <keyframe>
    <!-- standing: hip_pitch -0.2, knee 0.4, ankle_pitch -0.2 (feet flat, ankles under hips),
         arms down with elbows slightly bent; pelvis height puts the sole corners on z = 0. -->
    <key name="home"
         qpos="0 0 0.91405326 1 0 0 0
               0 0 -0.2 0.4 -0.2 0
               0 0 -0.2 0.4 -0.2 0
               0 0
               0 0.08 0 -0.3
               0 -0.08 0 -0.3"
         ctrl="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
