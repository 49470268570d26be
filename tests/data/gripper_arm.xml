<mujoco model="gripper_arm">
  <!-- A 3-joint arm with a two-finger gripper written in the style of MuJoCo Menagerie's arms:
       default classes, position actuators, the fingers coupled by an equality and driven through a
       fixed tendon (tests/model/test_gripper_locking.py locks them). -->
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="arm">
      <joint armature="0.1" damping="1" axis="0 0 1" range="-2.8 2.8"/>
      <general dyntype="none" biastype="affine" ctrlrange="-2.8 2.8" forcerange="-80 80"/>
      <default class="finger"><joint axis="0 1 0" type="slide" range="0 0.04"/></default>
    </default>
  </default>
  <worldbody>
    <body name="base" childclass="arm">
      <inertial mass="0.6" pos="0 0 0.05" diaginertia="0.003 0.004 0.004"/>
      <body name="link1" pos="0 0 0.3">
        <inertial mass="4" pos="0 0 -0.05" diaginertia="0.07 0.07 0.01"/>
        <joint name="joint1"/>
        <body name="link2" quat="1 -1 0 0">
          <inertial mass="2" pos="0 -0.1 0" diaginertia="0.03 0.01 0.03"/>
          <joint name="joint2"/>
          <body name="link3" pos="0 -0.3 0" quat="1 1 0 0">
            <inertial mass="1.5" pos="0.05 0 0.05" diaginertia="0.01 0.01 0.005"/>
            <joint name="joint3"/>
            <body name="hand" pos="0 0 0.1">
              <inertial mass="0.7" pos="0 0 0.03" diaginertia="0.001 0.0025 0.0017"/>
              <body name="left_finger" pos="0 0 0.06">
                <inertial mass="0.015" pos="0 0 0" diaginertia="2e-6 2e-6 7e-7"/>
                <joint name="finger_joint1" class="finger"/>
              </body>
              <body name="right_finger" pos="0 0 0.06" quat="0 0 0 1">
                <inertial mass="0.015" pos="0 0 0" diaginertia="2e-6 2e-6 7e-7"/>
                <joint name="finger_joint2" class="finger"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="split"><joint joint="finger_joint1" coef="0.5"/><joint joint="finger_joint2" coef="0.5"/></fixed>
  </tendon>
  <equality><joint joint1="finger_joint1" joint2="finger_joint2"/></equality>
  <actuator>
    <general class="arm" name="actuator1" joint="joint1" gainprm="4500" biasprm="0 -4500 -450"/>
    <general class="arm" name="actuator2" joint="joint2" gainprm="4500" biasprm="0 -4500 -450"/>
    <general class="arm" name="actuator3" joint="joint3" gainprm="3500" biasprm="0 -3500 -350" forcerange="-12 12"/>
    <general class="arm" name="actuator8" tendon="split" forcerange="-100 100" ctrlrange="0 255" gainprm="0.0157 0 0" biasprm="0 -100 -10"/>
  </actuator>
</mujoco>
