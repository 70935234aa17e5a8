#include <ahqp/controller/cartesian_stiffness.hpp>
#include <ahqp/solver/hlsp_solver.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace ahqp::controller {
namespace {

Eigen::VectorXd or_constant(const Eigen::VectorXd& v, int n, double value, const char* what) {
  if (v.size() == 0) return Eigen::VectorXd::Constant(n, value);
  if (v.size() != n) {
    throw std::invalid_argument(std::string("fit_joint_stiffness: ") + what + " has " +
                                std::to_string(v.size()) + " entries, expected " +
                                std::to_string(n));
  }
  return v;
}

std::string joint_list(const std::vector<int>& joints) {
  std::string s;
  for (int j : joints) s += (s.empty() ? "" : ", ") + std::to_string(j + 1);
  return s;
}

}  // namespace

JointStiffnessFit fit_joint_stiffness(const std::vector<Eigen::MatrixXd>& Js,
                                      const Eigen::MatrixXd& K_x,
                                      const JointStiffnessFitSettings& settings) {
  if (Js.empty()) throw std::invalid_argument("fit_joint_stiffness: no pose");
  const int r = static_cast<int>(K_x.rows());
  const int n = static_cast<int>(Js.front().cols());
  if (K_x.cols() != r || r == 0) {
    throw std::invalid_argument("fit_joint_stiffness: K_x is not square");
  }
  for (const Eigen::MatrixXd& J : Js) {
    if (J.rows() != r || J.cols() != n) {
      throw std::invalid_argument("fit_joint_stiffness: a Jacobian is not " + std::to_string(r) +
                                  " x " + std::to_string(n));
    }
  }
  const Eigen::VectorXd K_min = or_constant(settings.K_min, n, 0.0, "K_min");
  const Eigen::VectorXd K_max = or_constant(settings.K_max, n, kFitJointStiffnessMax, "K_max");
  for (int i = 0; i < n; ++i) {
    if (!(K_min(i) >= 0.0) || !(K_max(i) > 0.0) || !(K_min(i) <= K_max(i)) ||
        !std::isfinite(K_max(i))) {
      throw std::invalid_argument("fit_joint_stiffness: joint " + std::to_string(i + 1) +
                                  ": expected 0 <= K_min <= K_max < inf");
    }
  }
  // W = K_x^½ (symmetric), so that W J C Jᵀ W ≈ I is unit-free.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (K_x + K_x.transpose()));
  if (eigen.info() != Eigen::Success || !(eigen.eigenvalues().minCoeff() > 0.0)) {
    throw std::invalid_argument("fit_joint_stiffness: K_x is not symmetric positive definite");
  }
  const Eigen::MatrixXd W = eigen.eigenvectors() * eigen.eigenvalues().cwiseSqrt().asDiagonal() *
                            eigen.eigenvectors().transpose();
  const int entries = r * (r + 1) / 2;
  const int poses = static_cast<int>(Js.size());

  solver::HlspCapacity capacity;
  capacity.num_variables = n;
  capacity.levels = {{0, 0, n}, {entries * poses, 0, 0}, {n, 0, 0}};
  solver::HlspProblem problem(capacity);
  solver::HlspLevel& bounds = problem.level(0);
  bounds.resize(0, 0, n);
  for (int i = 0; i < n; ++i) {
    bounds.bound_index()(i) = i;
    bounds.bound_coefficient()(i) = 1.0;
    bounds.bound_lower()(i) = 1.0 / K_max(i);
    bounds.bound_upper()(i) =
        K_min(i) > 0.0 ? 1.0 / K_min(i) : std::numeric_limits<double>::infinity();
  }
  solver::HlspLevel& fit = problem.level(1);
  fit.resize(entries * poses, 0, 0);
  int row = 0;
  for (const Eigen::MatrixXd& J : Js) {
    const Eigen::MatrixXd WJ = W * J;
    for (int a = 0; a < r; ++a) {
      for (int b = a; b < r; ++b, ++row) {
        const double weight = a == b ? 1.0 : std::sqrt(2.0);
        for (int i = 0; i < n; ++i) fit.A()(row, i) = weight * WJ(a, i) * WJ(b, i);
        fit.b()(row) = a == b ? 1.0 : 0.0;
      }
    }
  }
  // The joints level 1 leaves free: their default compliance (relative), else the smallest.
  solver::HlspLevel& rest = problem.level(2);
  rest.resize(n, 0, 0);
  rest.A().setZero();
  for (int i = 0; i < n; ++i) {
    if (settings.K_default.size() == n) {
      const double c_default =
          1.0 / std::clamp(settings.K_default(i), std::max(K_min(i), 1e-9), K_max(i));
      rest.A()(i, i) = 1.0 / c_default;
      rest.b()(i) = 1.0;
    } else {
      rest.A()(i, i) = K_max(i);  // ‖c‖ minimal, scaled like level 1
      rest.b()(i) = 0.0;
    }
  }
  if (settings.K_default.size() != 0 && settings.K_default.size() != n) {
    throw std::invalid_argument("fit_joint_stiffness: K_default has " +
                                std::to_string(settings.K_default.size()) + " entries, expected " +
                                std::to_string(n));
  }

  solver::HlspSolver solver(capacity);
  const solver::HlspResult& result = solver.solve(problem);
  JointStiffnessFit out;
  out.K_qp.resize(n);
  for (int i = 0; i < n; ++i) {
    // Inside the bounds whatever the solver's last digits.
    const double c =
        std::clamp(result.x(i), 1.0 / K_max(i), K_min(i) > 0.0 ? 1.0 / K_min(i) : 1.0 / 1e-9);
    out.K_qp(i) = std::clamp(1.0 / c, K_min(i), K_max(i));
    if (out.K_qp(i) >= K_max(i) * (1.0 - 1e-9)) out.at_upper_bound.push_back(i);
    if (K_min(i) > 0.0 && out.K_qp(i) <= K_min(i) * (1.0 + 1e-9)) out.at_lower_bound.push_back(i);
  }
  const Eigen::MatrixXd C_x = K_x.llt().solve(Eigen::MatrixXd::Identity(r, r));
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(r, r);
  for (int p = 0; p < poses; ++p) {
    const Eigen::MatrixXd& J = Js[static_cast<std::size_t>(p)];
    const Eigen::MatrixXd C = J * out.K_qp.cwiseInverse().asDiagonal() * J.transpose();
    const double relative = (W * C * W - I).norm() / std::sqrt(static_cast<double>(r));
    out.pose_relative_residual.push_back(relative);
    if (p == 0 || relative > out.relative_residual) {
      out.relative_residual = relative;
      out.worst_pose = p;
      out.residual = (C - C_x).norm();
    }
  }
  out.ok = out.relative_residual <= settings.max_relative_residual;
  if (!out.ok) {
    char text[160];
    std::snprintf(text, sizeof(text),
                  "the Cartesian stiffness is not realisable by a diagonal joint stiffness within "
                  "the bounds: relative residual %.3g at pose %d (of %d), above %.3g",
                  out.relative_residual, out.worst_pose + 1, poses, settings.max_relative_residual);
    out.message = text;
    if (!out.at_upper_bound.empty()) {
      out.message += "; joints at the upper bound K_max: " + joint_list(out.at_upper_bound);
    }
    if (!out.at_lower_bound.empty()) {
      out.message += "; joints at the lower bound K_min: " + joint_list(out.at_lower_bound);
    }
  }
  return out;
}

JointStiffnessFit fit_joint_stiffness(const Eigen::MatrixXd& J, const Eigen::MatrixXd& K_x,
                                      const JointStiffnessFitSettings& settings) {
  return fit_joint_stiffness(std::vector<Eigen::MatrixXd>{J}, K_x, settings);
}

JointStiffnessFit fit_joint_gains(const robot::RobotModel& model,
                                  const std::vector<Eigen::VectorXd>& poses,
                                  const Eigen::MatrixXd& K_x,
                                  const JointStiffnessFitSettings& settings) {
  const int n = model.num_joints();
  const int r = static_cast<int>(K_x.rows());
  if ((r != 3 && r != 6) || K_x.cols() != r) {
    throw std::invalid_argument("fit_joint_gains: K_x must be 3 x 3 (position) or 6 x 6 (pose)");
  }
  if (poses.empty()) throw std::invalid_argument("fit_joint_gains: no pose");
  robot::RobotData data(model);
  std::vector<Eigen::MatrixXd> Js;
  Eigen::VectorXd H_mean = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd J(6, n);
  for (std::size_t p = 0; p < poses.size(); ++p) {
    if (poses[p].size() != n || !poses[p].allFinite()) {
      throw std::invalid_argument("fit_joint_gains: pose " + std::to_string(p + 1) + " has " +
                                  std::to_string(poses[p].size()) +
                                  " entries or a non-finite one, expected " + std::to_string(n));
    }
    robot::update(model, data, poses[p], Eigen::VectorXd::Zero(n));
    robot::frame_jacobian(model, data, model.tool_frame(), J);
    Js.push_back(J.topRows(r));
    H_mean += robot::mass_matrix(data).diagonal();
  }
  H_mean /= static_cast<double>(poses.size());
  JointStiffnessFit out = fit_joint_stiffness(Js, K_x, settings);
  if (settings.damping_ratio > 0.0) {
    const Eigen::VectorXd D_max = or_constant(settings.D_max, n, kFitJointDampingMax, "D_max");
    out.K_qd.resize(n);
    for (int i = 0; i < n; ++i) {
      const double D = 2.0 * settings.damping_ratio * std::sqrt(out.K_qp(i) * H_mean(i));
      out.K_qd(i) = std::min(D, D_max(i));
      if (D > D_max(i)) out.damping_clamped.push_back(i);
    }
  }
  return out;
}

}  // namespace ahqp::controller
