<mujoco model="arm7r">
  <!-- A generic 7-joint revolute arm (alternating vertical/horizontal axes, about 1 m reach, 12 kg),
       for benchmarks of how zonetraj's planner and zone analysis grow with the number of joints. -->
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 -9.81" integrator="implicitfast" timestep="0.001"/>
  <default>
    <geom contype="0" conaffinity="0" density="0"/>
  </default>
  <worldbody>
    <body name="link1" pos="0 0 0.1">
      <joint name="j1" type="hinge" axis="0 0 1" range="-2.9 2.9"/>
      <inertial pos="0 0 0.15" mass="3.0" diaginertia="0.03 0.03 0.008"/>
      <body name="link2" pos="0 0 0.3">
        <joint name="j2" type="hinge" axis="0 1 0" range="-1.8 1.8"/>
        <inertial pos="0 0 0.15" mass="2.5" diaginertia="0.025 0.025 0.006"/>
        <body name="link3" pos="0 0 0.3">
          <joint name="j3" type="hinge" axis="0 0 1" range="-2.9 2.9"/>
          <inertial pos="0.02 0 0.1" mass="2.0" diaginertia="0.015 0.015 0.004"/>
          <body name="link4" pos="0.05 0 0.2">
            <joint name="j4" type="hinge" axis="0 -1 0" range="-3.0 0.1"/>
            <inertial pos="-0.02 0 0.1" mass="1.8" diaginertia="0.012 0.012 0.003"/>
            <body name="link5" pos="-0.05 0 0.2">
              <joint name="j5" type="hinge" axis="0 0 1" range="-2.9 2.9"/>
              <inertial pos="0 0.01 0.08" mass="1.2" diaginertia="0.006 0.006 0.002"/>
              <body name="link6" pos="0 0 0.16">
                <joint name="j6" type="hinge" axis="0 1 0" range="-0.1 3.7"/>
                <inertial pos="0.04 0 0" mass="0.9" diaginertia="0.003 0.003 0.002"/>
                <body name="link7" pos="0.08 0 0">
                  <joint name="j7" type="hinge" axis="1 0 0" range="-2.9 2.9"/>
                  <inertial pos="0.05 0 0" mass="0.6" diaginertia="0.001 0.001 0.001"/>
                  <site name="tool" pos="0.1 0 0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="a1" joint="j1" forcerange="-87 87"/>
    <motor name="a2" joint="j2" forcerange="-87 87"/>
    <motor name="a3" joint="j3" forcerange="-87 87"/>
    <motor name="a4" joint="j4" forcerange="-87 87"/>
    <motor name="a5" joint="j5" forcerange="-12 12"/>
    <motor name="a6" joint="j6" forcerange="-12 12"/>
    <motor name="a7" joint="j7" forcerange="-12 12"/>
  </actuator>
</mujoco>
