#include <ahqp/analysis/limit_checker.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ahqp::analysis {

namespace {

constexpr double kNonFiniteExcess = std::numeric_limits<double>::max();

class Recorder {
 public:
  Recorder(LimitCheckReport& report, const LimitCheckSettings& settings)
      : report_(report), settings_(settings) {}

  /// |value| <= limit, symmetric.
  void symmetric(int tick, int joint, const char* quantity, double value, double limit) {
    if (!std::isfinite(value)) return record(tick, joint, quantity, value, limit, kNonFiniteExcess);
    const double excess = (std::abs(value) - limit) / limit;
    if (excess > settings_.relative_tolerance) record(tick, joint, quantity, value, limit, excess);
  }

  /// lower <= value <= upper; the excess is relative to the range.
  void range(int tick, int joint, const char* quantity, double value, double lower, double upper) {
    if (!std::isfinite(value)) return record(tick, joint, quantity, value, upper, kNonFiniteExcess);
    const double width = std::max(upper - lower, std::numeric_limits<double>::min());
    if (value > upper && (value - upper) / width > settings_.relative_tolerance) {
      record(tick, joint, quantity, value, upper, (value - upper) / width);
    } else if (value < lower && (lower - value) / width > settings_.relative_tolerance) {
      record(tick, joint, quantity, value, lower, (lower - value) / width);
    }
  }

 private:
  void record(int tick, int joint, const char* quantity, double value, double limit,
              double excess) {
    ++report_.violation_count;
    report_.max_excess = std::max(report_.max_excess, excess);
    if (static_cast<int>(report_.violations.size()) < settings_.max_reported) {
      report_.violations.push_back({tick, joint, quantity, value, limit, excess});
    }
  }

  LimitCheckReport& report_;
  const LimitCheckSettings& settings_;
};

bool has_flag(const std::string& status, const char* flag) {
  return status.find(flag) != std::string::npos;
}

void require_size(const Eigen::VectorXd& v, int n, const char* what) {
  if (v.size() != n)
    throw std::invalid_argument(std::string("check_limits: ") + what + " has " +
                                std::to_string(v.size()) + " entries, the log has " +
                                std::to_string(n) + " joints");
}

}  // namespace

LimitChecker::LimitChecker(const robot::JointLimits& limits, int num_joints,
                           const LimitCheckSettings& settings)
    : limits_(limits), settings_(settings), n_(num_joints) {
  const int n = n_;
  require_size(limits.q_min, n, "q_min");
  require_size(limits.q_max, n, "q_max");
  require_size(limits.dq_max, n, "dq_max");
  require_size(limits.ddq_max, n, "ddq_max");
  require_size(limits.dddq_max, n, "dddq_max");
  require_size(limits.tau_max, n, "tau_max");
  require_size(limits.dtau_max, n, "dtau_max");
  first_.q = first_.dq = first_.q_d = first_.dq_d = first_.tau = Eigen::VectorXd::Zero(n);
  first_.status.reserve(64);
  dq_d_prev_ = tau_prev_ = ddq_prev_ = ddq_ = Eigen::VectorXd::Zero(n);
  // Room for the usual report up front (max_reported may be "every one": 1 << 30).
  const auto room = static_cast<std::size_t>(std::clamp(settings.max_reported, 0, 1000));
  report_.violations.reserve(room);
  report_.measured_beyond_range.reserve(room);
}

void LimitChecker::add(const RunLogSample& s) {
  if (ticks_ == 0) {
    // The first row's period comes from the second row: it is checked when that arrives.
    first_.t = s.t;
    first_.q = s.q;
    first_.dq = s.dq;
    first_.q_d = s.q_d;
    first_.dq_d = s.dq_d;
    first_.tau = s.tau;
    first_.xdot_d = s.xdot_d;
    first_.status = s.status;
    ++ticks_;
    return;
  }
  if (ticks_ == 1) process(0, first_, s.t - first_.t);
  process(ticks_, s, s.t - t_prev_);
  ++ticks_;
}

const LimitCheckReport& LimitChecker::finish() {
  if (ticks_ == 1 && !finished_) process(0, first_, 0.0);
  finished_ = true;
  report_.ticks = static_cast<int>(ticks_);
  return report_;
}

void LimitChecker::process(long tick, const RunLogSample& s, double dt) {
  const int n = n_;
  const int k = static_cast<int>(tick);
  const robot::JointLimits& limits = limits_;
  const LimitCheckSettings& settings = settings_;
  LimitCheckReport& report = report_;
  Recorder recorder(report, settings);
  const double tol = settings.relative_tolerance;
  const bool has_prev = tick > 0;
  const bool have_dt = std::isfinite(dt) && dt > 0.0;

  bool saturated = has_flag(s.status, "tau_saturated");
  bool rate_limited = has_flag(s.status, "rate_limited");
  ddq_.setZero();
  Eigen::VectorXd& ddq = ddq_;
  bool position_out = false;
  const auto measured = [&](int joint, const char* quantity, double value, double limit,
                            double excess) {
    if (static_cast<int>(report.measured_beyond_range.size()) < settings.max_reported) {
      report.measured_beyond_range.push_back({k, joint, quantity, value, limit, excess});
    }
  };
  for (int i = 0; i < n; ++i) {
    const double width = std::max(limits.q_max[i] - limits.q_min[i], 1e-300);
    if (!std::isfinite(s.q[i])) {
      position_out = true;
      measured(i, "q", s.q[i], limits.q_max[i], kNonFiniteExcess);
    } else if (s.q[i] > limits.q_max[i] || s.q[i] < limits.q_min[i]) {
      position_out = true;
      const double bound = s.q[i] > limits.q_max[i] ? limits.q_max[i] : limits.q_min[i];
      measured(i, "q", s.q[i], bound, std::abs(s.q[i] - bound) / width);
    }
    if (!(std::abs(s.dq[i]) <= limits.dq_max[i])) {
      measured(i, "dq", s.dq[i], limits.dq_max[i],
               std::isfinite(s.dq[i]) ? (std::abs(s.dq[i]) - limits.dq_max[i]) / limits.dq_max[i]
                                      : kNonFiniteExcess);
    }
    recorder.range(k, i, "q_d", s.q_d[i], limits.q_min[i], limits.q_max[i]);
    recorder.symmetric(k, i, "dq_d", s.dq_d[i], limits.dq_max[i]);
    recorder.symmetric(k, i, "tau", s.tau[i], limits.tau_max[i]);
    if (std::abs(s.tau[i]) >= limits.tau_max[i] * (1.0 - tol)) saturated = true;
    if (std::abs(s.dq[i]) > limits.dq_max[i]) ++report.measured_velocity_over_limit_ticks;

    const bool checks_rates = have_dt && (has_prev || settings.at_rest_before_start);
    if (checks_rates) {
      const double dq_before = has_prev ? dq_d_prev_[i] : 0.0;
      ddq[i] = (s.dq_d[i] - dq_before) / dt;
      recorder.symmetric(k, i, "ddq_d", ddq[i], limits.ddq_max[i]);
      if (k > 1 || settings.at_rest_before_start) {
        recorder.symmetric(k, i, "dddq_d", (ddq[i] - ddq_prev_[i]) / dt, limits.dddq_max[i]);
      }
    }
    if (has_prev && have_dt) {
      const double dtau = (s.tau[i] - tau_prev_[i]) / dt;
      recorder.symmetric(k, i, "dtau", dtau, limits.dtau_max[i]);
      if (std::abs(dtau) >= limits.dtau_max[i] * (1.0 - tol)) rate_limited = true;
    }
  }
  ddq_prev_ = ddq;
  dq_d_prev_ = s.dq_d;
  tau_prev_ = s.tau;
  t_prev_ = s.t;
  // The Cartesian references must be finite whether or not the model states tool limits (a NaN
  // in x_d or ẋ_d is a violation; the range is unbounded, so only non-finite values count).
  constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 7; ++c) recorder.range(k, -1, "x_d", s.x_d[c], -kUnbounded, kUnbounded);
  for (int c = 0; c < 6; ++c) recorder.range(k, -1, "xdot_d", s.xdot_d[c], -kUnbounded, kUnbounded);
  if (limits.tool_linear_velocity_max > 0.0) {
    recorder.symmetric(k, -1, "xdot_d_linear", s.xdot_d.head<3>().norm(),
                       limits.tool_linear_velocity_max);
  }
  if (limits.tool_angular_velocity_max > 0.0) {
    recorder.symmetric(k, -1, "xdot_d_angular", s.xdot_d.tail<3>().norm(),
                       limits.tool_angular_velocity_max);
  }
  report.measured_position_out_of_range_ticks += position_out ? 1 : 0;
  report.tau_saturated_ticks += saturated ? 1 : 0;
  report.rate_limited_ticks += rate_limited ? 1 : 0;
}

LimitCheckReport check_limits(const RunLog& log, const robot::JointLimits& limits,
                              const LimitCheckSettings& settings) {
  LimitChecker checker(limits, log.num_joints, settings);
  for (const RunLogSample& s : log.samples) checker.add(s);
  return checker.finish();
}

}  // namespace ahqp::analysis
