<!--
  Box filling (issue 5, paper Experiment 3): the Panda on the table, an open container in front of
  it and three boxes. Frame W = robot base, z up; the table top is z = 0.
  Container: inner 0.30 m (x, its long axis, pointing away from the robot) x 0.12 m (y), walls
  0.01 m thick rising 0.08 m above its 0.005 m floor; inner x from 0.40 to 0.70 m (far wall inner
  face at x = 0.70), inner y from -0.06 to 0.06 m.
  Boxes item1..3: 0.06 (x) x 0.08 (y) x 0.05 (z) m, 0.2 kg (solid-box inertia m (b² + c²) / 12),
  friction 0.5 with the table and container, free joints.
  Keyframe "start": item1 inside the container 0.07 m from the far wall, item2 2 mm below the
  fingertips at the ready pose (to be attached to the hand), item3 at its pick pose beside the
  container. The weld equalities hand-itemK are off; MujocoPlant::attach() switches one on.
  The hand does not collide with the boxes (contact excludes): a held box is kept by its weld,
  not by finger contacts (the fingers are fixed in models/panda/panda.xml).
  Contact pairs: listed (collision="predefined", the <contact> section), the same set that
  MuJoCo's broad phase and default filter would give, so that the broad phase is skipped: about
  3 of the 8 us that the collision stage takes at the start keyframe. A geom added to this scene
  needs its pairs listed (SceneFiles.BoxFillingPairsAreTheDefaultFilterSet names the missing ones).
  Sparse constraint Jacobian: with the three free boxes nv = 25, and a contact row touches the
  6 dofs of one or two boxes (or the arm's 7 for a held box), so MuJoCo's sparse Newton solver
  builds and factors J'DJ faster than the dense one (which MuJoCo picks for nv < 60). The same
  equations, solved to the same tolerance: the box-filling figures agree to rounding
  (docs/scenarios.md, "Determinism and speed").
-->
<mujoco model="panda_box_filling">
  <include file="../panda/panda_robot.xml"/>
  <option jacobian="sparse" collision="predefined"/>

  <default>
    <default class="item">
      <geom type="box" size="0.03 0.04 0.025" friction="0.5 0.005 0.0001" rgba="0.2 0.5 0.8 1"/>
    </default>
    <default class="wall">
      <geom type="box" friction="0.5 0.005 0.0001" rgba="0.7 0.7 0.65 1"/>
    </default>
  </default>

  <worldbody>
    <light name="top" pos="0.5 0 2.0" dir="0 0 -1" directional="true"/>
    <!-- the table top z = 0: a plane for collisions (see panda_table.xml), drawn 1.2 x 0.9 m -->
    <geom name="table" type="plane" pos="0.35 0 0" size="0.6 0.45 0.02" rgba="0.55 0.42 0.3 1"
          friction="0.5 0.005 0.0001"/>

    <body name="container" pos="0.55 0 0">
      <geom name="container_floor" class="wall" pos="0 0 0.0025" size="0.16 0.07 0.0025"/>
      <geom name="far_wall" class="wall" pos="0.155 0 0.0425" size="0.005 0.07 0.0425"/>
      <geom name="near_wall" class="wall" pos="-0.155 0 0.0425" size="0.005 0.07 0.0425"/>
      <geom name="left_wall" class="wall" pos="0 0.065 0.0425" size="0.15 0.005 0.0425"/>
      <geom name="right_wall" class="wall" pos="0 -0.065 0.0425" size="0.15 0.005 0.0425"/>
    </body>

    <body name="item1" pos="0.60 0 0.03">
      <freejoint name="item1_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="1.4833e-4 1.0167e-4 1.6667e-4"/>
      <geom name="item1_geom" class="item"/>
    </body>
    <body name="item2" pos="0.3069 0 0.4599">
      <freejoint name="item2_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="1.4833e-4 1.0167e-4 1.6667e-4"/>
      <geom name="item2_geom" class="item" rgba="0.8 0.5 0.2 1"/>
    </body>
    <body name="item3" pos="0.55 0.22 0.025">
      <freejoint name="item3_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="1.4833e-4 1.0167e-4 1.6667e-4"/>
      <geom name="item3_geom" class="item" rgba="0.3 0.7 0.3 1"/>
    </body>
  </worldbody>

  <contact>
    <exclude body1="hand" body2="item1"/>
    <exclude body1="hand" body2="item2"/>
    <exclude body1="hand" body2="item3"/>
    <!-- Every geom pair that MuJoCo's default filter admits (contype/conaffinity, bodies not welded
         together, not parent and child, not excluded above), in the order of MuJoCo 2.2.2's broad
         phase (by body pair, then by geom): with collision="predefined" MuJoCo tests exactly these
         and skips its broad phase, and the contacts come out as with it. friction: the element-wise
         maximum of the two geoms' (MuJoCo's mixing); condim 3, solref, solimp, margin and gap are
         the geoms' defaults. SceneFiles.BoxFillingPairsAreTheDefaultFilterSet checks the list. -->
    <pair geom1="table" geom2="link1_c1" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link1_c2" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link2_c1" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link2_c2" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link3_c1" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link3_c2" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link4_c1" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link4_c2" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link5_c1" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link5_c2" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link5_c3" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link6_c1" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link6_c2" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="link7_c1" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="hand_c1" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="hand_c2" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="hand_c3" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="item1_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="item2_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="table" geom2="item3_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="link0_c1" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link0_c2" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link0_c1" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link0_c2" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link0_c1" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link0_c2" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c1" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c1" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c1" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c1" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c1" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c2" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c2" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c2" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c2" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c2" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c1" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c2" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c1" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c2" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c1" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link1_c2" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c1" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c1" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c1" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c1" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c1" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c2" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c2" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c2" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c2" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c2" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c1" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c2" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c1" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c2" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c1" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link2_c2" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c1" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c1" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c1" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c1" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c1" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c2" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c2" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c2" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c2" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c2" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c1" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c2" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c1" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c2" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c1" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link3_c2" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c1" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c1" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c1" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c1" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c1" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c2" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c2" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c2" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c2" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c2" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c1" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c2" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c1" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c2" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c1" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link4_c2" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c1" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c1" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c1" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c1" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c1" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c2" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c2" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c2" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c2" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c2" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c3" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c3" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c3" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c3" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c3" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c1" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c2" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c3" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c1" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c2" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c3" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c1" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c2" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link5_c3" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c1" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c1" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c1" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c1" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c1" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c2" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c2" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c2" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c2" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c2" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c1" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c2" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c1" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c2" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c1" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link6_c2" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link7_c1" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link7_c1" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link7_c1" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link7_c1" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link7_c1" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link7_c1" geom2="item1_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link7_c1" geom2="item2_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="link7_c1" geom2="item3_geom" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c1" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c1" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c1" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c1" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c1" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c2" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c2" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c2" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c2" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c2" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c3" geom2="container_floor" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c3" geom2="far_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c3" geom2="near_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c3" geom2="left_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="hand_c3" geom2="right_wall" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="container_floor" geom2="item1_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="far_wall" geom2="item1_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="near_wall" geom2="item1_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="left_wall" geom2="item1_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="right_wall" geom2="item1_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="container_floor" geom2="item2_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="far_wall" geom2="item2_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="near_wall" geom2="item2_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="left_wall" geom2="item2_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="right_wall" geom2="item2_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="container_floor" geom2="item3_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="far_wall" geom2="item3_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="near_wall" geom2="item3_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="left_wall" geom2="item3_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="right_wall" geom2="item3_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="item1_geom" geom2="item2_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="item1_geom" geom2="item3_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
    <pair geom1="item2_geom" geom2="item3_geom" friction="0.5 0.5 0.005 0.0001 0.0001"/>
  </contact>

  <equality>
    <weld name="grasp_item1" body1="hand" body2="item1" active="false"/>
    <weld name="grasp_item2" body1="hand" body2="item2" active="false"/>
    <weld name="grasp_item3" body1="hand" body2="item3" active="false"/>
  </equality>

  <keyframe>
    <key name="start" qpos="0 -0.7853981633974483 0 -2.356194490192345 0 1.5707963267948966 0.7853981633974483
                           0.60 0 0.03 1 0 0 0
                           0.3069 0 0.4599 1 0 0 0
                           0.55 0.22 0.025 1 0 0 0"/>
  </keyframe>
</mujoco>
