<mujoco model="planar2r">
  <!-- Planar 2R arm in the vertical x-z plane: the textbook closed form is checked against it
       (tests/model/test_dynamics.py). Rods along x; q > 0 raises the arm. -->
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 -9.81" integrator="implicitfast" timestep="0.001"/>
  <default>
    <geom contype="0" conaffinity="0" density="0"/>
  </default>
  <worldbody>
    <body name="upper" pos="0 0 0.5">
      <joint name="shoulder" type="hinge" axis="0 -1 0" range="-3.14159 3.14159"/>
      <inertial pos="0.4 0 0" mass="2.0" diaginertia="1e-6 0.10666666666666667 0.10666666666666667"/>
      <geom type="capsule" fromto="0 0 0 0.8 0 0" size="0.02"/>
      <body name="fore" pos="0.8 0 0">
        <joint name="elbow" type="hinge" axis="0 -1 0" range="-2.8 2.8"/>
        <inertial pos="0.3 0 0" mass="1.2" diaginertia="1e-6 0.036 0.036"/>
        <geom type="capsule" fromto="0 0 0 0.6 0 0" size="0.015"/>
        <site name="tool" pos="0.6 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="tau_shoulder" joint="shoulder" forcerange="-60 60"/>
    <motor name="tau_elbow" joint="elbow" forcerange="-25 25"/>
  </actuator>
</mujoco>
