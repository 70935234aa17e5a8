#include <ahqp/tasks/cartesian_half_space_constraint.hpp>
#include <ahqp/tasks/velocity_interval.hpp>

#include <algorithm>
#include <limits>

namespace ahqp::tasks {

CartesianHalfSpaceConstraint::CartesianHalfSpaceConstraint(std::vector<HalfSpace> planes,
                                                           double decel, std::string name)
    : Task(std::move(name)), planes_(std::move(planes)), decel_(decel) {}

RowCounts CartesianHalfSpaceConstraint::row_counts(const VariableLayout& layout) const {
  return {0, layout.augmented() ? static_cast<int>(planes_.size()) : 0, 0};
}

void CartesianHalfSpaceConstraint::set_plane(int index, const HalfSpace& plane) {
  planes_[static_cast<std::size_t>(index)] = plane;
}

void CartesianHalfSpaceConstraint::write(const TickContext& context, TaskRows& rows) const {
  const VariableLayout& layout = context.layout;
  if (!layout.augmented()) return;
  const Eigen::Vector3d p_d = context.X_Wd_prev.translation();
  rows.C.setZero();
  for (std::size_t k = 0; k < planes_.size(); ++k) {
    const int r = static_cast<int>(k);
    const double distance = planes_[k].offset - planes_[k].normal.dot(p_d);
    rows.C.block(r, layout.xdot_offset(), 1, 3) = planes_[k].normal.transpose();
    rows.lower(r) = -std::numeric_limits<double>::infinity();
    rows.upper(r) = distance >= 0.0 ? std::min(distance / context.dt,
                                               braking_velocity(distance, decel_, context.dt))
                                    : -braking_velocity(-distance, decel_, context.dt);
  }
}

}  // namespace ahqp::tasks
