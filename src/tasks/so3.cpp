#include <ahqp/tasks/so3.hpp>

#include <cmath>

namespace ahqp::tasks {

Eigen::Vector3d log_rotation(const Eigen::Matrix3d& R) {
  // Eigen's AngleAxis conversion is robust near 0 and π (it branches on the trace) and does not
  // allocate; its angle lies in [0, π].
  const Eigen::AngleAxisd angle_axis(R);
  return angle_axis.angle() * angle_axis.axis();
}

Eigen::Matrix3d exp_rotation(const Eigen::Vector3d& omega) {
  const double angle = omega.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& X_Wd,
                                       const Eigen::Isometry3d& X_Wa) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = X_Wd.translation() - X_Wa.translation();
  e.tail<3>() = log_rotation(X_Wd.linear() * X_Wa.linear().transpose());
  return e;
}

Eigen::Isometry3d integrate_pose(const Eigen::Isometry3d& X_W, const Eigen::Matrix<double, 6, 1>& v,
                                 double dt) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = X_W.translation() + v.head<3>() * dt;
  Eigen::Matrix3d R = exp_rotation(v.tail<3>() * dt) * X_W.linear();
  // Re-orthonormalise so that ten thousand ticks of rounding do not drift off SO(3).
  out.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  return out;
}

}  // namespace ahqp::tasks
