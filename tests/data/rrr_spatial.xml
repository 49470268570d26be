<mujoco model="rrr_spatial">
  <!-- A 3-joint spatial arm (yaw, pitch, tilted roll) whose paper zone covers 84 % of its joint
       box: the case where the automatic zone choice switches (tests/zones/test_selection.py). -->
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="l1" pos="0 0 0.3">
      <joint name="j1" type="hinge" axis="0 0 1" range="-3 3"/>
      <inertial pos="0.05 0.02 0.1" mass="3" diaginertia="0.02 0.03 0.01"/>
      <body name="l2" pos="0 0.1 0.2">
        <joint name="j2" type="hinge" axis="0 1 0" range="-2 2"/>
        <inertial pos="0.2 0 0.03" mass="2" diaginertia="0.005 0.03 0.03"/>
        <body name="l3" pos="0.4 0 0">
          <joint name="j3" type="hinge" axis="1 0 0.3" range="-2.5 2.5"/>
          <inertial pos="0.1 0.05 0" mass="1" diaginertia="0.002 0.01 0.01"/>
          <site name="tool" pos="0.3 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
