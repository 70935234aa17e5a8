<!--
  Panda standing on a table. The robot base (link0) is the world origin W and stands on the table
  top (z = 0). Objects here use the default contype/conaffinity 1, so the arm
  (contype 2/4, conaffinity 1; see models/panda/panda.xml) collides with them, not with itself.
  It includes the robot without a keyframe (panda_robot.xml) and gives its own; MuJoCo's loader
  reads it directly.
-->
<mujoco model="panda_table">
  <include file="../panda/panda_robot.xml"/>

  <worldbody>
    <light name="top" pos="0.5 0 2.0" dir="0 0 -1" directional="true"/>
    <!-- The table top, z = 0 (the robot base plane), drawn 1.2 x 0.9 m. For collisions it is a
         plane (a half-space): plane-capsule tests are cheap, whereas a box top cost about 5 us per
         step of box-capsule tests against the arm's geoms. Nothing falls off its edge. -->
    <geom name="table" type="plane" pos="0.35 0 0" size="0.6 0.45 0.02" rgba="0.55 0.42 0.3 1"
          friction="0.5 0.005 0.0001"/>
  </worldbody>

  <keyframe>
    <!-- the ready pose (franka_ros start_pose.yaml) -->
    <key name="ready" qpos="0 -0.7853981633974483 0 -2.356194490192345 0 1.5707963267948966 0.7853981633974483"/>
  </keyframe>
</mujoco>
