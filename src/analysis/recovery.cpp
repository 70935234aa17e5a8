#include <ahqp/analysis/recovery.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ahqp::analysis {

RecoveryTracker::RecoveryTracker(const robot::JointLimits& limits, int num_joints,
                                 const RecoverySettings& settings)
    : limits_(limits),
      settings_(settings),
      n_(std::min<Eigen::Index>(num_joints, limits.dq_max.size())),
      filtered_(Eigen::VectorXd::Zero(n_)),
      saturated_run_(static_cast<std::size_t>(n_), 0),
      unexcused_run_(static_cast<std::size_t>(n_), 0) {}

void RecoveryTracker::close_search(RecoveryReport& report, double rest_t, bool found) const {
  // Measured from the disturbance's last tick.
  const double time = rest_t - last_disturbed_t_;
  if (!found && time >= settings_.rest_deadline) ++report.disturbances_not_at_rest;
  report.max_time_to_rest_s = std::max(report.max_time_to_rest_s, time);
}

void RecoveryTracker::add(const RunLogSample& s) {
  const long k = ticks_++;
  if (k == 0) t_first_ = s.t;
  if (k == 1) {
    // The log's period, for the rest filter (as the first two rows give it).
    const double dt = s.t - t_first_;
    alpha_ =
        settings_.rest_filter_time > 0.0 ? std::min(1.0, dt / settings_.rest_filter_time) : 1.0;
  }
  // A disturbance: a run of ticks with |f_h| above the threshold or inside a listed window.
  bool on = s.f_h.norm() > settings_.force_threshold;
  for (const TimeWindow& w : settings_.windows) on = on || (s.t >= w.start && s.t < w.end);
  if (on && !in_disturbance_) {
    ++report_.disturbances;
    if (searching_) close_search(report_, t_prev_, false);  // the next one came first
    searching_ = false;
  }
  if (!on && in_disturbance_) {
    // The first tick after a disturbance: the rest filter starts from this tick's measurement.
    searching_ = true;
    filtered_ = s.dq.head(n_) - s.dq_d.head(n_);
    if (!filtered_.allFinite()) filtered_.setZero();
  }
  in_disturbance_ = on;
  if (on) {
    disturbed_before_ = true;
    last_disturbed_t_ = s.t;
  }
  // Excused: from a disturbance's start to recovery_time after its last tick.
  const bool excused =
      on || (disturbed_before_ && s.t <= last_disturbed_t_ + settings_.recovery_time);

  double ratio = 0.0;
  // A non-finite measurement is a sensor fault (the controller's safe state), not a speed.
  for (Eigen::Index i = 0; i < n_ && i < s.dq.size(); ++i) {
    if (limits_.dq_max(i) > 0.0 && std::isfinite(s.dq(i))) {
      ratio = std::max(ratio, std::abs(s.dq(i)) / limits_.dq_max(i));
    }
  }
  report_.peak_measured_speed_ratio = std::max(report_.peak_measured_speed_ratio, ratio);
  if (!excused)
    report_.max_measured_speed_ratio = std::max(report_.max_measured_speed_ratio, ratio);
  for (Eigen::Index i = 0; i < n_ && i < s.tau.size(); ++i) {
    const auto j = static_cast<std::size_t>(i);
    const bool at_limit =
        std::abs(s.tau(i)) >= limits_.tau_max(i) * (1.0 - settings_.saturation_tolerance);
    saturated_run_[j] = at_limit ? saturated_run_[j] + 1 : 0;
    unexcused_run_[j] = at_limit && !excused ? unexcused_run_[j] + 1 : 0;
    report_.peak_saturated_run_ticks =
        std::max(report_.peak_saturated_run_ticks, saturated_run_[j]);
    report_.max_saturated_run_ticks = std::max(report_.max_saturated_run_ticks, unexcused_run_[j]);
  }
  if (s.status.rfind("braking", 0) == 0) ++report_.braking_ticks;

  // At rest after the last disturbance: low-passed |q̇ − q̇_d| within rest_speed on every joint.
  if (searching_ && s.dq.allFinite()) {
    filtered_ += alpha_ * ((s.dq.head(n_) - s.dq_d.head(n_)) - filtered_);
    if (filtered_.cwiseAbs().maxCoeff() <= settings_.rest_speed) {
      close_search(report_, s.t, true);
      searching_ = false;
    }
  }
  t_prev_ = s.t;
}

RecoveryReport RecoveryTracker::finish() const {
  RecoveryReport report = report_;
  // Still looking when the run ended: judged over the time it had.
  if (searching_) close_search(report, t_prev_, false);
  return report;
}

RecoveryReport recovery_figures(const RunLog& log, const robot::JointLimits& limits,
                                const RecoverySettings& settings) {
  RecoveryTracker tracker(limits, log.num_joints, settings);
  for (const RunLogSample& sample : log.samples) tracker.add(sample);
  return tracker.finish();
}

}  // namespace ahqp::analysis
