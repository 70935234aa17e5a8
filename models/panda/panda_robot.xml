<!--
  Franka Emika Panda (FER) arm with the Franka Hand, written for ahqp from
  ../shared/reference/panda-parameters.md (see models/panda/README.md for every number's source).

  Kinematics: body frames are the Craig (modified) DH link frames of table 1 (Franka docs,
    "Denavit-Hartenberg parameters"); body pos/axisangle = RotX(alpha) TransX(a) TransZ(d), the joint
    rotates about the body z axis.
  Joint ranges: table 2 (Franka docs "Limits for Panda" = franka_ros joint_limits.yaml).
  Inertials: ONE source, franka_ros franka_description/robots/common/inertial.yaml, which holds the
    identified values of Gaz et al., "Dynamic Identification of the Franka Emika Panda Robot With
    Retrieval of Feasible Parameters Using Penalty-Based Optimization", IEEE RA-L 2019 (table 5);
    the hand's mass/COM/inertia from the same file (table 7, 0.73 kg). Fingers are fixed and massless.
  fullinertia order: Ixx Iyy Izz Ixy Ixz Iyz (about the COM, axes of the link frame).
  Armature/damping: simulation choices, explained in README.md.
  Collision: primitive capsules/boxes. Odd links use contype 2, even links and the hand contype 4,
    all with conaffinity 1: the robot never collides with itself (in particular adjacent links do not),
    and collides with world objects of the default contype 1 / conaffinity 1. The collision geoms are
    named BODY_cK (the K-th of the body) so that a scene can list its contact pairs by name.
  Loads with MuJoCo 2.2.2 (no implicitfast integrator, no gravcomp attribute).

  This file is the robot only, for scenes to <include> (no world objects, no keyframe: MuJoCo 2.2.2
  requires a keyframe to set every qpos of the final model, so a scene with free bodies defines its
  own). It sets compiler angle="radian" and timestep 0.001 for the whole model that includes it.
  panda.xml = this file + the "home" keyframe; load panda.xml for the robot alone.
-->
<mujoco model="panda">
  <compiler angle="radian"/>
  <option timestep="0.001" gravity="0 0 -9.81"/>

  <default>
    <default class="panda">
      <joint type="hinge" axis="0 0 1" limited="true" armature="0.1" damping="1.0"/>
      <motor gear="1" ctrllimited="true"/>
      <default class="odd">
        <geom contype="2" conaffinity="1" rgba="0.95 0.95 0.95 1"/>
      </default>
      <default class="even">
        <geom contype="4" conaffinity="1" rgba="0.85 0.85 0.88 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="link0" childclass="panda" pos="0 0 0">
      <inertial pos="-0.041018 -0.00014 0.049974" mass="0.629769"
                fullinertia="0.00315 0.00388 0.004285 8.2904e-07 0.00015 8.2299e-06"/>
      <geom name="link0_c1" class="even" type="cylinder" fromto="0 0 0 0 0 0.14" size="0.08"/>
      <geom name="link0_c2" class="even" type="box" pos="-0.09 0 0.05" size="0.06 0.07 0.05"/>

      <!-- j1: a=0, d=0.333, alpha=0 -->
      <body name="link1" pos="0 0 0.333">
        <inertial pos="0.003875 0.002081 -0.04762" mass="4.970684"
                  fullinertia="0.70337 0.70661 0.0091170 -0.00013900 0.0067720 0.019169"/>
        <joint name="joint1" range="-2.8973 2.8973"/>
        <geom name="link1_c1" class="odd" type="capsule" fromto="0 0 -0.18 0 0 -0.06" size="0.065"/>
        <geom name="link1_c2" class="odd" type="capsule" fromto="0 -0.06 0 0 0.06 0" size="0.06"/>

        <!-- j2: a=0, d=0, alpha=-pi/2 -->
        <body name="link2" axisangle="1 0 0 -1.5707963267948966">
          <inertial pos="-0.003141 -0.02872 0.003495" mass="0.646926"
                    fullinertia="0.0079620 2.8110e-02 2.5995e-02 -3.9250e-03 1.0254e-02 7.0400e-04"/>
          <joint name="joint2" range="-1.7628 1.7628"/>
          <geom name="link2_c1" class="even" type="capsule" fromto="0 0 -0.06 0 0 0.06" size="0.06"/>
          <geom name="link2_c2" class="even" type="capsule" fromto="0 -0.04 0 0 -0.19 0" size="0.06"/>

          <!-- j3: a=0, d=0.316, alpha=pi/2 -->
          <body name="link3" pos="0 -0.316 0" axisangle="1 0 0 1.5707963267948966">
            <inertial pos="2.7518e-02 3.9252e-02 -6.6502e-02" mass="3.228604"
                      fullinertia="3.7242e-02 3.6155e-02 1.0830e-02 -4.7610e-03 -1.1396e-02 -1.2805e-02"/>
            <joint name="joint3" range="-2.8973 2.8973"/>
            <geom name="link3_c1" class="odd" type="capsule" fromto="0 0 -0.13 0 0 -0.02" size="0.06"/>
            <geom name="link3_c2" class="odd" type="capsule" fromto="0.0825 0 -0.05 0.0825 0 0.05" size="0.055"/>

            <!-- j4: a=0.0825, d=0, alpha=pi/2 -->
            <body name="link4" pos="0.0825 0 0" axisangle="1 0 0 1.5707963267948966">
              <inertial pos="-5.317e-02 1.04419e-01 2.7454e-02" mass="3.587895"
                        fullinertia="2.5853e-02 1.9552e-02 2.8323e-02 7.7960e-03 -1.3320e-03 8.6410e-03"/>
              <joint name="joint4" range="-3.0718 -0.0698"/>
              <geom name="link4_c1" class="even" type="capsule" fromto="0 0.03 0 -0.0825 0.11 0" size="0.055"/>
              <geom name="link4_c2" class="even" type="capsule" fromto="-0.0825 0.11 -0.05 -0.0825 0.11 0.05"
                    size="0.055"/>

              <!-- j5: a=-0.0825, d=0.384, alpha=-pi/2 -->
              <body name="link5" pos="-0.0825 0.384 0" axisangle="1 0 0 -1.5707963267948966">
                <inertial pos="-1.1953e-02 4.1065e-02 -3.8437e-02" mass="1.225946"
                          fullinertia="3.5549e-02 2.9474e-02 8.6270e-03 -2.1170e-03 -4.0370e-03 2.2900e-04"/>
                <joint name="joint5" range="-2.8973 2.8973"/>
                <geom name="link5_c1" class="odd" type="capsule" fromto="0 0 -0.26 0 0 -0.16" size="0.06"/>
                <geom name="link5_c2" class="odd" type="capsule" fromto="0 0.08 -0.13 0 0.08 -0.02" size="0.04"/>
                <geom name="link5_c3" class="odd" type="capsule" fromto="0 0 -0.05 0 0 0.0" size="0.055"/>

                <!-- j6: a=0, d=0, alpha=pi/2 -->
                <body name="link6" axisangle="1 0 0 1.5707963267948966">
                  <inertial pos="6.0149e-02 -1.4117e-02 -1.0517e-02" mass="1.666555"
                            fullinertia="1.9640e-03 4.3540e-03 5.4330e-03 1.0900e-04 -1.1580e-03 3.4100e-04"/>
                  <joint name="joint6" range="-0.0175 3.7525"/>
                  <geom name="link6_c1" class="even" type="capsule" fromto="0 0 -0.04 0 0 0.02" size="0.05"/>
                  <geom name="link6_c2" class="even" type="capsule" fromto="0.02 0 0 0.088 0 0" size="0.05"/>

                  <!-- j7: a=0.088, d=0, alpha=pi/2 -->
                  <body name="link7" pos="0.088 0 0" axisangle="1 0 0 1.5707963267948966">
                    <inertial pos="1.0517e-02 -4.252e-03 6.1597e-02" mass="0.735522"
                              fullinertia="1.2516e-02 1.0027e-02 4.8150e-03 -4.2800e-04 -1.1960e-03 -7.4100e-04"/>
                    <joint name="joint7" range="-2.8973 2.8973"/>
                    <geom name="link7_c1" class="odd" type="capsule" fromto="0 0 -0.02 0 0 0.08" size="0.05"/>
                    <!-- flange = link8 frame: d=0.107 along the link7 z axis, no rotation -->
                    <site name="flange" pos="0 0 0.107" size="0.01" rgba="1 0 0 1"/>

                    <!-- Franka Hand: flange rotated -pi/4 about z; franka_ros inertial.yaml -->
                    <body name="hand" pos="0 0 0.107" axisangle="0 0 1 -0.7853981633974483">
                      <inertial pos="-0.01 0 0.03" mass="0.73" diaginertia="0.001 0.0025 0.0017"/>
                      <geom name="hand_c1" class="even" type="box" pos="0 0 0.03" size="0.03 0.1 0.03"/>
                      <geom name="hand_c2" class="even" type="box" pos="0 0.02 0.0805" size="0.01 0.01 0.022"/>
                      <geom name="hand_c3" class="even" type="box" pos="0 -0.02 0.0805" size="0.01 0.01 0.022"/>
                      <!-- tool centre point: hand + (0, 0, 0.1034), no rotation -->
                      <site name="tcp" pos="0 0 0.1034" size="0.01" rgba="0 1 0 1"/>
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

  <actuator>
    <motor class="panda" name="actuator1" joint="joint1" ctrlrange="-87 87"/>
    <motor class="panda" name="actuator2" joint="joint2" ctrlrange="-87 87"/>
    <motor class="panda" name="actuator3" joint="joint3" ctrlrange="-87 87"/>
    <motor class="panda" name="actuator4" joint="joint4" ctrlrange="-87 87"/>
    <motor class="panda" name="actuator5" joint="joint5" ctrlrange="-12 12"/>
    <motor class="panda" name="actuator6" joint="joint6" ctrlrange="-12 12"/>
    <motor class="panda" name="actuator7" joint="joint7" ctrlrange="-12 12"/>
  </actuator>

</mujoco>
