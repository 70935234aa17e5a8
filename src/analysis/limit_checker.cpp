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

LimitCheckReport check_limits(const RunLog& log, const robot::JointLimits& limits,
                              const LimitCheckSettings& settings) {
  const int n = log.num_joints;
  require_size(limits.q_min, n, "q_min");
  require_size(limits.q_max, n, "q_max");
  require_size(limits.dq_max, n, "dq_max");
  require_size(limits.ddq_max, n, "ddq_max");
  require_size(limits.dddq_max, n, "dddq_max");
  require_size(limits.tau_max, n, "tau_max");
  require_size(limits.dtau_max, n, "dtau_max");

  LimitCheckReport report;
  report.ticks = static_cast<int>(log.samples.size());
  Recorder recorder(report, settings);
  const double tol = settings.relative_tolerance;

  Eigen::VectorXd ddq_prev = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < report.ticks; ++k) {
    const RunLogSample& s = log.samples[static_cast<std::size_t>(k)];
    const RunLogSample* prev = k > 0 ? &log.samples[static_cast<std::size_t>(k - 1)] : nullptr;
    // The period of this tick: from the previous row, or the next one for the first row.
    double dt = 0.0;
    if (prev) {
      dt = s.t - prev->t;
    } else if (report.ticks > 1) {
      dt = log.samples[1].t - s.t;
    }
    const bool have_dt = std::isfinite(dt) && dt > 0.0;

    bool saturated = has_flag(s.status, "tau_saturated");
    bool rate_limited = has_flag(s.status, "rate_limited");
    Eigen::VectorXd ddq = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {
      recorder.range(k, i, "q_d", s.q_d[i], limits.q_min[i], limits.q_max[i]);
      recorder.symmetric(k, i, "dq_d", s.dq_d[i], limits.dq_max[i]);
      recorder.symmetric(k, i, "tau", s.tau[i], limits.tau_max[i]);
      if (std::abs(s.tau[i]) >= limits.tau_max[i] * (1.0 - tol)) saturated = true;
      if (std::abs(s.dq[i]) > limits.dq_max[i]) ++report.measured_velocity_over_limit_ticks;

      const bool checks_rates = have_dt && (prev || settings.at_rest_before_start);
      if (checks_rates) {
        const double dq_before = prev ? prev->dq_d[i] : 0.0;
        ddq[i] = (s.dq_d[i] - dq_before) / dt;
        recorder.symmetric(k, i, "ddq_d", ddq[i], limits.ddq_max[i]);
        if (k > 1 || settings.at_rest_before_start) {
          recorder.symmetric(k, i, "dddq_d", (ddq[i] - ddq_prev[i]) / dt, limits.dddq_max[i]);
        }
      }
      if (prev && have_dt) {
        const double dtau = (s.tau[i] - prev->tau[i]) / dt;
        recorder.symmetric(k, i, "dtau", dtau, limits.dtau_max[i]);
        if (std::abs(dtau) >= limits.dtau_max[i] * (1.0 - tol)) rate_limited = true;
      }
    }
    ddq_prev = ddq;
    if (limits.tool_linear_velocity_max > 0.0) {
      recorder.symmetric(k, -1, "xdot_d_linear", s.xdot_d.head<3>().norm(),
                         limits.tool_linear_velocity_max);
    }
    if (limits.tool_angular_velocity_max > 0.0) {
      recorder.symmetric(k, -1, "xdot_d_angular", s.xdot_d.tail<3>().norm(),
                         limits.tool_angular_velocity_max);
    }
    report.tau_saturated_ticks += saturated ? 1 : 0;
    report.rate_limited_ticks += rate_limited ? 1 : 0;
  }
  return report;
}

}  // namespace ahqp::analysis
