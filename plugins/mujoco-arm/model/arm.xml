<!-- inklearn's writing arm: a 6-DoF arm with UR5e-like dimensions holding a compliant brush.
     Written for this project (docs/robot.md). Units: m, kg, s, rad. Zero configuration: the arm
     points straight up. Link offsets (UR5e data sheet, DH form): d1 = 0.1625, a2 = 0.425,
     a3 = 0.3922, d4 = 0.1333 (= 0.138 - 0.131 + 0.1263 lateral), d5 = 0.0997, d6 = 0.0996.
     The plugin needs these names: joints j1..j6 (arm), joint "brush" (the spring slide), sites
     "brush_base" (the uncompressed tip on the holder) and "tip" (the bristle tip), geoms
     "brush_tip" and "paper" (one explicit contact pair), motors m1..m6, and the custom numeric
     "velocity_limits" (six values, rad/s; MJCF has no joint velocity limit). -->
<mujoco model="inklearn-arm">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="Euler" gravity="0 0 -9.81"/>
  <size nconmax="8" njmax="32"/>
  <custom>
    <!-- UR5e: 180 deg/s on every joint -->
    <numeric name="velocity_limits" data="3.1416 3.1416 3.1416 3.1416 3.1416 3.1416"/>
  </custom>
  <default>
    <!-- Nothing collides except the explicit pair below (contact parameters of two geoms are mixed). -->
    <geom contype="0" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
    <joint armature="0.05" damping="0.5" limited="true"/>
  </default>
  <worldbody>
    <geom name="table" type="box" pos="0.3 0 -0.02" size="0.7 0.7 0.02" rgba="0.55 0.45 0.35 1"/>
    <!-- The paper (on a 1 cm pad): its top face is the plane z = 0. -->
    <geom name="paper" type="box" pos="0.45 0 -0.005" size="0.3 0.3 0.005" rgba="1 1 1 1"/>
    <body name="base" pos="0 0 0">
      <geom type="cylinder" size="0.075 0.04" pos="0 0 0.04" mass="4.0"/>
      <body name="shoulder" pos="0 0 0.1625">
        <joint name="j1" axis="0 0 1" range="-6.2832 6.2832"/>
        <geom type="cylinder" size="0.06 0.07" mass="3.761"/>
        <body name="upper_arm" pos="0 0.138 0">
          <joint name="j2" axis="0 1 0" range="-6.2832 6.2832"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.425" size="0.054" mass="8.058"/>
          <body name="forearm" pos="0 -0.131 0.425">
            <joint name="j3" axis="0 1 0" range="-3.1416 3.1416"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.3922" size="0.04" mass="2.846"/>
            <body name="wrist1" pos="0 0 0.3922">
              <joint name="j4" axis="0 1 0" range="-6.2832 6.2832"/>
              <geom type="cylinder" size="0.04 0.05" pos="0 0.06 0" quat="0.7071 0.7071 0 0" mass="1.37"/>
              <body name="wrist2" pos="0 0.1263 0">
                <joint name="j5" axis="0 0 1" range="-6.2832 6.2832"/>
                <geom type="cylinder" size="0.04 0.05" pos="0 0 0.05" mass="1.3"/>
                <body name="wrist3" pos="0 0 0.0997">
                  <joint name="j6" axis="0 1 0" range="-6.2832 6.2832"/>
                  <geom type="cylinder" size="0.0375 0.02" pos="0 0.08 0" quat="0.7071 0.7071 0 0" mass="0.365"/>
                  <!-- The brush holder: its z axis is the flange normal (wrist3's +y). -->
                  <body name="holder" pos="0 0.0996 0" quat="0.7071 -0.7071 0 0">
                    <geom type="cylinder" size="0.006 0.06" pos="0 0 0.06" mass="0.05"/>
                    <site name="brush_base" pos="0 0 0.132" size="0.001"/>
                    <body name="bristles" pos="0 0 0.12">
                      <!-- Compression moves the bristles up the holder (negative joint values). -->
                      <joint name="brush" type="slide" axis="0 0 1" range="-0.010 0.0005" stiffness="150"
                             damping="1.5" armature="0" springref="0"/>
                      <geom name="brush_tip" type="sphere" size="0.002" pos="0 0 0.01" mass="0.01" rgba="0.1 0.1 0.1 1"/>
                      <site name="tip" pos="0 0 0.012" size="0.001"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <contact>
    <!-- Frictionless (condim 1): Coulomb friction on the light tip chatters. -->
    <pair geom1="brush_tip" geom2="paper" condim="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
  </contact>
  <actuator>
    <motor name="m1" joint="j1" ctrlrange="-150 150"/>
    <motor name="m2" joint="j2" ctrlrange="-150 150"/>
    <motor name="m3" joint="j3" ctrlrange="-150 150"/>
    <motor name="m4" joint="j4" ctrlrange="-28 28"/>
    <motor name="m5" joint="j5" ctrlrange="-28 28"/>
    <motor name="m6" joint="j6" ctrlrange="-28 28"/>
  </actuator>
</mujoco>
