// The shipped scenes: they load through the plant, map the arm by name, hold the objects the
// issue asks for, and support grasping (attach/release) and contact forces.
#include "plant_test_support.hpp"

#include <ahqp/sim/mujoco_plant.hpp>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ahqp::sim {
namespace {

using test::hold_torque;
using test::ready_pose;
using test::scene_settings;

Eigen::Vector3d geom_size(const mjModel* m, const char* name) {
  const int g = mj_name2id(m, mjOBJ_GEOM, name);
  EXPECT_GE(g, 0) << name;
  return Eigen::Vector3d(m->geom_size + 3 * g);
}

Eigen::Vector3d geom_pos(const mjData* d, const mjModel* m, const char* name) {
  return Eigen::Vector3d(d->geom_xpos + 3 * mj_name2id(m, mjOBJ_GEOM, name));
}

TEST(SceneFiles, TableSceneMapsTheSevenArmJointsByName) {
  MujocoPlant plant(scene_settings("panda_table.xml"));
  ASSERT_EQ(plant.num_joints(), 7);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(plant.joint_names()[i], "joint" + std::to_string(i + 1));
  // Starts at the scene's keyframe: the ready pose.
  EXPECT_LT((plant.true_q() - ready_pose()).norm(), 1e-12);
  EXPECT_GE(plant.find_body("hand"), 0);
}

TEST(SceneFiles, BoxFillingSceneHasTheContainerAndBoxesOfTheIssue) {
  MujocoPlant plant(scene_settings("panda_box_filling.xml"));
  const mjModel* m = plant.mj_model();
  const mjData* d = plant.mj_data();
  EXPECT_EQ(m->nq, 7 + 3 * 7);  // free joints of the three items: nq != 7
  ASSERT_EQ(plant.scene_qpos().size(), m->nq);
  EXPECT_EQ(plant.scene_qpos().head(7), plant.true_q());  // the robot comes first in the scene
  EXPECT_LT((plant.scene_qpos().segment<3>(7) - Eigen::Vector3d(0.60, 0, 0.03)).norm(), 1e-12);
  ASSERT_EQ(plant.num_joints(), 7);
  EXPECT_EQ(plant.joint_names()[6], "joint7");
  EXPECT_LT((plant.true_q() - ready_pose()).norm(), 1e-12);

  // Inner size of the container between the walls' inner faces: 0.30 × 0.12 m, walls 0.08 m
  // above its floor.
  const double far_inner = geom_pos(d, m, "far_wall").x() - geom_size(m, "far_wall").x();
  const double near_inner = geom_pos(d, m, "near_wall").x() + geom_size(m, "near_wall").x();
  const double left_inner = geom_pos(d, m, "left_wall").y() - geom_size(m, "left_wall").y();
  const double right_inner = geom_pos(d, m, "right_wall").y() + geom_size(m, "right_wall").y();
  const double floor_top =
      geom_pos(d, m, "container_floor").z() + geom_size(m, "container_floor").z();
  const double wall_top = geom_pos(d, m, "far_wall").z() + geom_size(m, "far_wall").z();
  EXPECT_NEAR(far_inner - near_inner, 0.30, 1e-9);
  EXPECT_NEAR(left_inner - right_inner, 0.12, 1e-9);
  EXPECT_NEAR(wall_top - floor_top, 0.08, 1e-9);
  for (const char* item : {"item1", "item2", "item3"}) {
    const int body = plant.body_id(item);
    EXPECT_NEAR(plant.body_mass(body), 0.2, 1e-12);
    const std::string geom = std::string(item) + "_geom";
    EXPECT_LT((2.0 * geom_size(m, geom.c_str()) - Eigen::Vector3d(0.06, 0.08, 0.05)).norm(), 1e-12);
    EXPECT_NEAR(m->geom_friction[3 * mj_name2id(m, mjOBJ_GEOM, geom.c_str())], 0.5, 1e-12);
    EXPECT_GE(plant.find_grasp(item), 0);
  }
}

// The box-filling scene lists its contact pairs (collision="predefined", no broad phase): they must
// be exactly the geom pairs that MuJoCo's default filter admits, ordered by body pair as the broad
// phase orders them (MuJoCo's compiler sorts the pairs so), with the parameters MuJoCo would mix
// from the two geoms; then the contacts are those of the broad phase. A geom added without its
// pairs would not collide: the failure prints the missing <pair> lines.
TEST(SceneFiles, BoxFillingPairsAreTheDefaultFilterSet) {
  MujocoPlant plant(scene_settings("panda_box_filling.xml"));
  const mjModel* m = plant.mj_model();
  ASSERT_EQ(m->opt.collision, mjCOL_PAIR);
  ASSERT_EQ(m->opt.disableflags & mjDSBL_FILTERPARENT, 0);
  std::vector<std::array<int, 2>> admitted;
  for (int g1 = 0; g1 < m->ngeom; ++g1) {
    for (int g2 = g1 + 1; g2 < m->ngeom; ++g2) {
      const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
      const int w1 = m->body_weldid[b1], w2 = m->body_weldid[b2];
      if (w1 == w2) continue;
      if (w1 != 0 && w2 != 0 && (m->body_parentid[w1] == w2 || m->body_parentid[w2] == w1)) {
        continue;
      }
      if (!((m->geom_contype[g1] & m->geom_conaffinity[g2]) ||
            (m->geom_contype[g2] & m->geom_conaffinity[g1]))) {
        continue;
      }
      const int signature = ((std::min(b1, b2) + 1) << 16) + std::max(b1, b2) + 1;
      if (std::find(m->exclude_signature, m->exclude_signature + m->nexclude, signature) !=
          m->exclude_signature + m->nexclude) {
        continue;
      }
      admitted.push_back({g1, g2});
    }
  }
  std::vector<std::array<int, 2>> listed;
  for (int p = 0; p < m->npair; ++p) {
    listed.push_back({std::min(m->pair_geom1[p], m->pair_geom2[p]),
                      std::max(m->pair_geom1[p], m->pair_geom2[p])});
  }
  std::sort(listed.begin(), listed.end());
  const auto name = [&](int g) { return std::string(mj_id2name(m, mjOBJ_GEOM, g)); };
  for (const auto& a : admitted) {
    EXPECT_TRUE(std::binary_search(listed.begin(), listed.end(), a))
        << "missing: <pair geom1=\"" << name(a[0]) << "\" geom2=\"" << name(a[1]) << "\" .../>";
  }
  EXPECT_EQ(listed, admitted);
  for (int p = 0; p < m->npair; ++p) {
    const int g1 = m->pair_geom1[p], g2 = m->pair_geom2[p];
    const std::string what = name(g1) + " - " + name(g2);
    if (p > 0) {
      EXPECT_GE(m->pair_signature[p], m->pair_signature[p - 1]) << what;
    }
    // The two geoms share priority, solmix, solref, solimp, margin and gap, so MuJoCo's mix is
    // theirs; condim and friction mix by the maximum.
    EXPECT_EQ(m->geom_priority[g1], m->geom_priority[g2]) << what;
    EXPECT_EQ(m->geom_solmix[g1], m->geom_solmix[g2]) << what;
    for (int k = 0; k < mjNREF; ++k) {
      EXPECT_EQ(m->geom_solref[mjNREF * g1 + k], m->geom_solref[mjNREF * g2 + k]) << what;
      EXPECT_EQ(m->pair_solref[mjNREF * p + k], m->geom_solref[mjNREF * g1 + k]) << what;
    }
    for (int k = 0; k < mjNIMP; ++k) {
      EXPECT_EQ(m->geom_solimp[mjNIMP * g1 + k], m->geom_solimp[mjNIMP * g2 + k]) << what;
      EXPECT_EQ(m->pair_solimp[mjNIMP * p + k], m->geom_solimp[mjNIMP * g1 + k]) << what;
    }
    EXPECT_EQ(m->pair_margin[p], std::max(m->geom_margin[g1], m->geom_margin[g2])) << what;
    EXPECT_EQ(m->pair_gap[p], std::max(m->geom_gap[g1], m->geom_gap[g2])) << what;
    EXPECT_EQ(m->pair_dim[p], std::max(m->geom_condim[g1], m->geom_condim[g2])) << what;
    const auto friction = [&](int k) {
      return std::max(m->geom_friction[3 * g1 + k], m->geom_friction[3 * g2 + k]);
    };
    const double expected[5] = {friction(0), friction(0), friction(1), friction(2), friction(2)};
    for (int k = 0; k < 5; ++k) EXPECT_EQ(m->pair_friction[5 * p + k], expected[k]) << what;
  }
}

// Item 1 rests on the container floor: the normal forces between them carry its weight.
TEST(SceneFiles, RestingBoxContactForceCarriesItsWeight) {
  MujocoPlant plant(scene_settings("panda_box_filling.xml"));
  const int item1 = plant.body_id("item1"), container = plant.body_id("container");
  const Eigen::Vector3d start = plant.body_pose(item1).translation();
  for (int k = 0; k < 500; ++k) plant.write_torque(plant.time(), hold_torque(plant, ready_pose()));
  ASSERT_EQ(plant.last_status(), PlantStatus::kOk);
  EXPECT_NEAR(plant.contact_normal_force(item1, container), 0.2 * 9.81, 0.02 * 0.2 * 9.81);
  EXPECT_LT((plant.body_pose(item1).translation() - start).norm(), 1e-3);
  EXPECT_EQ(plant.contact_normal_force(item1, plant.hand_body()), 0.0);
  int contacts_with_item1 = 0;
  for (int i = 0; i < plant.num_contacts(); ++i) {
    const ContactInfo c = plant.contact(i);
    if (c.body1 == item1 || c.body2 == item1) ++contacts_with_item1;
  }
  EXPECT_GE(contacts_with_item1, 3);  // a box resting flat: several contact points
}

// Attach item 2 to the hand: no jump, it follows the hand through a large motion; released, it
// falls freely.
TEST(SceneFiles, AttachedObjectFollowsTheHandAndFallsWhenReleased) {
  MujocoPlant plant(scene_settings("panda_box_filling.xml"));
  const int item2 = plant.body_id("item2");
  const int grasp = plant.grasp_id("item2");
  const Eigen::Isometry3d X_W_item_before = plant.body_pose(item2);
  ASSERT_EQ(plant.attach(grasp), PlantError::kNone);
  EXPECT_TRUE(plant.attached(grasp));
  const Eigen::Isometry3d X_hand_item =
      plant.body_pose(plant.hand_body()).inverse() * plant.body_pose(item2);
  plant.write_torque(plant.time(), hold_torque(plant, ready_pose()));
  EXPECT_LT((plant.body_pose(item2).translation() - X_W_item_before.translation()).norm(), 1e-4);

  // Swing joint 1 by 0.8 rad and joint 4 by 0.4 rad over 1.5 s (smooth), then hold 0.5 s.
  Eigen::VectorXd q_ref = ready_pose();
  double max_drift = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double s = std::min(1.0, plant.time() / 1.5);
    const double blend = s * s * (3 - 2 * s);
    q_ref = ready_pose();
    q_ref[0] += 0.8 * blend;
    q_ref[3] += 0.4 * blend;
    plant.write_torque(plant.time(), hold_torque(plant, q_ref));
    const Eigen::Isometry3d X =
        plant.body_pose(plant.hand_body()).inverse() * plant.body_pose(item2);
    max_drift = std::max(max_drift, (X.translation() - X_hand_item.translation()).norm());
  }
  ASSERT_EQ(plant.last_status(), PlantStatus::kOk);
  const Eigen::Vector3d moved = plant.body_pose(item2).translation();
  EXPECT_GT((moved - X_W_item_before.translation()).norm(), 0.2);
  EXPECT_LT(max_drift, 2e-3);  // a soft weld (MuJoCo's default solref) yields by millimetres
  EXPECT_LT(plant.body_velocity(item2).norm(), 1e-2);

  ASSERT_EQ(plant.release(grasp), PlantError::kNone);
  EXPECT_FALSE(plant.attached(grasp));
  const double z0 = plant.body_pose(item2).translation().z();
  const double t0 = plant.time();
  while (plant.time() - t0 < 0.2 - 1e-9) {
    plant.write_torque(plant.time(), hold_torque(plant, q_ref));
  }
  const double fall = z0 - plant.body_pose(item2).translation().z();
  EXPECT_NEAR(fall, 0.5 * 9.81 * 0.2 * 0.2, 0.05 * 0.196);  // free fall, before it lands
  // The hand stays where it was.
  EXPECT_LT((plant.true_q() - q_ref).norm(), 1e-2);
}

TEST(SceneFiles, MovingAnObjectPutsItAtRestAtThePose) {
  MujocoPlant plant(scene_settings("panda_box_filling.xml"));
  const int item1 = plant.body_id("item1");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << 0.55, 0.01, 0.0301;
  X.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ASSERT_EQ(plant.set_free_body_pose(item1, X), PlantError::kNone);
  EXPECT_LT((plant.body_pose(item1).matrix() - X.matrix()).norm(), 1e-12);
  EXPECT_EQ(plant.set_free_body_pose(plant.hand_body(), X), PlantError::kBadId);
}

// Constructing a plant with `settings` fails with a message that contains `expected`.
void expect_setup_error(const PlantSettings& settings, const std::string& expected) {
  try {
    MujocoPlant plant(settings);
    ADD_FAILURE() << "expected PlantSetupError mentioning " << expected;
  } catch (const PlantSetupError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(SceneFiles, LoadingErrorsNameTheFileAndTheItem) {
  PlantSettings settings = scene_settings("no_such_scene.xml");
  expect_setup_error(settings, "no_such_scene.xml");
  settings = scene_settings("panda_table.xml");
  settings.arm_joints = {"joint1", "joint2", "elbow"};
  expect_setup_error(settings, "'elbow'");
  settings = scene_settings("panda_table.xml");
  settings.substeps = 0;
  expect_setup_error(settings, "substeps");
  // A scene whose include is missing, and a malformed one.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ahqp_sim_scene_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad_include.xml") << "<mujoco><include file=\"missing.xml\"/></mujoco>";
  std::ofstream(dir / "malformed.xml") << "<mujoco><worldbody><body></worldbody></mujoco>";
  settings.substeps = 1;
  for (const char* file : {"bad_include.xml", "malformed.xml"}) {
    settings.scene_file = dir / file;
    expect_setup_error(settings, file);
  }
  std::filesystem::remove_all(dir);
  // A scene without a weld to the asked object.
  MujocoPlant plant(scene_settings("panda_table.xml"));
  EXPECT_THROW(plant.grasp_id("table"), PlantSetupError);
  EXPECT_THROW(plant.body_id("nothing"), PlantSetupError);
}

}  // namespace
}  // namespace ahqp::sim
