// The plant in closed loop with laws computed from the controller's own robot model (a separate
// RobotModel/RobotData loaded from models/panda/panda.xml): nothing here reads the plant's MuJoCo
// data, only the measured state, as a real controller would.
#include "plant_test_support.hpp"

#include <ahqp/robot/robot_model.hpp>
#include <ahqp/sim/human_hand.hpp>
#include <ahqp/sim/mujoco_plant.hpp>
#include <ahqp/sim/spring_wall.hpp>

#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>
#include <string>

namespace ahqp::sim {
namespace {

using test::ready_pose;

// Figures go to the test report (--gtest_output=xml), not to stdout.
std::string scientific(double value) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(3) << value;
  return out.str();
}
using test::scene_settings;

class PlantControl : public ::testing::Test {
 protected:
  PlantControl()
      : model_(robot::RobotModel::load(std::string(AHQP_SOURCE_DIR) + "/models/panda/panda.xml")),
        data_(model_),
        plant_(scene_settings("panda_table.xml")) {
    state_.resize(7);
    K_ << 600, 600, 600, 600, 250, 150, 50;  // libfranka examples/joint_impedance_control.cpp
    D_ << 50, 50, 50, 50, 30, 25, 15;
  }

  // τ = K (q0 − q) − D q̇ + g(q) (K = D = 0: pure gravity compensation), one tick.
  void tick(const Eigen::VectorXd& q0, bool impedance) {
    plant_.read_state(state_);
    robot::update(model_, data_, state_.q, state_.dq);
    tau_ = robot::gravity(data_);
    if (impedance) {
      tau_ += K_.cwiseProduct(q0 - state_.q) - D_.cwiseProduct(state_.dq);
    }
    ASSERT_EQ(plant_.write_torque(state_.t, tau_), robot::RobotInterfaceStatus::kOk);
  }

  robot::RobotModel model_;
  robot::RobotData data_;
  MujocoPlant plant_;
  robot::RobotState state_;
  Eigen::VectorXd tau_;
  Eigen::Matrix<double, 7, 1> K_, D_;
};

TEST_F(PlantControl, JointOrderOfPlantAndModelAgree) {
  EXPECT_EQ(plant_.joint_names(), model_.joint_names());
}

TEST_F(PlantControl, GravityCompensationFromTheModelHoldsTheReadyPoseFor10s) {
  const Eigen::VectorXd q0 = ready_pose();
  ASSERT_EQ(plant_.reset(q0, Eigen::VectorXd::Zero(7)), PlantError::kNone);
  double max_drift = 0.0;
  for (int k = 0; k < 10000; ++k) {
    tick(q0, false);
    max_drift = std::max(max_drift, (plant_.true_q() - q0).cwiseAbs().maxCoeff());
  }
  EXPECT_NEAR(plant_.time(), 10.0, 1e-9);
  EXPECT_LE(max_drift, 1e-6);
  RecordProperty("max_drift_rad", scientific(max_drift));
}

// Without the compensation the arm falls: the test above is not passing by accident.
TEST_F(PlantControl, WithoutCompensationTheArmFalls) {
  ASSERT_EQ(plant_.reset(ready_pose(), Eigen::VectorXd::Zero(7)), PlantError::kNone);
  for (int k = 0; k < 200; ++k) plant_.write_torque(plant_.time(), Eigen::VectorXd::Zero(7));
  EXPECT_GT((plant_.true_q() - ready_pose()).cwiseAbs().maxCoeff(), 1e-2);
}

// A constant 20 N push at the tool point under the joint-impedance law deflects it by
// Δx = J K⁻¹ Jᵀ F (J: linear rows of the tool Jacobian at q0, from the model); it returns when
// released. Joint armature and damping do not enter the static equilibrium.
TEST_F(PlantControl, TwentyNewtonPushDeflectsTheToolAsTheJointStiffnessPredicts) {
  const Eigen::VectorXd q0 = ready_pose();
  robot::update(model_, data_, q0, Eigen::VectorXd::Zero(7));
  Eigen::MatrixXd J(6, 7);
  robot::frame_jacobian(model_, data_, model_.tool_frame(), J);
  const Eigen::MatrixXd Jv = J.topRows(3);
  const Eigen::Matrix<double, 7, 7> K_inv = K_.cwiseInverse().asDiagonal();
  const int tcp = plant_.add_point_load("tcp");
  int axis = 0;

  for (const Eigen::Vector3d& F :
       {Eigen::Vector3d(20, 0, 0), Eigen::Vector3d(0, 20, 0), Eigen::Vector3d(0, 0, -20)}) {
    ASSERT_EQ(plant_.reset(q0, Eigen::VectorXd::Zero(7)), PlantError::kNone);
    const int point = tcp;  // reset() keeps the points, clears their forces
    const Eigen::Vector3d x0 = plant_.point_position(point);
    ASSERT_LT((x0 - robot::frame_pose(model_, data_, model_.tool_frame()).translation()).norm(),
              1e-9);
    plant_.set_point_force(point, F);
    for (int k = 0; k < 3000; ++k) tick(q0, true);
    const Eigen::Vector3d dx = plant_.point_position(point) - x0;
    const Eigen::Vector3d predicted = Jv * K_inv * Jv.transpose() * F;
    EXPECT_LT((dx - predicted).norm(), 0.05 * predicted.norm())
        << "F = " << F.transpose() << ": dx = " << dx.transpose()
        << ", predicted = " << predicted.transpose();
    EXPECT_LT(plant_.point_velocity(point).norm(), 1e-5);  // settled
    RecordProperty("relative_error_" + std::to_string(axis++),
                   scientific((dx - predicted).norm() / predicted.norm()));

    plant_.clear_point_forces();
    for (int k = 0; k < 3000; ++k) tick(q0, true);
    EXPECT_LT((plant_.point_position(point) - x0).norm(), 1e-3 * predicted.norm());
  }
}

// The tool's target lies 20 mm inside a wall of stiffness k_w (a SpringWall force on the tool
// point). Wall and arm act as springs in series: the settled penetration is
// δ = 0.02 / (1 + c k_w), c = nᵀ J K⁻¹ Jᵀ n the arm's compliance along the wall normal at q0.
// Up to 10⁵ N/m the plant settles (no sustained oscillation at 1 kHz).
TEST_F(PlantControl, ToolPressedIntoASpringWallSettlesAtTheSeriesSpringPenetration) {
  const Eigen::VectorXd q0 = ready_pose();
  robot::update(model_, data_, q0, Eigen::VectorXd::Zero(7));
  Eigen::MatrixXd J(6, 7);
  robot::frame_jacobian(model_, data_, model_.tool_frame(), J);
  const Eigen::Vector3d x0 = robot::frame_pose(model_, data_, model_.tool_frame()).translation();
  const Eigen::Vector3d n = Eigen::Vector3d(-1, 0, -1).normalized();  // free side: back and down
  const Eigen::Matrix<double, 7, 7> K_inv = K_.cwiseInverse().asDiagonal();
  const double c = n.dot(J.topRows(3) * K_inv * J.topRows(3).transpose() * n);
  const int tcp = plant_.add_point_load("tcp");
  int index = 0;
  for (double k_wall : {1e2, 1e4, 1e5}) {
    SpringWallSettings wall_settings;
    wall_settings.normal = n;
    wall_settings.point = x0 + 0.02 * n;  // the target is 20 mm behind the surface
    wall_settings.stiffness = k_wall;
    const SpringWall wall(wall_settings);
    ASSERT_EQ(plant_.reset(q0, Eigen::VectorXd::Zero(7)), PlantError::kNone);
    double late_speed = 0.0;
    for (int k = 0; k < 3000; ++k) {
      plant_.set_point_force(tcp,
                             wall.force(plant_.point_position(tcp), plant_.point_velocity(tcp)));
      tick(q0, true);
      if (k >= 2000) late_speed = std::max(late_speed, plant_.point_velocity(tcp).norm());
    }
    const double predicted = 0.02 / (1.0 + c * k_wall);
    const double depth = wall.penetration(plant_.point_position(tcp));
    EXPECT_NEAR(depth, predicted, 0.05 * predicted) << "k_wall = " << k_wall;
    EXPECT_LT(late_speed, 1e-4) << "k_wall = " << k_wall;
    RecordProperty("penetration_ratio_" + std::to_string(index++), scientific(depth / predicted));
  }
}

// The person grasps the impedance-held tool and pulls the hand up 80 mm: hand spring and arm act in
// series, so the tool rises Δz = 0.08 k_h c / (1 + k_h c) (c = e_zᵀ J K⁻¹ Jᵀ e_z) and the person
// holds f = k_h (0.08 − Δz); after the release the tool returns.
TEST_F(PlantControl, PersonPullingTheToolUpMovesItAsHandAndArmSpringsInSeries) {
  const Eigen::VectorXd q0 = ready_pose();
  robot::update(model_, data_, q0, Eigen::VectorXd::Zero(7));
  Eigen::MatrixXd J(6, 7);
  robot::frame_jacobian(model_, data_, model_.tool_frame(), J);
  const Eigen::Matrix<double, 7, 7> K_inv = K_.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd C = J.topRows(3) * K_inv * J.topRows(3).transpose();
  HumanHandSettings settings;
  settings.waypoints = {{0.2, Eigen::Vector3d::Zero()}, {1.2, Eigen::Vector3d(0, 0, 0.08)}};
  settings.grasp_time = 0.1;
  settings.release_time = 4.0;
  settings.stiffness = 500.0;
  settings.damping = 30.0;
  settings.force_limit = 100.0;
  HumanHand hand(settings);
  const int tcp = plant_.add_point_load("tcp");
  ASSERT_EQ(plant_.reset(q0, Eigen::VectorXd::Zero(7)), PlantError::kNone);
  const Eigen::Vector3d x0 = plant_.point_position(tcp);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3900; ++k) {  // until 3.9 s: settled, still grasped
    f = hand.force(plant_.time(), plant_.point_position(tcp), plant_.point_velocity(tcp));
    plant_.set_point_force(tcp, f);
    tick(q0, true);
  }
  // Linear series springs: (I + k_h C) Δx = k_h C (0, 0, 0.08).
  const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() + settings.stiffness * C;
  const Eigen::Vector3d dx_predicted =
      A.inverse() * (settings.stiffness * C * Eigen::Vector3d(0, 0, 0.08));
  const Eigen::Vector3d dx = plant_.point_position(tcp) - x0;
  EXPECT_LT((dx - dx_predicted).norm(), 0.05 * dx_predicted.norm())
      << dx.transpose() << " vs " << dx_predicted.transpose();
  EXPECT_NEAR(f.z(), settings.stiffness * (0.08 - dx.z()), 1e-2);
  RecordProperty("rise_mm", scientific(1e3 * dx.z()));
  RecordProperty("rise_predicted_mm", scientific(1e3 * dx_predicted.z()));
  RecordProperty("held_force_N", scientific(f.z()));
  for (int k = 0; k < 3000; ++k) {
    plant_.set_point_force(
        tcp, hand.force(plant_.time(), plant_.point_position(tcp), plant_.point_velocity(tcp)));
    tick(q0, true);
  }
  EXPECT_LT((plant_.point_position(tcp) - x0).norm(), 1e-3 * dx_predicted.norm());
}

TEST_F(PlantControl, ImplicitIntegratorAlsoHoldsTheArmUnderGravityCompensation) {
  PlantSettings settings = scene_settings("panda_table.xml");
  settings.integrator = PlantIntegrator::kImplicit;
  MujocoPlant implicit_plant(settings);
  const Eigen::VectorXd q0 = ready_pose();
  implicit_plant.reset(q0, Eigen::VectorXd::Zero(7));
  for (int k = 0; k < 2000; ++k) {
    implicit_plant.read_state(state_);
    robot::update(model_, data_, state_.q, state_.dq);
    implicit_plant.write_torque(state_.t, robot::gravity(data_));
  }
  EXPECT_LE((implicit_plant.true_q() - q0).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
}  // namespace ahqp::sim
