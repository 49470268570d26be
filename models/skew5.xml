<mujoco model="skew5">
  <!-- A deliberately awkward serial arm that exercises the general transform code: rotated body
       frames, joint axes off the coordinate axes, joint anchors offset from the body origin, a
       slide joint, two joints in one body, a nonzero joint reference, full inertia tensors with
       a rotated principal frame, and a welded tool body without joints. -->
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 -9.81" integrator="implicitfast" timestep="0.001"/>
  <default>
    <geom contype="0" conaffinity="0" density="0"/>
  </default>
  <worldbody>
    <body name="base" pos="0.1 -0.05 0.3" euler="0.1 0.2 0.3">
      <joint name="j1" type="hinge" axis="0.2 0.3 0.93" range="-3 3"/>
      <inertial pos="0.02 0.01 0.15" mass="2.5" fullinertia="0.05 0.04 0.03 0.002 -0.001 0.003"/>
      <body name="shoulder" pos="0.05 0.02 0.3" quat="0.9 0.1 -0.3 0.2">
        <joint name="j2" type="hinge" pos="0.05 0 0.02" axis="1 0.4 -0.2" range="-2 2.5" ref="0.3"/>
        <inertial pos="0.2 0.03 -0.01" quat="0.8 0.2 0.1 -0.3" mass="1.8" diaginertia="0.03 0.025 0.01"/>
        <body name="carriage" pos="0.4 0 0.05" euler="0 0.5 -0.4">
          <joint name="j3" type="slide" axis="0.6 0.8 0" range="-0.2 0.3"/>
          <joint name="j4" type="hinge" pos="0.1 0.05 0" axis="0 0.7 0.7" range="-2.5 2.5"/>
          <inertial pos="0.1 -0.02 0.04" mass="1.1" fullinertia="0.012 0.01 0.008 0.001 0.0005 -0.0008"/>
          <body name="wrist" pos="0.25 0.05 -0.03" euler="0.7 0 0.2">
            <joint name="j5" type="hinge" pos="0 0.02 0.01" axis="0.3 -0.5 0.8" range="-3 3"/>
            <inertial pos="0.05 0.01 0.02" mass="0.6" diaginertia="0.004 0.003 0.002"/>
            <body name="tool" pos="0.12 0 0" euler="0.3 0.3 0">
              <inertial pos="0.03 0 0.01" mass="0.4" diaginertia="0.001 0.0008 0.0006"/>
              <site name="tool" pos="0.06 0 0"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="a1" joint="j1" forcerange="-40 40"/>
    <motor name="a2" joint="j2" forcerange="-30 30"/>
    <motor name="a3" joint="j3" forcerange="-100 100"/>
    <motor name="a4" joint="j4" forcerange="-10 10"/>
    <motor name="a5" joint="j5" ctrlrange="-1 1" gear="5"/>
  </actuator>
</mujoco>
