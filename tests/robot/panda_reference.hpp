// An independent Panda reference for the robot-model tests: the published parameters
// (../shared/reference/panda-parameters.md, tables 1, 2, 5, 7) and the test's own forward
// kinematics, Jacobians and energies. Nothing here calls MuJoCo or the library.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace panda_reference {

constexpr int kJoints = 7;
constexpr double kPi = std::numbers::pi;

/// The model under test (AHQP_SOURCE_DIR is set by tests/robot/CMakeLists.txt).
inline const std::string kPandaFile = std::string(AHQP_SOURCE_DIR) + "/models/panda/panda.xml";

inline Eigen::VectorXd zero_velocity() {
  return Eigen::VectorXd::Zero(kJoints);
}

// Table 1: Craig / modified DH, row i = RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
struct DhRow {
  double a, d, alpha;
};
constexpr std::array<DhRow, kJoints> kDh = {{{0.0, 0.333, 0.0},
                                             {0.0, 0.0, -kPi / 2},
                                             {0.0, 0.316, kPi / 2},
                                             {0.0825, 0.0, kPi / 2},
                                             {-0.0825, 0.384, -kPi / 2},
                                             {0.0, 0.0, kPi / 2},
                                             {0.088, 0.0, kPi / 2}}};
constexpr double kFlangeD = 0.107;     // table 1, flange row
constexpr double kHandYaw = -kPi / 4;  // table 7: hand = flange rotated -pi/4 about z
constexpr double kTcpOffset = 0.1034;  // table 7: TCP = hand + (0, 0, 0.1034)

// Table 2.
constexpr std::array<double, kJoints> kQMin = {-2.8973, -1.7628, -2.8973, -3.0718,
                                               -2.8973, -0.0175, -2.8973};
constexpr std::array<double, kJoints> kQMax = {2.8973, 1.7628, 2.8973, -0.0698,
                                               2.8973, 3.7525, 2.8973};

// The model file's simulation choice (models/panda/README.md): armature on every joint.
constexpr double kArmature = 0.1;
constexpr double kGravity = 9.81;

inline Eigen::Isometry3d rot_x(double angle) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()));
}
inline Eigen::Isometry3d rot_z(double angle) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
}
inline Eigen::Isometry3d trans_x(double x) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, 0.0, 0.0));
}
inline Eigen::Isometry3d trans_z(double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, z));
}

/// Frames in W: link[0] = base, link[1..7] = link frames (joint i turns about z of link[i]),
/// then flange (link8), hand and TCP.
struct Frames {
  std::array<Eigen::Isometry3d, kJoints + 1> link;
  Eigen::Isometry3d flange, hand, tcp;
};

inline Frames forward_kinematics(const Eigen::VectorXd& q) {
  Frames f;
  f.link[0] = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kJoints; ++i) {
    const DhRow& row = kDh[static_cast<std::size_t>(i)];
    f.link[i + 1] = f.link[i] * rot_x(row.alpha) * trans_x(row.a) * rot_z(q(i)) * trans_z(row.d);
  }
  f.flange = f.link[kJoints] * trans_z(kFlangeD);
  f.hand = f.flange * rot_z(kHandYaw);
  f.tcp = f.hand * trans_z(kTcpOffset);
  return f;
}

/// Geometric Jacobian (6 × 7, linear over angular, W) of a point p_W moving with link `link`.
inline Eigen::Matrix<double, 6, kJoints> point_jacobian(const Frames& f, int link,
                                                        const Eigen::Vector3d& p_W) {
  Eigen::Matrix<double, 6, kJoints> J = Eigen::Matrix<double, 6, kJoints>::Zero();
  for (int j = 0; j < link && j < kJoints; ++j) {
    const Eigen::Vector3d z = f.link[j + 1].linear().col(2);
    const Eigen::Vector3d o = f.link[j + 1].translation();
    J.block<3, 1>(0, j) = z.cross(p_W - o);
    J.block<3, 1>(3, j) = z;
  }
  return J;
}

struct Inertial {
  double mass;
  Eigen::Vector3d com;      // in the body frame
  Eigen::Matrix3d inertia;  // about the COM, body axes
};

inline Inertial inertial(double mass, Eigen::Vector3d com, double ixx, double iyy, double izz,
                         double ixy, double ixz, double iyz) {
  Eigen::Matrix3d I;
  I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return {mass, com, I};
}

/// Table 5 (franka_ros inertial.yaml = Gaz et al. 2019), links 1..7, link frames.
inline const std::array<Inertial, kJoints>& link_inertials() {
  static const std::array<Inertial, kJoints> table = {
      inertial(4.970684, {0.003875, 0.002081, -0.04762}, 0.70337, 0.70661, 0.0091170, -0.00013900,
               0.0067720, 0.019169),
      inertial(0.646926, {-0.003141, -0.02872, 0.003495}, 0.0079620, 2.8110e-02, 2.5995e-02,
               -3.9250e-03, 1.0254e-02, 7.0400e-04),
      inertial(3.228604, {2.7518e-02, 3.9252e-02, -6.6502e-02}, 3.7242e-02, 3.6155e-02, 1.0830e-02,
               -4.7610e-03, -1.1396e-02, -1.2805e-02),
      inertial(3.587895, {-5.317e-02, 1.04419e-01, 2.7454e-02}, 2.5853e-02, 1.9552e-02, 2.8323e-02,
               7.7960e-03, -1.3320e-03, 8.6410e-03),
      inertial(1.225946, {-1.1953e-02, 4.1065e-02, -3.8437e-02}, 3.5549e-02, 2.9474e-02, 8.6270e-03,
               -2.1170e-03, -4.0370e-03, 2.2900e-04),
      inertial(1.666555, {6.0149e-02, -1.4117e-02, -1.0517e-02}, 1.9640e-03, 4.3540e-03, 5.4330e-03,
               1.0900e-04, -1.1580e-03, 3.4100e-04),
      inertial(0.735522, {1.0517e-02, -4.252e-03, 6.1597e-02}, 1.2516e-02, 1.0027e-02, 4.8150e-03,
               -4.2800e-04, -1.1960e-03, -7.4100e-04)};
  return table;
}

/// Table 7 (franka_ros), in the hand frame.
inline Inertial hand_inertial() {
  return inertial(0.73, {-0.01, 0.0, 0.03}, 0.001, 0.0025, 0.0017, 0.0, 0.0, 0.0);
}

/// Calls body(frame X_WB, inertial, index of the link it moves with) for links 1..7 and the hand.
template <typename Body>
void for_each_body(const Frames& f, Body&& body) {
  for (int i = 0; i < kJoints; ++i) body(f.link[i + 1], link_inertials()[i], i + 1);
  body(f.hand, hand_inertial(), kJoints);
}

/// Kinetic energy T(q, q̇) = Σ ½ (m v_c² + ωᵀ R I Rᵀ ω) + ½ Σ armature q̇².
inline double kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  const Frames f = forward_kinematics(q);
  double energy = 0.5 * kArmature * dq.squaredNorm();
  for_each_body(f, [&](const Eigen::Isometry3d& X_WB, const Inertial& b, int link) {
    const Eigen::Vector3d com_W = X_WB * b.com;
    const Eigen::Matrix<double, 6, 1> twist = point_jacobian(f, link, com_W) * dq;
    const Eigen::Vector3d v = twist.head<3>(), w = twist.tail<3>();
    const Eigen::Matrix3d I_W = X_WB.linear() * b.inertia * X_WB.linear().transpose();
    energy += 0.5 * (b.mass * v.squaredNorm() + w.dot(I_W * w));
  });
  return energy;
}

/// H(q) as the Hessian of T in q̇ (T is quadratic): H_ii = 2 T(e_i),
/// H_ij = T(e_i + e_j) − T(e_i) − T(e_j).
inline Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q) {
  Eigen::MatrixXd H(kJoints, kJoints);
  const auto e = [](int i) { return Eigen::VectorXd::Unit(kJoints, i); };
  for (int i = 0; i < kJoints; ++i) {
    for (int j = 0; j < kJoints; ++j) {
      H(i, j) = i == j ? 2.0 * kinetic_energy(q, e(i))
                       : kinetic_energy(q, e(i) + e(j)) - kinetic_energy(q, e(i)) -
                             kinetic_energy(q, e(j));
    }
  }
  return H;
}

/// Potential energy V(q) = −Σ m gᵀ p_com with g = (0, 0, −9.81).
inline double potential_energy(const Eigen::VectorXd& q) {
  double energy = 0.0;
  for_each_body(forward_kinematics(q), [&](const Eigen::Isometry3d& X_WB, const Inertial& b, int) {
    energy += b.mass * kGravity * (X_WB * b.com).z();
  });
  return energy;
}

/// Central finite-difference gradient of a scalar function of q.
template <typename Function>
Eigen::VectorXd gradient(Function&& function, const Eigen::VectorXd& q, double h) {
  Eigen::VectorXd g(q.size());
  for (int i = 0; i < q.size(); ++i) {
    Eigen::VectorXd plus = q, minus = q;
    plus(i) += h;
    minus(i) -= h;
    g(i) = (function(plus) - function(minus)) / (2.0 * h);
  }
  return g;
}

/// Uniform random configuration inside the table-2 range, `margin` rad away from each limit.
inline Eigen::VectorXd random_configuration(std::mt19937& rng, double margin = 0.0) {
  Eigen::VectorXd q(kJoints);
  for (int i = 0; i < kJoints; ++i) {
    std::uniform_real_distribution<double> uniform(kQMin[i] + margin, kQMax[i] - margin);
    q(i) = uniform(rng);
  }
  return q;
}

inline Eigen::VectorXd ready_pose() {
  Eigen::VectorXd q(kJoints);
  q << 0.0, -kPi / 4, 0.0, -3 * kPi / 4, 0.0, kPi / 2, kPi / 4;
  return q;
}

/// Rotation vector of R (angle · axis), accurate near the identity.
inline Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(R).normalized());
  return aa.angle() * aa.axis();
}

}  // namespace panda_reference
