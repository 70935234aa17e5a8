<!--
  Panda standing on a table. The robot base (link0) is the world origin W and stands on the table
  top (z = 0); the floor is at z = -0.75 m. Objects here use the default contype/conaffinity 1, so the arm
  (contype 2/4, conaffinity 1; see models/panda/panda.xml) collides with them, not with itself.
  The plant composes <include> itself (see docs/simulation.md: the robot file's keyframe has the
  robot's nq and is dropped), so this file is for ahqp::sim::MujocoPlant, not for MuJoCo's loader.
-->
<mujoco model="panda_table">
  <include file="../panda/panda.xml"/>

  <worldbody>
    <light name="top" pos="0.5 0 2.0" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" pos="0 0 -0.75" size="3 3 0.1" rgba="0.6 0.6 0.6 1"/>
    <!-- table top 1.2 x 0.9 x 0.04 m, upper surface at z = 0 (the robot base plane) -->
    <geom name="table" type="box" pos="0.35 0 -0.02" size="0.6 0.45 0.02" rgba="0.55 0.42 0.3 1"
          friction="0.5 0.005 0.0001"/>
  </worldbody>

  <keyframe>
    <!-- the ready pose (franka_ros start_pose.yaml) -->
    <key name="ready" qpos="0 -0.7853981633974483 0 -2.356194490192345 0 1.5707963267948966 0.7853981633974483"/>
  </keyframe>
</mujoco>
