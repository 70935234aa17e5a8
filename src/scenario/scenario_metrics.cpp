#include <ahqp/analysis/limit_checker.hpp>
#include <ahqp/analysis/recovery.hpp>
#include <ahqp/scenario/scenario_metrics.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ahqp::scenario {
namespace {

using Json = nlohmann::ordered_json;

// Samples of a run by time (the log's t, one row per tick).
class Series {
 public:
  explicit Series(const RunResult& run) : run_(run), samples_(run.log.samples) {}

  long size() const { return static_cast<long>(samples_.size()); }
  bool empty() const { return samples_.empty(); }
  double dt() const { return size() > 1 ? samples_[1].t - samples_[0].t : 1e-3; }
  /// Index of the first sample at or after t (clamped to the run).
  long at(double t) const {
    if (empty()) return 0;
    const long k = static_cast<long>(std::ceil((t - samples_.front().t) / dt() - 1e-6));
    return std::clamp(k, 0L, size() - 1);
  }
  /// The true tool position (plant), see RunResult::tool_position.
  Eigen::Vector3d position(long k) const { return run_.tool_position[static_cast<std::size_t>(k)]; }
  Eigen::Vector3d reference(long k) const { return samples_[k].x_d.head<3>(); }
  double force(long k) const { return samples_[k].f_h.norm(); }
  double tau_dev(long k) const { return run_.tau_dev[static_cast<std::size_t>(k)]; }

  template <typename F>
  double max_over(long from, long to, F f) const {
    double best = 0.0;
    for (long k = from; k < to; ++k) best = std::max(best, f(k));
    return best;
  }
  template <typename F>
  double mean_over(long from, long to, F f) const {
    if (to <= from) return 0.0;
    double sum = 0.0;
    for (long k = from; k < to; ++k) sum += f(k);
    return sum / static_cast<double>(to - from);
  }

 private:
  const RunResult& run_;
  const std::vector<analysis::RunLogSample>& samples_;
};

Json vector_json(const Eigen::Vector3d& v) {
  return Json::array({v.x(), v.y(), v.z()});
}

// Issue 12 / 11.2 (helper interaction): figures of the interaction and of the reference's
// immunity to measurement noise.

// End of the run's first held stretch (s): before the first target event, grasp, person or
// steady pull (a disturbance longer than a short push); short pushes belong to it (they return).
double held_until(const Scenario& scenario, double end) {
  double t = end;
  if (scenario.initial_target) t = 0.0;
  for (const TargetEvent& e : scenario.target_events) t = std::min(t, e.t);
  for (const GraspEvent& e : scenario.grasps) t = std::min(t, e.t);
  if (scenario.human) t = std::min(t, scenario.human->grasp_time);
  for (const sim::ForceImpulse& f : scenario.disturbances) {
    if (f.duration > 0.15 + 1e-9) t = std::min(t, f.start_time);
  }
  return std::max(0.0, t);
}

void interaction_metrics(const Scenario& scenario, const RunResult& run, Json& m) {
  const std::vector<analysis::RunLogSample>& samples = run.log.samples;
  // The largest range (max − min) of a measured joint position: over the run, and over the held
  // stretch at its start (where the null space must not wander, issue 11.2).
  auto wander = [&](double until) {
    if (samples.empty()) return 0.0;
    Eigen::VectorXd lo = samples.front().q, hi = samples.front().q;
    for (const analysis::RunLogSample& sample : samples) {
      if (sample.t > until) break;
      lo = lo.cwiseMin(sample.q);
      hi = hi.cwiseMax(sample.q);
    }
    return (hi - lo).maxCoeff();
  };
  const double end = samples.empty() ? 0.0 : samples.back().t;
  const double held = held_until(scenario, end);
  m["joint_wander_rad"] = wander(end);
  m["held_window_s"] = held;
  m["held_joint_wander_rad"] = wander(held);
  // Issue 12.6: the largest one-tick jump of ẋ_d (linear, m/s) and of q̇_d (rad/s) in the tick of
  // a switch and the two after it: the change of the reference velocity beyond the change of the
  // tick before (its second difference), so that a motion accelerating through a switch is not
  // counted and a step is.
  // The same at the tick a target event was applied and the two after it (target_*).
  double xdot_jump = 0.0, dq_jump = 0.0;
  const auto jumps_at = [&](double t, double& xdot, double& dq) {
    for (std::size_t k = 2; k < samples.size(); ++k) {
      if (samples[k].t < t - 1e-9 || samples[k].t > t + 2.5e-3) continue;
      const auto& a = samples[k];
      const auto& b = samples[k - 1];
      const auto& c = samples[k - 2];
      xdot = std::max(xdot,
                      (a.xdot_d.head<3>() - 2.0 * b.xdot_d.head<3>() + c.xdot_d.head<3>()).norm());
      dq = std::max(dq, (a.dq_d - 2.0 * b.dq_d + c.dq_d).cwiseAbs().maxCoeff());
    }
  };
  for (const controller::SwitchEvent& e : run.switches) jumps_at(e.t, xdot_jump, dq_jump);
  m["switch_xdot_d_jump_mps"] = xdot_jump;
  m["switch_dq_d_jump_radps"] = dq_jump;
  double target_xdot_jump = 0.0, target_dq_jump = 0.0;
  for (const RunResult::AppliedEvent& e : run.target_events) {
    if (e.t_applied >= 0.0) jumps_at(e.t_applied, target_xdot_jump, target_dq_jump);
  }
  m["target_xdot_d_jump_mps"] = target_xdot_jump;
  m["target_dq_d_jump_radps"] = target_dq_jump;
}

// Issue 12.3/12.4 (model errors absorbed, slow pulls): whether the arm stayed put before anyone
// touched it and after the person (or the steady pull) let go.
// First touch: the first scripted push or pull, or the person's grasp (the run's end if none).
double first_touch(const Scenario& scenario, double end) {
  double t = end;
  if (scenario.human) t = std::min(t, scenario.human->grasp_time);
  for (const sim::ForceImpulse& f : scenario.disturbances) t = std::min(t, f.start_time);
  return t;
}

// The person lets go (human release), or the steady pull (a disturbance longer than a short push)
// ends; negative when neither.
double let_go(const Scenario& scenario) {
  if (scenario.human) return scenario.human->release_time;
  for (const sim::ForceImpulse& f : scenario.disturbances) {
    if (f.duration > 0.15 + 1e-9) return f.start_time + f.duration;
  }
  return -1.0;
}

void model_error_metrics(const Scenario& scenario, const RunResult& run, Json& m) {
  const Series s(run);
  if (s.empty() || run.tool_position.size() != static_cast<std::size_t>(s.size())) return;
  const double end = run.log.samples.back().t;
  const double touch = first_touch(scenario, end);
  int before = 0;
  for (const controller::SwitchEvent& e : run.switches) before += e.t < touch ? 1 : 0;
  m["first_touch_s"] = touch;
  m["switches_before_touch"] = before;
  // The tool's largest distance from where it was at the start of the hold: from t = 0 when the
  // run starts by holding its pose, else over the last second before the first touch (after the
  // reach).
  const bool reaches =
      scenario.initial_target.has_value() ||
      (!scenario.target_events.empty() && scenario.target_events.front().t < touch);
  const double t0 = reaches ? std::max(0.0, touch - 1.0) : 0.0;
  const long k0 = s.at(t0), k1 = s.at(touch);
  m["hold_error_mm"] =
      1e3 * s.max_over(k0, k1, [&](long k) { return (s.position(k) - s.position(k0)).norm(); });
  const double release = let_go(scenario);
  if (release >= 0.0 && release < end) {
    const long kr = s.at(release);
    const double z = s.position(kr).z();
    m["sink_after_release_mm"] =
        1e3 * s.max_over(kr, s.size(), [&](long k) { return z - s.position(k).z(); });
  }
  // The person's force when the arm switched to the free behaviour (first switch after the grasp).
  if (scenario.human) {
    Json force = nullptr;
    for (const controller::SwitchEvent& e : run.switches) {
      if (e.to == controller::Behaviour::kFree && e.t >= scenario.human->grasp_time) {
        force = s.force(s.at(e.t));
        break;
      }
    }
    m["switch_force_N"] = force;
  }
}

// Issue 12.1/12.2 (helper guidance): the person's effort while guiding and where the tool went
// against the direction of the pull (definitions in docs/scenarios.md).
void human_metrics(const Scenario& scenario, const RunResult& run, Json& m) {
  const Series s(run);
  if (!scenario.human || s.size() < 2 || run.tool_position.size() != run.log.samples.size()) {
    return;
  }
  const sim::HumanHandSettings& h = *scenario.human;
  const double end = run.log.samples.back().t;
  const double release = std::min(h.release_time, end);
  // The guided segment: from the start of the path's first move to when the path was done (or
  // the release).
  double start = release;
  for (std::size_t i = 1; i < h.waypoints.size(); ++i) {
    if ((h.waypoints[i].p - h.waypoints[i - 1].p).norm() > 1e-9) {
      start = std::max(h.grasp_time, h.waypoints[i - 1].t);
      break;
    }
  }
  double done = run.hand_path_end_t >= 0.0 ? run.hand_path_end_t : release;
  done = std::min(std::max(done, start), release);
  const long k0 = s.at(start), k1 = s.at(done);
  const double dt = s.dt();
  const auto speed = [&](long k) {
    const long a = std::max(0L, k - 1), b = std::min(s.size() - 1, k + 1);
    return b > a ? (s.position(b) - s.position(a)).norm() / (static_cast<double>(b - a) * dt) : 0.0;
  };
  m["guidance_start_s"] = start;
  m["guidance_end_s"] = done;
  if (k1 > k0) {
    const double mean_force = s.mean_over(k0, k1, [&](long k) { return s.force(k); });
    const double mean_speed = s.mean_over(k0, k1, speed);
    m["guidance_force_mean_N"] = mean_force;
    m["guidance_force_peak_N"] = s.max_over(k0, k1, [&](long k) { return s.force(k); });
    m["guidance_speed_mean_mps"] = mean_speed;
    m["guidance_speed_peak_mps"] = s.max_over(k0, k1, speed);
    m["guidance_apparent_damping_Nspm"] =
        mean_speed > 0.0 ? Json(mean_force / mean_speed) : Json(nullptr);
  }
  // The force the person holds at the end: over the last 0.1 s before the release.
  const long kr = s.at(release);
  m["held_force_end_N"] =
      s.mean_over(std::max(0L, kr - std::lround(0.1 / dt)), kr, [&](long k) { return s.force(k); });
  // Motion along and across the pull (the path's first to last waypoint), from the grasp: for a
  // straight pull only (every waypoint within 1 mm of that line).
  const Eigen::Vector3d pull = h.waypoints.back().p - h.waypoints.front().p;
  bool straight = pull.norm() > 1e-9;
  for (const sim::HandWaypoint& w : h.waypoints) {
    if (!straight) break;
    const Eigen::Vector3d d = w.p - h.waypoints.front().p;
    straight = (d - d.dot(pull.normalized()) * pull.normalized()).norm() <= 1e-3;
  }
  if (straight) {
    const Eigen::Vector3d u = pull.normalized();
    const long kg = std::max(0L, s.at(h.grasp_time) - 1);
    const auto across = [&](long k) {
      const Eigen::Vector3d d = s.position(k) - s.position(kg);
      return (d - d.dot(u) * u).norm();
    };
    m["pull_direction"] = vector_json(u);
    m["lift_along_pull_mm"] = 1e3 * (s.position(kr) - s.position(kg)).dot(u);
    m["lift_lateral_drift_mm"] = 1e3 * across(kr);
    m["lift_lateral_drift_max_mm"] = 1e3 * s.max_over(kg, kr + 1, across);
  }
}

Json common_metrics(const Scenario& scenario, const RunResult& run) {
  // Every tick's check, made as the run went (the kept log may hold every log_stride-th row only).
  const analysis::LimitCheckReport report =
      run.limit_report ? *run.limit_report : analysis::check_limits(run.log, run.limits);
  const Series s(run);
  const long ticks = run.ticks_run > 0 ? run.ticks_run : s.size();
  const double simulated =
      s.empty() ? 0.0 : static_cast<double>(ticks) * s.dt() / static_cast<double>(run.log_stride);
  Json m;
  m["scenario"] = scenario.name;
  m["kind"] = std::string(to_string(scenario.kind));
  m["duration_s"] = simulated;
  m["ticks"] = ticks;
  m["dt_s"] = run.dt;  // the log's period: `ahqp check` beside this file expects it
  m["realtime_factor"] = run.wall_time_s > 0.0 ? simulated / run.wall_time_s : 0.0;
  m["wall_time_s"] = run.wall_time_s;
  m["max_limit_violation"] = report.max_excess;
  m["limit_violations"] = report.violation_count;
  m["tau_saturated_ticks"] = report.tau_saturated_ticks;
  m["rate_limited_ticks"] = report.rate_limited_ticks;
  m["measured_velocity_over_limit_ticks"] = report.measured_velocity_over_limit_ticks;
  m["measured_position_out_of_range_ticks"] = report.measured_position_out_of_range_ticks;
  m["safe_state_ticks"] = run.safe_state_ticks;
  if (run.safe_state_ticks > 0) {
    m["first_safe_state"] = {{"t", run.first_safe_state_t},
                             {"status", run.first_safe_state_status}};
  }
  m["log_stride"] = run.log_stride;
  m["max_solve_us"] = run.max_solve_us;
  Json events = Json::array();
  for (const RunResult::AppliedEvent& e : run.target_events) {
    events.push_back({{"t", e.t_requested},
                      {"applied_t", e.t_applied >= 0.0 ? Json(e.t_applied) : Json(nullptr)}});
  }
  m["target_events"] = events;
  Json switches = Json::array();
  for (const controller::SwitchEvent& e : run.switches) {
    switches.push_back({{"t", e.t}, {"to", std::string(to_string(e.to))}, {"e_q", e.e_q}});
  }
  m["switches"] = switches;
  m["seed"] = run.seed;
  m["completed"] = run.failure.empty();
  if (!run.failure.empty()) m["failure"] = run.failure;
  Json first = Json::array();
  for (std::size_t i = 0; i < report.violations.size() && i < 10; ++i) {
    const analysis::LimitViolation& v = report.violations[i];
    first.push_back({{"tick", v.tick},
                     {"joint", v.joint},
                     {"quantity", v.quantity},
                     {"value", v.value},
                     {"limit", v.limit}});
  }
  m["first_limit_violations"] = first;
  {
    // Recovery from the disturbances (issue 11; docs/reliability.md, "Recovery figures").
    // Tracked as the run went, over every tick (the kept log may hold every n-th row only).
    const analysis::RecoveryReport recovery =
        run.recovery_report
            ? *run.recovery_report
            : analysis::recovery_figures(run.log, run.limits, recovery_settings(scenario));
    m["disturbances"] = recovery.disturbances;
    m["max_measured_speed_ratio"] = recovery.max_measured_speed_ratio;
    m["peak_measured_speed_ratio"] = recovery.peak_measured_speed_ratio;
    m["max_saturated_run_ticks"] = recovery.max_saturated_run_ticks;
    m["peak_saturated_run_ticks"] = recovery.peak_saturated_run_ticks;
    m["max_time_to_rest_s"] = recovery.max_time_to_rest_s;
    m["disturbances_not_at_rest"] = recovery.disturbances_not_at_rest;
    m["braking_ticks"] = recovery.braking_ticks;
  }
  interaction_metrics(scenario, run, m);
  model_error_metrics(scenario, run, m);
  human_metrics(scenario, run, m);
  return m;
}

// The held-force figures shared by lift and reach-interrupted: the grasp interval of the person.
struct HoldFigures {
  double peak_tau_dev = 0.0, held_tau_dev = 0.0, tau_reduction = 0.0;
  double human_force_held = 0.0, drift_after_release = 0.0;
  Eigen::Vector3d before_grasp = Eigen::Vector3d::Zero(), at_release = Eigen::Vector3d::Zero();
  Eigen::Vector3d after_release = Eigen::Vector3d::Zero();
};

HoldFigures hold_figures(const Scenario& scenario, const RunResult& run) {
  HoldFigures h;
  const Series s(run);
  if (!scenario.human || s.empty()) return h;
  const double tg = scenario.human->grasp_time, tr = scenario.human->release_time;
  const long kg = s.at(tg), kr = s.at(tr), kh = s.at(tr - 1.0), ka = s.at(tr + 2.0);
  h.peak_tau_dev = s.max_over(kg, kr, [&](long k) { return s.tau_dev(k); });
  h.held_tau_dev = s.mean_over(kh, kr, [&](long k) { return s.tau_dev(k); });
  h.tau_reduction = h.peak_tau_dev > 0.0 ? 1.0 - h.held_tau_dev / h.peak_tau_dev : 0.0;
  h.human_force_held = s.mean_over(kh, kr, [&](long k) { return s.force(k); });
  h.before_grasp = s.position(std::max(0L, kg - 1));
  h.at_release = s.position(kr);
  h.after_release = s.position(ka);
  h.drift_after_release =
      s.max_over(kr, ka + 1, [&](long k) { return (s.position(k) - h.at_release).norm(); });
  return h;
}

void lift_metrics(const Scenario& scenario, const RunResult& run, const RunResult* baseline,
                  Json& m) {
  const HoldFigures h = hold_figures(scenario, run);
  m["lift_mm"] = 1e3 * (h.after_release.z() - h.before_grasp.z());
  m["peak_tau_dev_Nm"] = h.peak_tau_dev;
  m["held_tau_dev_Nm"] = h.held_tau_dev;
  m["tau_reduction"] = h.tau_reduction;
  m["drift_after_release_mm"] = 1e3 * h.drift_after_release;
  m["human_force_held_N"] = h.human_force_held;
  if (baseline) {
    const HoldFigures b = hold_figures(scenario, *baseline);
    m["baseline"]["lift_mm"] = 1e3 * (b.after_release.z() - b.before_grasp.z());
    m["baseline"]["peak_tau_dev_Nm"] = b.peak_tau_dev;
    m["baseline"]["held_tau_dev_Nm"] = b.held_tau_dev;
    m["baseline"]["human_force_held_N"] = b.human_force_held;
    m["human_force_ratio"] = h.human_force_held > 0.0 ? b.human_force_held / h.human_force_held
                                                      : std::numeric_limits<double>::infinity();
  }
}

void reach_interrupted_metrics(const Scenario& scenario, const RunResult& run, Json& m) {
  const HoldFigures h = hold_figures(scenario, run);
  const Series s(run);
  const Eigen::Vector3d start = s.position(0);
  const Eigen::Vector3d final_position = s.position(s.size() - 1);
  double path = 0.0;
  for (long k = 1; k < s.size(); ++k) path += (s.position(k) - s.position(k - 1)).norm();
  const Eigen::Vector3d target =
      scenario.initial_target ? scenario.initial_target->position : start;
  const double planned = (target - start).norm() + (h.at_release - target).norm();
  m["final_position"] = vector_json(final_position);
  m["release_position"] = vector_json(h.at_release);
  m["final_to_release_mm"] = 1e3 * (final_position - h.at_release).norm();
  m["path_length_mm"] = 1e3 * path;
  m["path_saving_mm"] = 1e3 * (planned - path);
  m["peak_tau_dev_Nm"] = h.peak_tau_dev;
  m["held_tau_dev_Nm"] = h.held_tau_dev;
  m["tau_reduction"] = h.tau_reduction;
  m["drift_after_release_mm"] = 1e3 * h.drift_after_release;
  m["human_force_held_N"] = h.human_force_held;
}

constexpr double kShortPushMaxDuration = 0.15 + 1e-9;

void disturbance_metrics(const Scenario& scenario, const RunResult& run, Json& m) {
  const Series s(run);
  double first = std::numeric_limits<double>::infinity(), last_end = 0.0;
  const sim::ForceImpulse* pull = nullptr;
  for (const sim::ForceImpulse& f : scenario.disturbances) {
    if (f.duration <= kShortPushMaxDuration) {
      first = std::min(first, f.start_time);
      last_end = std::max(last_end, f.start_time + f.duration);
    } else if (!pull) {
      pull = &f;
    }
  }
  if (std::isfinite(first) && !s.empty()) {
    const double window_end = pull ? pull->start_time : s.size() * s.dt();
    const long k0 = s.at(first), k1 = pull ? s.at(window_end) : s.size();
    const Eigen::Vector3d p0 = s.position(k0), d0 = s.reference(k0);
    bool switched = false;
    for (const controller::SwitchEvent& e : run.switches) {
      switched = switched || (e.t >= first && e.t < window_end);
    }
    m["switched"] = switched;
    m["max_deviation_mm"] =
        1e3 * s.max_over(k0, k1, [&](long k) { return (s.position(k) - p0).norm(); });
    m["return_error_mm"] = 1e3 * (s.position(s.at(last_end + 1.0)) - p0).norm();
    m["x_d_shift_mm"] =
        1e3 * s.max_over(k0, k1, [&](long k) { return (s.reference(k) - d0).norm(); });
  }
  if (pull) {
    const double begin = pull->start_time, end = begin + pull->duration;
    Json delay = nullptr;
    for (const controller::SwitchEvent& e : run.switches) {
      if (e.to == controller::Behaviour::kFree && e.t >= begin && e.t <= end) {
        delay = e.t - begin;
        break;
      }
    }
    m["pull_switched"] = !delay.is_null();
    m["pull_switch_delay_s"] = delay;
  }
}

double box_distance(const Eigen::Vector3d& p, const tasks::CartesianLimits& box, bool outside) {
  const Eigen::Vector3d clamped = p.cwiseMax(box.p_min).cwiseMin(box.p_max);
  if (outside) return (p - clamped).norm();
  if ((p - clamped).norm() > 0.0) return (p - clamped).norm();
  const Eigen::Vector3d to_min = p - box.p_min, to_max = box.p_max - p;
  return std::min(to_min.minCoeff(), to_max.minCoeff());
}

void reach_box_metrics(const Scenario& scenario, const RunResult& run, Json& m) {
  const Series s(run);
  const tasks::CartesianLimits& box = scenario.controller.cartesian;
  m["max_box_violation_mm"] = 1e3 * s.max_over(0, s.size(), [&](long k) {
    return box_distance(s.reference(k), box, true);
  });
  const long last = s.size() - 1;
  m["final_distance_to_box_mm"] = 1e3 * box_distance(s.reference(last), box, false);
  m["final_tool_distance_to_box_mm"] = 1e3 * box_distance(s.position(last), box, false);
  if (scenario.initial_target) {
    m["final_distance_to_target_mm"] =
        1e3 * (s.position(last) - scenario.initial_target->position).norm();
  }
}

// Gaps between facing sides along the long axis: wall–item 1, item 1–item 2, ... (mm). An item
// not inside the container ends the chain (null from there on).
Json gaps(const BoxFillingRecord& box, const std::vector<double>& x, double half_length,
          const std::vector<bool>* inside) {
  Json out = Json::array();
  double face = box.far_wall_x;
  bool chain = true;
  for (std::size_t i = 0; i < x.size(); ++i) {
    chain = chain && (!inside || (*inside)[i]) && x[i] < box.far_wall_x;
    if (!chain) {
      out.push_back(nullptr);
      continue;
    }
    out.push_back(1e3 * (face - (x[i] + half_length)));
    face = x[i] - half_length;
  }
  return out;
}

void box_filling_metrics(const Scenario& scenario, const RunResult& run, Json& m) {
  const BoxFillingRecord& box = scenario.box_filling.items.empty() ? BoxFillingRecord{} : run.box;
  int placed = 0;
  for (bool inside : box.items_inside_end) placed += inside ? 1 : 0;
  m["items_placed"] = placed;
  m["items_lost"] = static_cast<int>(box.items_inside_end.size()) - placed;
  // Before: only item 1 is in the container at the start.
  std::vector<bool> start_inside(box.items_x_start.size(), false);
  if (!start_inside.empty()) start_inside[0] = true;
  m["gaps_before_mm"] =
      gaps(box, box.items_x_start, scenario.box_filling.item_half_length, &start_inside);
  m["gaps_after_mm"] =
      gaps(box, box.items_x_end, scenario.box_filling.item_half_length, &box.items_inside_end);
  m["peak_contact_force_N"] = box.peak_contact_force;
}

}  // namespace

analysis::RecoverySettings recovery_settings(const Scenario& scenario) {
  analysis::RecoverySettings settings;
  for (const sim::ForceImpulse& push : scenario.disturbances) {
    settings.windows.push_back({push.start_time, push.start_time + push.duration});
  }
  return settings;
}

nlohmann::ordered_json scenario_metrics(const Scenario& scenario, const RunResult& run,
                                        const RunResult* baseline) {
  Json m = common_metrics(scenario, run);
  switch (scenario.kind) {
    case ScenarioKind::kLift:
      lift_metrics(scenario, run, baseline, m);
      break;
    case ScenarioKind::kReachInterrupted:
      reach_interrupted_metrics(scenario, run, m);
      break;
    case ScenarioKind::kDisturbance:
      disturbance_metrics(scenario, run, m);
      break;
    case ScenarioKind::kReachBox:
      reach_box_metrics(scenario, run, m);
      break;
    case ScenarioKind::kBoxFilling:
      box_filling_metrics(scenario, run, m);
      break;
    case ScenarioKind::kGeneric:
      break;
  }
  if (baseline) {
    Json b = common_metrics(scenario, *baseline);
    for (auto& [key, value] : b.items()) {
      if (key != "scenario" && key != "kind") m["baseline"][key] = value;
    }
  }
  return m;
}

}  // namespace ahqp::scenario
