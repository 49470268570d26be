<mujoco model="passive3">
  <!-- rpr3's links with MuJoCo's joint-level passive terms on every joint: armature (rotor
       inertia seen through a gear), viscous damping, a linear spring about springref and dry
       friction (frictionloss). The tests compare zonetraj's dynamics with mj_fullM/mj_inverse on
       it, and replay laws on it.

       Friction loss is a soft constraint in MuJoCo: its force is F·clamp((q̈ + b q̇)/(R F), −1, 1).
       The default solreffriction (0.02 s, so b ≈ 105 /s) turns the force round about 1/b ≈ 9.5 ms
       before a joint stops or reverses; here solreffriction gives b = 1e6 /s directly and
       solimpfriction a near-hard impedance (R ≈ 1e-4 of the joint's inverse inertia), so
       MuJoCo's friction is zonetraj's Coulomb term F·sgn(q̇ + q̈/b) with its b = 1e6 /s
       (F·sgn(q̇) unless the joint stops within a microsecond). MuJoCo recommends timeconst ≥
       2 timesteps, which this violates: in a forward simulation a joint that sticks chatters
       (about ±3 mm/s here), so track replays on this arm are judged at rest more loosely. -->
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 -9.81" integrator="implicitfast" timestep="0.001"/>
  <default>
    <geom contype="0" conaffinity="0" density="0"/>
    <joint solreffriction="-1 -1000000" solimpfriction="0.9999 0.9999 0.001 0.5 2"/>
  </default>
  <worldbody>
    <body name="link1">
      <joint name="q1" type="hinge" axis="0 0 1" range="0 6.283185307179586"
             armature="0.05" damping="0.8" stiffness="0.5" springref="3.14159" frictionloss="0.4"/>
      <inertial pos="0 0 0.5" mass="3.0" diaginertia="0.25015 0.25015 0.00030000000000000003"/>
      <geom type="cylinder" fromto="0 0 0 0 0 1.0" size="0.01"/>
      <body name="link2" pos="0 0 1.0">
        <joint name="q2" type="slide" axis="1 0 0" range="-0.5 0.5"
               armature="0.2" damping="2.0" stiffness="10" springref="0" frictionloss="1.0"/>
        <inertial pos="0 0 0" mass="3.0" diaginertia="1e-09 0.25 0.25"/>
        <geom type="capsule" fromto="-0.5 0 0 0.5 0 0" size="0.01"/>
        <body name="link3" pos="0.5 0 0">
          <joint name="q3" type="hinge" axis="0 -1 0" range="-2.356194490192345 2.356194490192345"
                 armature="0.02" damping="0.3" stiffness="1.5" springref="0.3" frictionloss="0.2"/>
          <inertial pos="0.5 0 0" mass="1.0" diaginertia="1e-09 1e-09 1e-09"/>
          <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.005"/>
          <site name="tool" pos="0.5 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="tau1" joint="q1" forcerange="-20.0 20.0"/>
    <motor name="tau2" joint="q2" forcerange="-50.0 50.0"/>
    <motor name="tau3" joint="q3" forcerange="-15.0 15.0"/>
  </actuator>
</mujoco>
