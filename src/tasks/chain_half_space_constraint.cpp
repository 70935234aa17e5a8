#include <ahqp/robot/robot_model.hpp>
#include <ahqp/tasks/chain_half_space_constraint.hpp>

#include <limits>

namespace ahqp::tasks {

ChainHalfSpaceConstraint::ChainHalfSpaceConstraint(int n, std::vector<ChainPoint> points,
                                                   std::vector<HalfSpace> planes, double gamma,
                                                   std::string name)
    : Task(std::move(name)),
      points_(std::move(points)),
      planes_(std::move(planes)),
      gamma_(gamma),
      J_frame_(Eigen::MatrixXd::Zero(6, n)) {}

RowCounts ChainHalfSpaceConstraint::row_counts(const VariableLayout& /*layout*/) const {
  return {0, static_cast<int>(points_.size() * planes_.size()), 0};
}

void ChainHalfSpaceConstraint::write(const TickContext& context, TaskRows& rows) const {
  const int n = context.layout.n;
  rows.C.setZero();
  int r = 0;
  for (const ChainPoint& point : points_) {
    const Eigen::Isometry3d X_WF = robot::frame_pose(*context.model, *context.data, point.frame);
    robot::frame_jacobian(*context.model, *context.data, point.frame, J_frame_);
    const Eigen::Vector3d r_W = X_WF.linear() * point.offset_F;
    const Eigen::Vector3d p_W = X_WF.translation() + r_W;
    for (const HalfSpace& plane : planes_) {
      // ṗ = v_F + ω × r  ⇒  nᵀ ṗ = nᵀ J_lin q̇ + (r × n)ᵀ J_ang q̇.
      rows.C.row(r).head(n) = plane.normal.transpose() * J_frame_.topRows<3>() +
                              r_W.cross(plane.normal).transpose() * J_frame_.bottomRows<3>();
      rows.lower(r) = -std::numeric_limits<double>::infinity();
      rows.upper(r) = gamma_ * (plane.offset - plane.normal.dot(p_W)) / context.dt;
      ++r;
    }
  }
}

}  // namespace ahqp::tasks
