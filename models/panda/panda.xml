<!--
  Franka Emika Panda (FER) with the Franka Hand: the robot of panda_robot.xml (kinematics from the
  modified-DH table, franka_ros / Gaz et al. 2019 inertials, joint ranges, hand, flange and tcp sites,
  collision capsules, torque motors; sources in its header and in README.md) plus the "home" keyframe.
  Scenes that add bodies with joints include panda_robot.xml instead and give their own keyframe.
-->
<mujoco model="panda">
  <include file="panda_robot.xml"/>

  <keyframe>
    <!-- ready pose of franka_ros start_pose.yaml / libfranka examples -->
    <key name="home" qpos="0 -0.7853981633974483 0 -2.356194490192345 0 1.5707963267948966 0.7853981633974483"/>
  </keyframe>
</mujoco>
