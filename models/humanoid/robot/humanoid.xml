<!-- The seed paper's humanoid as a physical robot, for pnc simulate -plant mujoco.

     Ten links (Table I) with 22 hinge joints named as the model's angles
     (HN.alpha ...), each limited to its range of motion, NAO-sized (0.6 m,
     4.6 kg) and NAO-weighted link by link.  Axes as in figure 2 and pnc's
     pose drawings: x to the robot's right, y forward, z up.  A link with
     three angles lists its joints gamma (z), beta (y), alpha (x): MuJoCo
     composes a body's joints in order, so the link turns by
     Rz(gamma) Ry(beta) Rx(alpha) relative to its parent; the right side's
     alpha turns about -x (Table I's mirror-image ranges).  A forearm's or
     a leg's one angle, gamma in Table I, is the elbow's or the knee's
     flexion, about x.

     The pelvis is held by a stand (fixed to the world): the net commands
     joint angles, not balance, and a free-standing robot told to lean its
     torso 40 degrees or lift a thigh would fall.  The links do not collide
     with each other: Table I's ranges know nothing of self-collision.

     Each joint has a position servo: stiffness kp (N m/rad) and damping kv
     (N m s/rad) tuned per joint group, torque limits, geared-motor armature
     and friction.  The speed limits (joints.toml) are applied by the plant
     to the servo's set-point, as a servo's velocity limit does.
     docs/humanoid.md, "The simulated robot", explains the numbers. -->
<mujoco model="humanoid">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81" integrator="implicitfast"/>

  <visual>
    <global offwidth="1280" offheight="720" azimuth="120" elevation="-15"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.75 0.85 0.95" rgb2="0.25 0.3 0.4" width="256" height="256"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.82 0.82 0.8" rgb2="0.68 0.68 0.66" width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="6 6" reflectance="0.05"/>
    <material name="body" rgba="0.92 0.92 0.9 1"/>
    <material name="left" rgba="0.2 0.45 0.85 1"/>
    <material name="right" rgba="0.85 0.25 0.2 1"/>
    <material name="dark" rgba="0.12 0.12 0.14 1"/>
    <material name="metal" rgba="0.55 0.57 0.6 1" specular="0.6"/>
  </asset>

  <default>
    <geom contype="0" conaffinity="0" material="body"/>
    <joint type="hinge" damping="0.02" frictionloss="0.005" armature="0.005"/>
    <position inheritrange="1"/>
    <default class="head">
      <joint armature="0.004"/>
      <position kp="30" kv="0.8" forcerange="-2 2"/>
    </default>
    <default class="shoulder">
      <joint armature="0.006"/>
      <position kp="40" kv="1.0" forcerange="-3 3"/>
    </default>
    <default class="elbow">
      <joint armature="0.004"/>
      <position kp="25" kv="0.6" forcerange="-2 2"/>
    </default>
    <default class="torso">
      <joint armature="0.03" damping="0.1"/>
      <position kp="300" kv="8" forcerange="-15 15"/>
    </default>
    <default class="hip">
      <joint armature="0.012"/>
      <position kp="80" kv="2" forcerange="-6 6"/>
    </default>
    <default class="knee">
      <joint armature="0.008"/>
      <position kp="50" kv="1.2" forcerange="-5 5"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0.6 0.8 2" dir="-0.3 -0.4 -1" directional="true" diffuse="0.6 0.6 0.6" castshadow="true"/>
    <geom name="floor" type="plane" size="2 2 0.05" material="floor"/>
    <!-- the stand: a post behind the robot, an arm to the back of its pelvis -->
    <geom name="stand_base" type="cylinder" fromto="0 -0.32 0 0 -0.32 0.01" size="0.08" material="metal"/>
    <geom name="stand_post" type="capsule" fromto="0 -0.32 0 0 -0.32 0.33" size="0.012" material="metal"/>
    <geom name="stand_arm" type="capsule" fromto="0 -0.32 0.33 0 -0.035 0.33" size="0.01" material="metal"/>
    <camera name="front" pos="0.42 0.78 0.52" mode="targetbody" target="pelvis"/>
    <camera name="side" pos="1.2 0 0.4" mode="targetbody" target="pelvis"/>

    <body name="pelvis" pos="0 0 0.33">
      <geom name="pelvis" type="capsule" fromto="-0.055 0 0 0.055 0 0" size="0.03" mass="0.3"/>

      <body name="TR">
        <joint name="TR.gamma" class="torso" axis="0 0 1" range="-90 30"/>
        <joint name="TR.beta" class="torso" axis="0 1 0" range="-40 40"/>
        <joint name="TR.alpha" class="torso" axis="1 0 0" range="-30 30"/>
        <geom name="TR" type="box" pos="0 0 0.1" size="0.055 0.04 0.08" mass="1.05"/>
        <geom name="TR_chest" type="box" pos="0 0.041 0.12" size="0.03 0.002 0.03" material="dark" mass="0"/>
        <geom name="shoulders" type="capsule" fromto="-0.08 0 0.175 0.08 0 0.175" size="0.022" mass="0.05"/>

        <body name="HN" pos="0 0 0.2">
          <joint name="HN.gamma" class="head" axis="0 0 1" range="-60 30"/>
          <joint name="HN.beta" class="head" axis="0 1 0" range="-63 63"/>
          <joint name="HN.alpha" class="head" axis="1 0 0" range="-70 70"/>
          <geom name="neck" type="capsule" fromto="0 0 -0.02 0 0 0.025" size="0.016" material="dark" mass="0.06"/>
          <geom name="HN" type="sphere" pos="0 0 0.065" size="0.052" mass="0.54"/>
          <geom name="left_eye" type="sphere" pos="-0.02 0.046 0.072" size="0.009" material="left" mass="0"/>
          <geom name="right_eye" type="sphere" pos="0.02 0.046 0.072" size="0.009" material="right" mass="0"/>
          <geom name="mouth" type="box" pos="0 0.047 0.045" size="0.014 0.003 0.004" material="dark" mass="0"/>
        </body>

        <body name="LA" pos="-0.085 0 0.175">
          <joint name="LA.gamma" class="shoulder" axis="0 0 1" range="-40 170"/>
          <joint name="LA.beta" class="shoulder" axis="0 1 0" range="-40 170"/>
          <joint name="LA.alpha" class="shoulder" axis="1 0 0" range="-30 130"/>
          <geom name="LA_joint" type="sphere" size="0.027" material="left" mass="0.07"/>
          <geom name="LA" type="capsule" fromto="0 0 0 0 0 -0.105" size="0.021" material="left" mass="0.16"/>
          <body name="LF" pos="0 0 -0.105">
            <joint name="LF.gamma" class="elbow" axis="1 0 0" range="0 150"/>
            <geom name="LF" type="capsule" fromto="0 0 0 0 0 -0.09" size="0.018" mass="0.08"/>
            <geom name="LF_hand" type="sphere" pos="0 0 -0.108" size="0.022" material="left" mass="0.18"/>
          </body>
        </body>

        <body name="RA" pos="0.085 0 0.175">
          <joint name="RA.gamma" class="shoulder" axis="0 0 1" range="-40 170"/>
          <joint name="RA.beta" class="shoulder" axis="0 1 0" range="-170 40"/>
          <joint name="RA.alpha" class="shoulder" axis="-1 0 0" range="-130 30"/>
          <geom name="RA_joint" type="sphere" size="0.027" material="right" mass="0.07"/>
          <geom name="RA" type="capsule" fromto="0 0 0 0 0 -0.105" size="0.021" material="right" mass="0.16"/>
          <body name="RF" pos="0 0 -0.105">
            <joint name="RF.gamma" class="elbow" axis="1 0 0" range="0 150"/>
            <geom name="RF" type="capsule" fromto="0 0 0 0 0 -0.09" size="0.018" mass="0.08"/>
            <geom name="RF_hand" type="sphere" pos="0 0 -0.108" size="0.022" material="right" mass="0.18"/>
          </body>
        </body>
      </body>

      <body name="LT" pos="-0.05 0 0">
        <joint name="LT.gamma" class="hip" axis="0 0 1" range="-15 90"/>
        <joint name="LT.beta" class="hip" axis="0 1 0" range="-30 45"/>
        <joint name="LT.alpha" class="hip" axis="1 0 0" range="-50 45"/>
        <geom name="LT" type="capsule" fromto="0 0 0 0 0 -0.12" size="0.027" material="left" mass="0.39"/>
        <body name="LL" pos="0 0 -0.12">
          <joint name="LL.gamma" class="knee" axis="1 0 0" range="-145 0"/>
          <geom name="LL" type="capsule" fromto="0 0 0 0 0 -0.12" size="0.023" mass="0.29"/>
          <geom name="LL_foot" type="box" pos="0 0.02 -0.14" size="0.03 0.055 0.012" material="left" mass="0.16"/>
        </body>
      </body>

      <body name="RT" pos="0.05 0 0">
        <joint name="RT.gamma" class="hip" axis="0 0 1" range="-15 90"/>
        <joint name="RT.beta" class="hip" axis="0 1 0" range="-45 30"/>
        <joint name="RT.alpha" class="hip" axis="-1 0 0" range="-45 50"/>
        <geom name="RT" type="capsule" fromto="0 0 0 0 0 -0.12" size="0.027" material="right" mass="0.39"/>
        <body name="RL" pos="0 0 -0.12">
          <joint name="RL.gamma" class="knee" axis="1 0 0" range="-145 0"/>
          <geom name="RL" type="capsule" fromto="0 0 0 0 0 -0.12" size="0.023" mass="0.29"/>
          <geom name="RL_foot" type="box" pos="0 0.02 -0.14" size="0.03 0.055 0.012" material="right" mass="0.16"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="HN.alpha" joint="HN.alpha" class="head"/>
    <position name="HN.beta" joint="HN.beta" class="head"/>
    <position name="HN.gamma" joint="HN.gamma" class="head"/>
    <position name="LA.alpha" joint="LA.alpha" class="shoulder"/>
    <position name="LA.beta" joint="LA.beta" class="shoulder"/>
    <position name="LA.gamma" joint="LA.gamma" class="shoulder"/>
    <position name="RA.alpha" joint="RA.alpha" class="shoulder"/>
    <position name="RA.beta" joint="RA.beta" class="shoulder"/>
    <position name="RA.gamma" joint="RA.gamma" class="shoulder"/>
    <position name="LF.gamma" joint="LF.gamma" class="elbow"/>
    <position name="RF.gamma" joint="RF.gamma" class="elbow"/>
    <position name="TR.alpha" joint="TR.alpha" class="torso"/>
    <position name="TR.beta" joint="TR.beta" class="torso"/>
    <position name="TR.gamma" joint="TR.gamma" class="torso"/>
    <position name="LT.alpha" joint="LT.alpha" class="hip"/>
    <position name="LT.beta" joint="LT.beta" class="hip"/>
    <position name="LT.gamma" joint="LT.gamma" class="hip"/>
    <position name="RT.alpha" joint="RT.alpha" class="hip"/>
    <position name="RT.beta" joint="RT.beta" class="hip"/>
    <position name="RT.gamma" joint="RT.gamma" class="hip"/>
    <position name="LL.gamma" joint="LL.gamma" class="knee"/>
    <position name="RL.gamma" joint="RL.gamma" class="knee"/>
  </actuator>
</mujoco>
