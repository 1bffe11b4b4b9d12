<!-- Rear-wheel-drive electric wheelchair of Paryanto, Pratama and Saputra; every number is
     derived in README.md. The chair alone: scene.xml adds the floor. -->
<mujoco model="wheelchair">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>

  <default>
    <default class="wheelchair">
      <geom contype="0" conaffinity="0" group="2" rgba="0.25 0.27 0.3 1"/>
      <default class="collision">
        <geom contype="1" conaffinity="0" group="3" condim="3" friction="0.05 0.005 0.0001"
          rgba="0.1 0.1 0.1 1"/>
        <default class="tyre">
          <geom type="cylinder" size="0.15 0.01" zaxis="0 1 0" rgba="0.08 0.08 0.08 1"/>
        </default>
        <default class="caster_tyre">
          <geom type="ellipsoid" size="0.075 0.015 0.075" mass="0.4" rgba="0.15 0.15 0.15 1"/>
        </default>
        <default class="anti_tip">
          <!-- Anti-tip rollers: priority over the floor, low friction, so they roll along. -->
          <geom type="sphere" size="0.03" mass="0.1" priority="2" friction="0.05 0.005 0.0001"/>
        </default>
      </default>
      <default class="drive">
        <!-- frictionloss: bearing plus rolling resistance, set by model.py from the load -->
        <joint type="hinge" axis="0 1 0" frictionloss="0.2" damping="0.01"/>
      </default>
      <default class="swivel">
        <joint type="hinge" axis="0 0 1" damping="0.02" frictionloss="0.05"/>
      </default>
      <default class="caster_roll">
        <joint type="hinge" axis="0 1 0" damping="0.001" frictionloss="0.02"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- Body origin at the drive axle centre, 0.15 m above the ground; base_link below it. -->
    <body name="chassis" pos="0 0 0.15" childclass="wheelchair">
      <freejoint name="root"/>
      <site name="base_link" pos="0 0 -0.15" size="0.01"/>
      <geom name="frame" type="box" pos="0.15 0 0.3" size="0.25 0.22 0.04" mass="39.2"/>
      <geom name="backrest" type="box" pos="-0.12 0 0.6" size="0.03 0.2 0.25" mass="0"
        rgba="0.15 0.15 0.2 1"/>
      <geom name="battery" type="box" pos="0 0 0.06" size="0.15 0.12 0.08" mass="12"
        rgba="0.2 0.35 0.2 1"/>
      <geom name="anti_tip_left" class="anti_tip" pos="-0.4 0.18 -0.05"/>
      <geom name="anti_tip_right" class="anti_tip" pos="-0.4 -0.18 -0.05"/>
      <body name="occupant" pos="0.1 0 0.45">
        <inertial pos="0 0 0" mass="80" diaginertia="4.8 4.4 1.6"/>
        <geom name="occupant" type="capsule" size="0.16 0.2" rgba="0.6 0.45 0.35 0.6"
          mass="0"/>
      </body>
      <body name="left_wheel" pos="0 0.275 0">
        <joint name="left_wheel" class="drive"/>
        <geom name="left_hub" type="cylinder" size="0.08 0.04" zaxis="0 1 0" mass="2.9"/>
        <geom name="left_tyre" class="tyre" mass="1.5"/>
        <site name="left_tyre_load" type="sphere" size="0.2" group="5"/>
      </body>
      <body name="right_wheel" pos="0 -0.275 0">
        <joint name="right_wheel" class="drive"/>
        <geom name="right_hub" type="cylinder" size="0.08 0.04" zaxis="0 1 0" mass="2.9"/>
        <geom name="right_tyre" class="tyre" mass="1.5"/>
        <site name="right_tyre_load" type="sphere" size="0.2" group="5"/>
      </body>
      <!-- Swivel axes 0.45 m ahead of the axle; the caster axle trails 0.05 m behind. -->
      <body name="left_fork" pos="0.45 0.22 -0.075">
        <joint name="left_swivel" class="swivel"/>
        <geom name="left_fork" type="box" pos="-0.025 0 0.05" size="0.035 0.03 0.05" mass="0.5"/>
        <body name="left_caster" pos="-0.05 0 0">
          <joint name="left_caster" class="caster_roll"/>
          <geom name="left_caster" class="caster_tyre"/>
        </body>
      </body>
      <body name="right_fork" pos="0.45 -0.22 -0.075">
        <joint name="right_swivel" class="swivel"/>
        <geom name="right_fork" type="box" pos="-0.025 0 0.05" size="0.035 0.03 0.05"
          mass="0.5"/>
        <body name="right_caster" pos="-0.05 0 0">
          <joint name="right_caster" class="caster_roll"/>
          <geom name="right_caster" class="caster_tyre"/>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="chassis" body2="left_wheel"/>
    <exclude body1="chassis" body2="right_wheel"/>
  </contact>

  <equality>
    <!-- Electromagnetic parking brakes: joint locks, switched by the twin. -->
    <joint name="left_brake" joint1="left_wheel" active="false" solref="0.005 1"/>
    <joint name="right_brake" joint1="right_wheel" active="false" solref="0.005 1"/>
  </equality>

  <actuator>
    <!-- Hub motors: K = 24 V / 14.66 rad/s, R from 13.51 N m (150 W) at 11.1 rad/s (README). The
         on-board controller: speed gain 20 N m s/rad, setpoint slew 6.67 rad/s^2 (1 m/s^2),
         drive voltage clamped to the 24 V battery, torque limited to 30 N m. -->
    <dcmotor name="left_motor" joint="left_wheel" motorconst="1.6370" resistance="0.7061"
      input="vel ff" controller="0 0 20 6.67 0 24" saturation="30"/>
    <dcmotor name="right_motor" joint="right_wheel" motorconst="1.6370" resistance="0.7061"
      input="vel ff" controller="0 0 20 6.67 0 24" saturation="30"/>
  </actuator>

  <sensor>
    <!-- Normal load on each drive tyre, for the encoders' tyre-compression error. -->
    <touch name="left_tyre_load" site="left_tyre_load"/>
    <touch name="right_tyre_load" site="right_tyre_load"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0 0 0.15 1 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
