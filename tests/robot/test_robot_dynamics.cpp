// H(q), g(q), m(q, q̇), inverse dynamics and the payload of the Panda model, against energies
// computed by the test from the parameter table and against MuJoCo's forward dynamics.
#include "panda_reference.hpp"

#include <ahqp/robot/robot_model.hpp>

#include <mujoco/mujoco.h>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <string>

namespace ref = panda_reference;
using ahqp::robot::Payload;
using ahqp::robot::PayloadError;
using ahqp::robot::RobotData;
using ahqp::robot::RobotModel;

namespace {

using ref::kPandaFile;
using ref::zero_velocity;

class PandaDynamics : public ::testing::Test {
 protected:
  RobotModel model = RobotModel::load(kPandaFile);
  RobotData data{model};
};

TEST_F(PandaDynamics, MassMatrixIsSymmetricPositiveDefiniteAndTheHessianOfKineticEnergy) {
  std::mt19937 rng(3);
  for (int sample = 0; sample < 50; ++sample) {
    const Eigen::VectorXd q = ref::random_configuration(rng);
    update(model, data, q, zero_velocity());
    const Eigen::MatrixXd& H = mass_matrix(data);
    EXPECT_LE((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().minCoeff(), 0.0);
    // Includes the joint armature (MuJoCo adds it to qM); the reference adds ½ a q̇² to T.
    // Tolerance: MuJoCo's compiler diagonalises each `fullinertia` iteratively and gives the
    // table's inertia back only to ~5e-7 kg·m² (measured on link1); H differs by ~3e-8.
    const Eigen::MatrixXd H_ref = ref::mass_matrix(q);
    EXPECT_LE((H - H_ref).cwiseAbs().maxCoeff(), 1e-7) << "H\n" << H << "\nref\n" << H_ref;
  }
}

TEST_F(PandaDynamics, GravityIsTheGradientOfPotentialEnergy) {
  std::mt19937 rng(5);
  for (int sample = 0; sample < 50; ++sample) {
    const Eigen::VectorXd q = ref::random_configuration(rng);
    update(model, data, q, zero_velocity());
    const Eigen::VectorXd g_ref =
        ref::gradient([](const Eigen::VectorXd& x) { return ref::potential_energy(x); }, q, 1e-6);
    EXPECT_LE((gravity(data) - g_ref).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST_F(PandaDynamics, GravityAtTheReadyPoseMatchesTheScoutsValues) {
  update(model, data, ref::ready_pose(), zero_velocity());
  Eigen::VectorXd expected(ref::kJoints);
  expected << 0.0, -3.898, -0.644, 21.882, 0.634, 2.252, 0.0;  // given to 1e-3 N·m
  EXPECT_LE((gravity(data) - expected).cwiseAbs().maxCoeff(), 6e-4) << gravity(data).transpose();
}

// The Coriolis/centrifugal part from Lagrange's equations with the reference H:
// C(q, q̇) q̇ = Ḣ q̇ − ½ ∂(q̇ᵀ H q̇)/∂q, Ḣ = Σ_k ∂H/∂q_k q̇_k (central differences).
TEST_F(PandaDynamics, BiasIsCoriolisPlusGravityFromLagrangesEquations) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> speed(-2.0, 2.0);
  const double h = 1e-5;
  for (int sample = 0; sample < 10; ++sample) {
    const Eigen::VectorXd q = ref::random_configuration(rng);
    Eigen::VectorXd dq(ref::kJoints);
    for (int i = 0; i < ref::kJoints; ++i) dq(i) = speed(rng);
    Eigen::MatrixXd H_dot = Eigen::MatrixXd::Zero(ref::kJoints, ref::kJoints);
    for (int k = 0; k < ref::kJoints; ++k) {
      Eigen::VectorXd plus = q, minus = q;
      plus(k) += h;
      minus(k) -= h;
      H_dot += (ref::mass_matrix(plus) - ref::mass_matrix(minus)) / (2 * h) * dq(k);
    }
    const Eigen::VectorXd dT_dq =
        ref::gradient([&](const Eigen::VectorXd& x) { return ref::kinetic_energy(x, dq); }, q, h);
    const Eigen::VectorXd coriolis = H_dot * dq - dT_dq;
    update(model, data, q, dq);
    EXPECT_LE((bias(data) - gravity(data) - coriolis).cwiseAbs().maxCoeff(), 1e-5);
  }
}

// MuJoCo's forward dynamics on the same file with qfrc_applied = τ must give q̈ back. Joint
// damping is a passive force of the simulation, not part of m(q, q̇): it is zeroed here.
TEST_F(PandaDynamics, InverseDynamicsAgreesWithMujocoForwardDynamics) {
  char error[512] = "";
  mjModel* m = mj_loadXML(kPandaFile.c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  for (int i = 0; i < m->nv; ++i) m->dof_damping[i] = 0.0;
  mjData* d = mj_makeData(m);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  Eigen::VectorXd tau(ref::kJoints);
  for (int sample = 0; sample < 20; ++sample) {
    const Eigen::VectorXd q = ref::random_configuration(rng, 0.05);
    Eigen::VectorXd dq(ref::kJoints), ddq(ref::kJoints);
    for (int i = 0; i < ref::kJoints; ++i) {
      dq(i) = uniform(rng);
      ddq(i) = 3.0 * uniform(rng);
    }
    update(model, data, q, dq);
    inverse_dynamics(model, data, ddq, tau);
    for (int i = 0; i < ref::kJoints; ++i) {
      d->qpos[i] = q(i);
      d->qvel[i] = dq(i);
      d->qfrc_applied[i] = tau(i);
      d->ctrl[i] = 0.0;
    }
    mj_forward(m, d);
    ASSERT_EQ(d->ncon, 0);
    const Eigen::Map<const Eigen::VectorXd> qacc(d->qacc, ref::kJoints);
    EXPECT_LE((qacc - ddq).cwiseAbs().maxCoeff(), 1e-8) << qacc.transpose() << "\n"
                                                        << ddq.transpose();
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}

Payload test_payload() {
  Payload payload;
  payload.mass = 2.5;
  payload.com = Eigen::Vector3d(0.02, -0.01, 0.08);
  payload.inertia << 0.012, 0.001, -0.002, 0.001, 0.010, 0.0005, -0.002, 0.0005, 0.008;
  return payload;
}

// A payload of mass m at c (flange frame) adds ΔV = m 9.81 z_c to V, so Δg = J_cᵀ (0, 0, m 9.81),
// and ½ (m v_c² + ωᵀ I_W ω) to T, so ΔH = m J_vᵀ J_v + J_ωᵀ I_W J_ω (reference Jacobians).
TEST_F(PandaDynamics, PayloadChangesGravityByItsWeightsTorquesAndMassMatrixByItsInertia) {
  std::mt19937 rng(17);
  RobotData loaded(model);
  const Payload payload = test_payload();
  ASSERT_EQ(loaded.set_payload(payload), PayloadError::none);
  for (int sample = 0; sample < 20; ++sample) {
    const Eigen::VectorXd q = ref::random_configuration(rng);
    update(model, data, q, zero_velocity());
    update(model, loaded, q, zero_velocity());
    const ref::Frames f = ref::forward_kinematics(q);
    const Eigen::Vector3d c_W = f.flange * payload.com;
    const Eigen::Matrix<double, 6, 7> J = ref::point_jacobian(f, 7, c_W);
    const Eigen::Matrix3d R = f.flange.linear();
    const Eigen::Vector3d weight(0.0, 0.0, payload.mass * ref::kGravity);
    const Eigen::VectorXd dg = J.topRows<3>().transpose() * weight;
    const Eigen::MatrixXd dH =
        payload.mass * J.topRows<3>().transpose() * J.topRows<3>() +
        J.bottomRows<3>().transpose() * R * payload.inertia * R.transpose() * J.bottomRows<3>();
    EXPECT_LE((gravity(loaded) - gravity(data) - dg).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LE((mass_matrix(loaded) - mass_matrix(data) - dH).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST_F(PandaDynamics, PayloadCanBeChangedAndRemovedWhileRunning) {
  const Eigen::VectorXd q = ref::ready_pose();
  update(model, data, q, zero_velocity());
  const Eigen::VectorXd g0 = gravity(data);
  const Eigen::MatrixXd H0 = mass_matrix(data);
  ASSERT_EQ(data.set_payload(test_payload()), PayloadError::none);
  update(model, data, q, zero_velocity());
  EXPECT_GT((gravity(data) - g0).norm(), 1.0);
  Payload light;
  light.mass = 0.5;
  ASSERT_EQ(data.set_payload(light), PayloadError::none);  // replaces, does not add
  update(model, data, q, zero_velocity());
  const ref::Frames f = ref::forward_kinematics(q);
  const Eigen::Matrix<double, 6, 7> J = ref::point_jacobian(f, 7, f.flange.translation());
  const Eigen::VectorXd dg =
      J.topRows<3>().transpose() * Eigen::Vector3d(0, 0, 0.5 * ref::kGravity);
  EXPECT_LE((gravity(data) - g0 - dg).cwiseAbs().maxCoeff(), 1e-10);
  ASSERT_EQ(data.set_payload(Payload{}), PayloadError::none);
  update(model, data, q, zero_velocity());
  EXPECT_LE((gravity(data) - g0).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((mass_matrix(data) - H0).cwiseAbs().maxCoeff(), 1e-12);
}

// interpolate(): the ends are the payloads themselves, every point between is a valid payload,
// and the first moment m·c (what gravity sees) is linear in s.
TEST(PayloadInterpolate, EndsAreThePayloadsAndTheFirstMomentIsLinear) {
  const Payload a = test_payload();
  Payload b;
  b.mass = 0.4;
  b.com = Eigen::Vector3d(-0.03, 0.02, 0.03);
  b.inertia = Eigen::Vector3d(1e-3, 2e-3, 2.5e-3).asDiagonal();
  for (const double s : {0.0, 1.0}) {
    const Payload p = interpolate(a, b, s);
    const Payload& end = s == 0.0 ? a : b;
    EXPECT_NEAR(p.mass, end.mass, 1e-15);
    EXPECT_LT((p.com - end.com).norm(), 1e-15);
    EXPECT_LT((p.inertia - end.inertia).norm(), 1e-15);
  }
  for (int k = 0; k <= 10; ++k) {
    const double s = 0.1 * k;
    const Payload p = interpolate(a, b, s);
    EXPECT_EQ(validate(p), PayloadError::none) << s;
    const Eigen::Vector3d moment = (1.0 - s) * a.mass * a.com + s * b.mass * b.com;
    EXPECT_LT((p.mass * p.com - moment).norm(), 1e-15) << s;
  }
  // The inertia about the flange origin (what H sees with the first moment) is linear in s too.
  auto about_origin = [](const Payload& p) {
    return Eigen::Matrix3d(p.inertia + p.mass * (p.com.squaredNorm() * Eigen::Matrix3d::Identity() -
                                                 p.com * p.com.transpose()));
  };
  for (int k = 1; k < 10; ++k) {
    const double s = 0.1 * k;
    const Eigen::Matrix3d expected = (1.0 - s) * about_origin(a) + s * about_origin(b);
    EXPECT_LT((about_origin(interpolate(a, b, s)) - expected).norm(), 1e-15) << s;
  }
  // Exactly the ends, bit for bit (a finished ramp is the requested payload itself).
  EXPECT_EQ(interpolate(a, b, 1.0).com, b.com);
  EXPECT_EQ(interpolate(a, b, 0.0).inertia, a.inertia);
  // Towards no payload the COM stays where the mass is; with no mass at either end it is blended.
  EXPECT_LT((interpolate(a, Payload{}, 0.7).com - a.com).norm(), 1e-15);
  Payload c = Payload{}, d = Payload{};
  d.com = Eigen::Vector3d(0.0, 0.0, 0.1);
  EXPECT_LT((interpolate(c, d, 0.5).com - Eigen::Vector3d(0.0, 0.0, 0.05)).norm(), 1e-15);
}

TEST_F(PandaDynamics, InvalidPayloadsAreRefusedAndThePreviousOneKept) {
  ASSERT_EQ(data.set_payload(test_payload()), PayloadError::none);
  Payload bad = test_payload();
  bad.mass = -1.0;
  EXPECT_EQ(data.set_payload(bad), PayloadError::negative_mass);
  bad = test_payload();
  bad.com.x() = std::nan("");
  EXPECT_EQ(data.set_payload(bad), PayloadError::not_finite);
  bad = test_payload();
  bad.inertia(0, 1) += 0.01;
  EXPECT_EQ(data.set_payload(bad), PayloadError::inertia_not_symmetric);
  bad = test_payload();
  bad.inertia = Eigen::Vector3d(0.1, 0.01, 0.01).asDiagonal();  // 0.01 + 0.01 < 0.1
  EXPECT_EQ(data.set_payload(bad), PayloadError::inertia_not_physical);
  EXPECT_DOUBLE_EQ(data.payload().mass, test_payload().mass);
  EXPECT_STREQ(to_string(PayloadError::inertia_not_physical), "inertia_not_physical");
}

}  // namespace
