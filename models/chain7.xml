<mujoco model="chain7">
  <!-- A generic 7-joint revolute arm with Panda-like proportions (alternating z / y axes, link
       offsets, full inertias): the 7-DOF stand-in for benchmarks and scaling tests. -->
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 -9.81" integrator="implicitfast" timestep="0.001"/>
  <default>
    <geom contype="0" conaffinity="0" density="0"/>
    <joint range="-2.8 2.8"/>
  </default>
  <worldbody>
    <body name="l1" pos="0 0 0.333">
      <joint name="j1" axis="0 0 1"/>
      <inertial pos="0 -0.03 -0.07" mass="4.0" fullinertia="0.07 0.07 0.01 0 0 0.005"/>
      <body name="l2" euler="-1.5708 0 0">
        <joint name="j2" axis="0 0 1" range="-1.7 1.7"/>
        <inertial pos="0 -0.07 0.03" mass="3.0" fullinertia="0.03 0.005 0.03 0 0 -0.004"/>
        <body name="l3" pos="0 -0.316 0" euler="1.5708 0 0">
          <joint name="j3" axis="0 0 1"/>
          <inertial pos="0.04 0.02 -0.07" mass="3.0" fullinertia="0.02 0.02 0.012 -0.002 -0.002 -0.002"/>
          <body name="l4" pos="0.0825 0 0" euler="1.5708 0 0">
            <joint name="j4" axis="0 0 1" range="-3.0 -0.07"/>
            <inertial pos="-0.05 0.1 0.03" mass="2.5" fullinertia="0.02 0.015 0.02 0.004 -0.001 0.002"/>
            <body name="l5" pos="-0.0825 0.384 0" euler="-1.5708 0 0">
              <joint name="j5" axis="0 0 1"/>
              <inertial pos="0 0.04 -0.1" mass="2.0" fullinertia="0.03 0.027 0.006 -0.001 0 -0.002"/>
              <body name="l6" euler="1.5708 0 0">
                <joint name="j6" axis="0 0 1" range="-0.01 3.7"/>
                <inertial pos="0.05 -0.01 0.01" mass="1.5" fullinertia="0.002 0.004 0.005 0 -0.001 0"/>
                <body name="l7" pos="0.088 0 0" euler="1.5708 0 0">
                  <joint name="j7" axis="0 0 1"/>
                  <inertial pos="0 0 0.08" mass="0.7" fullinertia="0.001 0.001 0.001 0 0 0"/>
                  <site name="tool" pos="0 0 0.107"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="j1" forcerange="-87 87"/>
    <motor joint="j2" forcerange="-87 87"/>
    <motor joint="j3" forcerange="-87 87"/>
    <motor joint="j4" forcerange="-87 87"/>
    <motor joint="j5" forcerange="-12 12"/>
    <motor joint="j6" forcerange="-12 12"/>
    <motor joint="j7" forcerange="-12 12"/>
  </actuator>
</mujoco>
