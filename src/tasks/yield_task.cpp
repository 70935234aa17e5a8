#include <ahqp/tasks/so3.hpp>
#include <ahqp/tasks/yield_task.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ahqp::tasks {
namespace {

// Speed for a wrench norm f (docs/controller.md, "Light guidance"): the hold below the knee, the
// guidance damping above it. Continuous and increasing.
double admittance_speed(double f, double damping, double knee, double knee_speed) {
  if (knee <= 0.0 || knee_speed <= 0.0) return f / damping;
  if (f <= knee) return knee_speed * (f / knee) * (f / knee);
  return knee_speed + (f - knee) / damping;
}

}  // namespace

std::string YieldSettings::validate() const {
  std::ostringstream out;
  const auto positive = [&](double value, const char* field, const char* unit) {
    if (out.tellp() > 0) return;
    if (!(value > 0.0) || !std::isfinite(value))
      out << "yield." << field << ": " << value << ", expected a finite number > 0 " << unit;
  };
  const auto non_negative = [&](double value, const char* field, const char* unit) {
    if (out.tellp() > 0) return;
    if (!(value >= 0.0) || !std::isfinite(value))
      out << "yield." << field << ": " << value << ", expected a finite number >= 0 " << unit;
  };
  positive(damping, "damping", "N·s/m");
  non_negative(knee_force, "knee_force", "N");
  non_negative(knee_speed, "knee_speed", "m/s");
  positive(angular_damping, "angular_damping", "N·m·s/rad");
  non_negative(knee_moment, "knee_moment", "N·m");
  non_negative(knee_angular_speed, "knee_angular_speed", "rad/s");
  positive(max_speed, "max_speed", "m/s");
  positive(max_angular_speed, "max_angular_speed", "rad/s");
  positive(max_acceleration, "max_acceleration", "m/s²");
  positive(max_angular_acceleration, "max_angular_acceleration", "rad/s²");
  non_negative(filter_time, "filter_time", "s");
  positive(pseudo_inverse_damping, "pseudo_inverse_damping", "");
  return out.str();
}

void YieldTask::set_settings(const YieldSettings& settings) {
  const std::string problem = settings.validate();
  if (!problem.empty()) throw std::invalid_argument(problem);
  settings_ = settings;
}

RowCounts YieldTask::row_counts(const VariableLayout& layout) const {
  return {layout.n, 0, 0};
}

bool YieldTask::cartesian(const TickContext& context) const {
  const Eigen::Index n = context.layout.n;
  return settings_.cartesian && K_qp_.size() == n && K_qd_.size() == n && context.J.cols() == n &&
         context.J.rows() == 6;
}

void YieldTask::advance(const TickContext& c) {
  if (!cartesian(c)) return;
  const int n = c.layout.n;
  const int m = c.layout.m == 3 ? 3 : 6;
  const bool offset = offset_.size() == n;
  // The torque the joint springs and dampers hold against the outside (the static estimate of
  // the external joint torque), and J τ̂ (no n-sized temporary: real time).
  Vector6d u = Vector6d::Zero();
  for (int j = 0; j < n; ++j) {
    const double e = c.q(j) - c.q_d_prev(j) - (offset ? offset_(j) : 0.0);
    const double tau = K_qp_(j) * e + K_qd_(j) * (c.dq(j) - c.dq_d_prev(j));
    for (int r = 0; r < m; ++r) u(r) += c.J(r, j) * tau;
  }
  const double lambda2 = settings_.pseudo_inverse_damping * settings_.pseudo_inverse_damping;
  S_.setIdentity();
  S_ *= lambda2;
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      double s = 0.0;
      for (int j = 0; j < n; ++j) s += c.J(a, j) * c.J(b, j);
      S_(a, b) += s;
    }
  }
  S_factor_.compute(S_);
  const Vector6d raw = S_factor_.solve(u);
  const double alpha =
      settings_.filter_time > 0.0 ? 1.0 - std::exp(-c.dt / settings_.filter_time) : 1.0;
  if (!started_ || !wrench_.allFinite()) {
    wrench_ = raw;
    started_ = true;
  } else {
    wrench_ += alpha * (raw - wrench_);
  }
  Vector6d wanted = Vector6d::Zero();
  const double f = wrench_.head<3>().norm();
  if (f > 0.0) {
    wanted.head<3>() =
        wrench_.head<3>() *
        (admittance_speed(f, settings_.damping, settings_.knee_force, settings_.knee_speed) / f);
  }
  const double moment = wrench_.tail<3>().norm();
  if (m == 6 && moment > 0.0) {
    wanted.tail<3>() =
        wrench_.tail<3>() * (admittance_speed(moment, settings_.angular_damping,
                                              settings_.knee_moment, settings_.knee_angular_speed) /
                             moment);
  }
  // Within the speed limits (norms, direction kept).
  wanted.head<3>() = cap_norm(wanted.head<3>(), settings_.max_speed);
  wanted.tail<3>() = cap_norm(wanted.tail<3>(), settings_.max_angular_speed);
  // Within the acceleration limits, from the tool velocity the last command asked for (J q̇_d of
  // the previous tick), not from this task's own last value: while the stack fades the task in,
  // or when a higher level holds the tool, the command lags v(F̂), and a velocity ramped on
  // regardless would be released in one step when the fade ends (norms, direction kept).
  Vector6d commanded = Vector6d::Zero();
  for (int j = 0; j < n; ++j) {
    for (int r = 0; r < m; ++r) commanded(r) += c.J(r, j) * c.dq_d_prev(j);
  }
  const Vector6d change = wanted - commanded;
  velocity_.head<3>() =
      commanded.head<3>() + cap_norm(change.head<3>(), settings_.max_acceleration * c.dt);
  velocity_.tail<3>() =
      commanded.tail<3>() + cap_norm(change.tail<3>(), settings_.max_angular_acceleration * c.dt);
}

void YieldTask::write(const TickContext& context, TaskRows& rows) const {
  const double dt = context.dt;
  const int n = context.layout.n;
  rows.A.setZero();
  rows.A.leftCols(n).diagonal().setConstant(dt);
  // e = K_y (q − o − q_d(t−Δt)): the whole row without the admittance, its null space with it.
  rows.b = K_y_ * (context.q - context.q_d_prev);
  if (offset_.size() == rows.b.size()) rows.b -= K_y_ * offset_;
  if (cartesian(context) && started_) {
    const int m = context.layout.m == 3 ? 3 : 6;
    Vector6d w = velocity_;
    for (int r = 0; r < m; ++r) {
      double s = 0.0;
      for (int j = 0; j < n; ++j) s += context.J(r, j) * rows.b(j);
      w(r) -= s;
    }
    const Vector6d z = S_factor_.solve(w);
    for (int j = 0; j < n; ++j) {
      double s = 0.0;
      for (int r = 0; r < m; ++r) s += context.J(r, j) * z(r);
      rows.b(j) += s;
    }
  }
  rows.b *= dt;
}

}  // namespace ahqp::tasks
