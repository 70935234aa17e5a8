#include <ahqp/analysis/limit_checker.hpp>
#include <ahqp/analysis/recovery.hpp>
#include <ahqp/analysis/run_log.hpp>
#include <ahqp/controller/control_loop.hpp>
#include <ahqp/controller/default_stack.hpp>
#include <ahqp/faults/faulty_robot.hpp>
#include <ahqp/faults/soak_runner.hpp>
#include <ahqp/sim/force_impulse.hpp>
#include <ahqp/sim/mujoco_plant.hpp>
#include <ahqp/tasks/cartesian_half_space_constraint.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace ahqp::faults {
namespace {

constexpr double kBoxTolerance = 1e-4;  // m: "x_d in the box"
// An episode needs this many ticks for a fault (it starts at tick 300 or later and is checked
// 1.2 s after it started); a shorter last episode runs without a fault, pushes or grasp.
constexpr long kMinFaultEpisodeTicks = 1500;

bool is_sensor_fault(EpisodeFault fault) {
  return fault == EpisodeFault::kNaN || fault == EpisodeFault::kInf ||
         fault == EpisodeFault::kStale || fault == EpisodeFault::kNoise ||
         fault == EpisodeFault::kDroppedCommand;
}

FaultKind sensor_kind(EpisodeFault fault) {
  switch (fault) {
    case EpisodeFault::kNaN:
      return FaultKind::kNaN;
    case EpisodeFault::kInf:
      return FaultKind::kInf;
    case EpisodeFault::kStale:
      return FaultKind::kStale;
    case EpisodeFault::kNoise:
      return FaultKind::kNoise;
    default:
      return FaultKind::kDroppedCommand;
  }
}

void hash_bytes(std::uint64_t& digest, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    digest ^= bytes[i];
    digest *= 0x100000001b3ULL;
  }
}

void hash_vector(std::uint64_t& digest, const Eigen::VectorXd& v) {
  hash_bytes(digest, v.data(), static_cast<std::size_t>(v.size()) * sizeof(double));
}

Eigen::Matrix<double, 7, 1> pose7(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond quat(X.rotation());
  Eigen::Matrix<double, 7, 1> p;
  p << X.translation(), quat.w(), quat.x(), quat.y(), quat.z();
  return p;
}

Eigen::Vector3d random_unit(SeededRandom& random) {
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(random.normal(), random.normal(), random.normal());
  } while (v.norm() < 1e-6);
  return v.normalized();
}

bool in_box(const Eigen::Vector3d& p, const tasks::CartesianLimits& box) {
  return (p.array() >= box.p_min.array() - kBoxTolerance).all() &&
         (p.array() <= box.p_max.array() + kBoxTolerance).all();
}

/// One plant variant with its fault decorator and its force point at the tool.
struct PlantRig {
  std::unique_ptr<sim::MujocoPlant> plant;
  std::unique_ptr<FaultyRobot> robot;
  int tcp = -1;
};

/// An announced grasp enters the controller's model over this time (Controller::set_payload's
/// ramp): 1.5 kg at 0.6 m is 8.8 N·m of gravity torque, 0.44 N·m a tick over 20 ticks, inside the
/// 1 N·m a tick of the torque-rate limit. The plant's load changes at once.
constexpr double kGraspRampTime = 0.02;

/// A compact load of `mass` kg at the flange: a 10 cm cube, its centre 5 cm out along the flange
/// axis (I = m (a² + a²) / 12 about each axis).
robot::Payload compact_payload(double mass) {
  robot::Payload payload;
  payload.mass = mass;
  payload.com = Eigen::Vector3d(0.0, 0.0, 0.05);
  payload.inertia = Eigen::Matrix3d::Identity() * (mass * (0.01 + 0.01) / 12.0);
  return payload;
}

void set_plant_payload(sim::MujocoPlant& plant, double mass) {
  plant.set_payload(compact_payload(mass));
}

PlantRig make_rig(const sim::PlantSettings& settings, int n) {
  PlantRig rig;
  rig.plant = std::make_unique<sim::MujocoPlant>(settings);
  if (rig.plant->num_joints() != n) {
    throw std::invalid_argument("soak: the scene " + settings.scene_file.string() + " drives " +
                                std::to_string(rig.plant->num_joints()) +
                                " joints, the model has " + std::to_string(n));
  }
  rig.tcp = rig.plant->add_point_load("tcp");
  rig.robot = std::make_unique<FaultyRobot>(*rig.plant, FaultSchedule(8, n));
  return rig;
}

/// The soak's part of a tick, between the controller's tick and the robot's write: the figures
/// and the episode's log row.
struct SoakObserver final : controller::StepObserver {
  SoakReport* report = nullptr;
  analysis::RunLog* log = nullptr;
  std::vector<float>* tick_us = nullptr;
  const controller::Controller* controller = nullptr;
  long k = 0;
  double t = 0.0;
  Eigen::Vector3d f_tcp = Eigen::Vector3d::Zero();
  long entry_tick = -1;        // the tick the safe state latched, if it did
  double max_deviation = 0.0;  // over the constrained ticks outside a safe state

  void on_command(const controller::StepRecord& r) override { record(r); }
  void on_step(const controller::StepRecord& r) override {
    // A non-finite torque is not written (and has no on_command): it is counted all the same.
    if (r.status == controller::StepStatus::kBadCommand) record(r);
  }
  void record(const controller::StepRecord& r) {
    tick_us->push_back(static_cast<float>(r.tick_us));
    report->worst_tick_us = std::max(report->worst_tick_us, r.tick_us);
    const controller::ControllerData& d = *r.data;
    const controller::TickStatus status = d.status;
    if (entry_tick < 0 && d.safe_state) entry_tick = k;
    if (!d.safe_state && d.behaviour == controller::Behaviour::kConstrained) {
      max_deviation = std::max(max_deviation, controller->supervisor().deviation());
    }
    if (!d.tau.allFinite()) ++report->nan_torques;
    if (status == controller::TickStatus::kSolverIterationLimit) ++report->solver_iteration_limits;
    analysis::RunLogSample& s = log->samples[static_cast<std::size_t>(k)];
    s.t = t;
    s.behaviour = to_string(d.behaviour);
    s.q = r.state->q;
    s.dq = r.state->dq;
    s.q_d = d.q_d;
    s.dq_d = d.dq_d;
    s.tau = d.tau;
    s.x_a = pose7(d.context.X_Wa);
    s.x_d = pose7(d.X_Wd);
    s.xdot_d = d.xdot_d;
    s.f_h = f_tcp;
    s.solve_us = d.solve_us;
    s.status = to_string(status);
    if (d.saturated) s.status += "+tau_saturated";
    if (d.rate_limited) s.status += "+rate_limited";
    hash_vector(report->digest, d.tau);
    hash_vector(report->digest, r.state->q);
  }
};

/// What an episode draws from the seed.
struct EpisodePlan {
  EpisodeFault fault = EpisodeFault::kNone;
  long fault_tick = 0;
  FaultEvent sensor_event;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  std::vector<sim::ForceImpulse> pushes;
  long grasp_tick = -1;
  double grasp_mass = 0.0;
  double fault_mass = 0.0;                               // kPayloadChange
  Eigen::Vector3d pull_force = Eigen::Vector3d::Zero();  // kPersonPull
  double noise_stddev = 0.0;                             // kHeavyNoise (rad)
  std::vector<double> link_mass_scale;                   // kMassMismatch
  std::vector<double> frictionloss;                      // kDryFriction (N·m)
};

}  // namespace

std::string SoakSettings::validate() const {
  if (ticks < 1) return "ticks: expected >= 1";
  if (episode_ticks < 1500) return "episode_ticks: expected >= 1500";
  if (!(fault_probability >= 0.0 && fault_probability <= 1.0)) {
    return "fault_probability: expected a number in [0, 1]";
  }
  for (EpisodeFault kind : kinds) {
    if (kind == EpisodeFault::kNone) return "kinds: 'none' is not a fault kind";
  }
  if (model_file.empty()) return "model_file: expected a robot model file";
  if (scene_file.empty()) return "scene_file: expected a scene file";
  if (!(mass_fraction >= 0.0 && mass_fraction < 1.0)) return "mass_fraction: expected [0, 1)";
  if (!(noise_q >= 0.0) || !(noise_dq >= 0.0)) return "noise_q, noise_dq: expected >= 0";
  return {};
}

SoakReport run_soak(const SoakSettings& settings) {
  if (const std::string problem = settings.validate(); !problem.empty()) {
    throw std::invalid_argument("soak settings: " + problem);
  }
  const robot::RobotModel model = robot::RobotModel::load(settings.model_file);
  const int n = model.num_joints();
  const Eigen::VectorXd q_ready = model.home();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  Eigen::Isometry3d X_ready;
  {
    robot::RobotData data(model);
    robot::update(model, data, q_ready, zero);
    X_ready = robot::frame_pose(model, data, model.tool_frame());
  }

  std::vector<EpisodeFault> kinds = settings.kinds;
  if (kinds.empty()) {
    for (int k = 1; k < kNumEpisodeFaults; ++k) kinds.push_back(static_cast<EpisodeFault>(k));
  }

  sim::PlantSettings nominal;
  nominal.scene_file = settings.scene_file;
  sim::use_robot(nominal, model);
  nominal.control_period = settings.controller.dt;
  sim::PlantSettings perturbed = nominal;
  perturbed.perturbation.link_mass_random_fraction = settings.mass_fraction;
  perturbed.perturbation.link_mass_seed = settings.seed;
  perturbed.perturbation.gaz_friction = true;
  perturbed.noise.q_stddev = settings.noise_q;
  perturbed.noise.dq_stddev = settings.noise_dq;
  perturbed.noise.seed = settings.seed;
  std::vector<PlantRig> rigs;
  rigs.push_back(make_rig(nominal, n));
  rigs.push_back(make_rig(perturbed, n));

  controller::Controller controller(model, make_soak_stack(model, q_ready, X_ready, settings.stack),
                                    settings.controller);
  controller::Stack& stack = controller.stack();
  const int target_id = stack.find_task(kTargetTaskName);
  const int yield_id = stack.find_task(kYieldTaskName);
  const int planes_id = stack.find_task(kUserPlanesName);
  tasks::TargetTask& target_task = stack.target_task(target_id);
  tasks::CartesianHalfSpaceConstraint& planes = stack.half_spaces(planes_id);
  const tasks::CartesianLimits box =
      settings.stack.cartesian.value_or(controller::default_cartesian_limits(model));
  const robot::JointLimits& limits = model.limits();

  SoakReport report;
  SeededRandom random(settings.seed);
  analysis::RunLog log;
  log.num_joints = n;
  std::vector<float> tick_us;
  tick_us.reserve(static_cast<std::size_t>(std::min<long>(settings.ticks, 20'000'000)));
  FaultSchedule schedule(8, n);
  SoakObserver observer;
  observer.report = &report;
  observer.log = &log;
  observer.tick_us = &tick_us;
  observer.controller = &controller;
  // One control loop per plant variant (the loop holds the robot it reads and writes).
  std::vector<std::unique_ptr<controller::ControlLoop>> loops;
  for (PlantRig& rig : rigs) {
    loops.push_back(std::make_unique<controller::ControlLoop>(controller, *rig.robot, &observer));
  }

  while (report.ticks < settings.ticks) {
    const long episode = report.episodes++;
    const long E = std::min<long>(settings.episode_ticks, settings.ticks - report.ticks);
    const double dt = settings.controller.dt;

    // ---- the plan, drawn from the seed ----
    EpisodePlan plan;
    if (random.bernoulli(settings.fault_probability)) {
      plan.fault = kinds[static_cast<std::size_t>(
          random.uniform_int(0, static_cast<long>(kinds.size()) - 1))];
    }
    plan.fault_tick = random.uniform_int(300, std::max<long>(300, E - 1300));
    for (int k = 0; k < 3; ++k) {
      plan.target[k] = random.uniform(box.p_min[k] + 0.1, box.p_max[k] - 0.1);
    }
    plan.target[0] = std::max(plan.target[0], 0.3);  // keep clear of the base column
    if (plan.fault == EpisodeFault::kUnreachableTarget) {
      const auto axis = static_cast<int>(random.uniform_int(0, 2));
      const double beyond = random.uniform(0.2, 0.5);
      plan.target[axis] =
          random.bernoulli(0.5) ? box.p_max[axis] + beyond : box.p_min[axis] - beyond;
    }
    const long num_pushes = random.uniform_int(0, 2);
    for (long k = 0; k < num_pushes; ++k) {
      sim::ForceImpulse push;
      push.start_time = random.uniform(0.2, static_cast<double>(E) * dt - 0.3);
      push.duration = random.uniform(0.05, 0.15);
      push.direction = random_unit(random);
      push.magnitude = random.uniform(5.0, 30.0);
      plan.pushes.push_back(push);
    }
    if (random.bernoulli(0.3)) {
      plan.grasp_tick = random.uniform_int(100, E - 200);
      plan.grasp_mass = random.uniform(0.2, 1.5);
    }
    if (plan.fault == EpisodeFault::kPayloadChange) plan.fault_mass = random.uniform(0.5, 3.0);
    if (plan.fault == EpisodeFault::kPersonPull) {
      const double phi = random.uniform(-1.0, 1.0);
      plan.pull_force = random.uniform(40.0, 60.0) *
                        Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.3).normalized();
    }
    if (plan.fault == EpisodeFault::kLargePush) {
      sim::ForceImpulse push;
      push.start_time = static_cast<double>(plan.fault_tick) * dt;
      push.duration = random.uniform(0.05, 0.15);
      push.direction = random_unit(random);
      push.magnitude = random.uniform(100.0, 300.0);
      plan.pushes.push_back(push);
    }
    if (plan.fault == EpisodeFault::kHeavyNoise) plan.noise_stddev = random.uniform(1e-4, 1e-3);
    if (plan.fault == EpisodeFault::kMassMismatch) {
      for (int i = 0; i < n; ++i) plan.link_mass_scale.push_back(random.uniform(0.5, 1.5));
    }
    if (plan.fault == EpisodeFault::kDryFriction) {
      for (int i = 0; i < n; ++i) plan.frictionloss.push_back(random.uniform(0.3, 3.0));
    }
    if (E < kMinFaultEpisodeTicks) {
      // Too short for a fault to be injected and checked, or for a push or grasp to settle: the
      // plan was drawn all the same, so that the seed's sequence does not depend on E.
      plan = EpisodePlan{};
    }
    schedule.clear();
    if (plan.fault == EpisodeFault::kHeavyNoise) {
      FaultEvent noise;
      noise.kind = FaultKind::kNoise;
      noise.start_tick = 0;
      noise.duration_ticks = static_cast<int>(E);
      noise.value = plan.noise_stddev;
      schedule.add(noise);
    }
    if (is_sensor_fault(plan.fault)) {
      plan.sensor_event =
          random_fault_event(sensor_kind(plan.fault), plan.fault_tick, plan.fault_tick, n, random);
      schedule.add(plan.sensor_event);
    }
    Eigen::VectorXd q0 = q_ready;
    for (int i = 0; i < n; ++i) q0[i] += random.uniform(-0.05, 0.05);
    const sim::DisturbanceSchedule pushes(plan.pushes);
    // The plant: the nominal or the perturbed one, or one built for this episode's masses or dry
    // friction (nominal otherwise).
    std::unique_ptr<PlantRig> own_rig;
    if (!plan.link_mass_scale.empty() || !plan.frictionloss.empty()) {
      sim::PlantSettings custom = nominal;
      custom.perturbation.link_mass_scale = plan.link_mass_scale;
      custom.perturbation.frictionloss = plan.frictionloss;
      own_rig = std::make_unique<PlantRig>(make_rig(custom, n));
    }
    PlantRig& rig = own_rig ? *own_rig : rigs[static_cast<std::size_t>(episode % 2)];
    std::unique_ptr<controller::ControlLoop> own_loop;
    if (own_rig) {
      own_loop = std::make_unique<controller::ControlLoop>(controller, *rig.robot, &observer);
    }
    controller::ControlLoop& loop =
        own_loop ? *own_loop : *loops[static_cast<std::size_t>(episode % 2)];

    // ---- reset everything to the episode's start ----
    rig.plant->reset(q0, zero);
    set_plant_payload(*rig.plant, 0.0);
    rig.robot->set_schedule(schedule);
    controller.set_payload(robot::Payload{});
    stack.activate(target_id);
    stack.deactivate(yield_id);
    stack.deactivate(planes_id);
    tasks::HalfSpace open;
    open.normal = Eigen::Vector3d::UnitX();
    open.offset = 1e3;
    planes.set_plane(0, open);
    open.normal = -Eigen::Vector3d::UnitX();
    planes.set_plane(1, open);
    // Reads the robot once: the episode's first tick runs on this reading.
    const controller::StepStatus reset = loop.reset();
    target_task.reset_target(controller.data().X_Wd);
    Eigen::Isometry3d X_Wt = controller.data().X_Wd;
    X_Wt.translation() = plan.target;
    target_task.set_target(X_Wt);
    const int switches_before = controller.supervisor().num_events();
    observer.entry_tick = -1;
    observer.max_deviation = 0.0;
    if (plan.fault != EpisodeFault::kNone) {
      ++report.faults_injected;
      ++report.injected_by_kind[static_cast<std::size_t>(plan.fault)];
    }

    // ---- the ticks ----
    log.samples.resize(static_cast<std::size_t>(E));
    long k = 0;
    double flange_mass = 0.0;  // the plant's payload: grasped object plus unannounced load
    bool plant_failed = reset != controller::StepStatus::kOk;
    bool bad_command = false;
    for (; k < E && !plant_failed; ++k) {
      const double t = static_cast<double>(k) * dt;
      if (k == plan.grasp_tick) {
        controller.set_payload(compact_payload(plan.grasp_mass), kGraspRampTime);
        flange_mass += plan.grasp_mass;
        set_plant_payload(*rig.plant, flange_mass);
      }
      if (k == plan.fault_tick) {
        if (plan.fault == EpisodeFault::kPayloadChange) {
          flange_mass += plan.fault_mass;
          set_plant_payload(*rig.plant, flange_mass);
        }
        if (plan.fault == EpisodeFault::kContradictoryConstraints) {
          const double x = controller.data().X_Wd.translation().x();
          tasks::HalfSpace below;  // x ≤ x_d − 5 cm
          below.normal = Eigen::Vector3d::UnitX();
          below.offset = x - 0.05;
          tasks::HalfSpace above;  // x ≥ x_d + 5 cm
          above.normal = -Eigen::Vector3d::UnitX();
          above.offset = -(x + 0.05);
          planes.set_plane(0, below);
          planes.set_plane(1, above);
          stack.activate(planes_id);
        }
      }
      Eigen::Vector3d f_tcp = pushes.force(t);
      if (plan.fault == EpisodeFault::kPersonPull && k >= plan.fault_tick) f_tcp += plan.pull_force;
      rig.plant->set_point_force(rig.tcp, f_tcp);

      observer.k = k;
      observer.t = t;
      observer.f_tcp = f_tcp;
      const controller::StepStatus status = loop.step();
      if (status == controller::StepStatus::kBadCommand) {
        bad_command = true;
        ++k;
        break;
      }
      if (!controller::continues(status) || rig.plant->last_status() != sim::PlantStatus::kOk) {
        plant_failed = true;
        ++k;
        break;
      }
    }
    report.ticks += k;
    const auto kind_index = static_cast<std::size_t>(plan.fault);
    if (controller.supervisor().num_events() > switches_before) {
      ++report.switched_by_kind[kind_index];
    }
    report.max_deviation_by_kind[kind_index] =
        std::max(report.max_deviation_by_kind[kind_index], observer.max_deviation);
    log.samples.resize(static_cast<std::size_t>(k));
    if (episode == settings.log_episode && !settings.log_file.empty()) {
      analysis::write_run_log(log, settings.log_file);
    }

    // ---- the episode against the limits and the documented outcome ----
    analysis::LimitCheckSettings check_settings;
    check_settings.max_reported = 1 << 30;  // every violation, for the breakdowns
    const analysis::LimitCheckReport check = analysis::check_limits(log, limits, check_settings);
    report.limit_violations += check.violation_count;
    report.violations_by_kind[static_cast<std::size_t>(plan.fault)] += check.violation_count;
    for (const analysis::LimitViolation& v : check.violations) {
      ++report.violations_by_quantity[v.quantity];
      const bool at_entry = (observer.entry_tick >= 0 &&
                             (v.tick == observer.entry_tick || v.tick == observer.entry_tick + 1));
      if (at_entry) ++report.violations_at_safe_state_entry;
    }
    report.max_excess = std::max(report.max_excess, check.max_excess);
    {
      // Recovery from the episode's disturbances (pushes, pulls), from its log.
      const analysis::RecoveryReport recovery = analysis::recovery_figures(log, limits);
      report.max_measured_speed_ratio =
          std::max(report.max_measured_speed_ratio, recovery.max_measured_speed_ratio);
      report.peak_measured_speed_ratio =
          std::max(report.peak_measured_speed_ratio, recovery.peak_measured_speed_ratio);
      report.max_saturated_run_ticks =
          std::max(report.max_saturated_run_ticks, recovery.max_saturated_run_ticks);
      report.peak_saturated_run_ticks =
          std::max(report.peak_saturated_run_ticks, recovery.peak_saturated_run_ticks);
      report.max_time_to_rest_s = std::max(report.max_time_to_rest_s, recovery.max_time_to_rest_s);
      report.disturbances += recovery.disturbances;
      report.disturbances_not_at_rest += recovery.disturbances_not_at_rest;
      report.braking_ticks += recovery.braking_ticks;
      const bool recovered = recovery.max_measured_speed_ratio <= 1.0 &&
                             recovery.max_saturated_run_ticks <= kMaxSaturatedRunTicks &&
                             recovery.disturbances_not_at_rest == 0;
      if (!recovered) {
        ++report.episodes_not_recovered;
        if (report.not_recovered.size() < 20) {
          report.not_recovered.push_back(
              "episode " + std::to_string(episode) + " (" + std::string(to_string(plan.fault)) +
              " at tick " + std::to_string(plan.fault_tick) + "): speed ratio " +
              std::to_string(recovery.max_measured_speed_ratio) + " (peak " +
              std::to_string(recovery.peak_measured_speed_ratio) + "), saturated run " +
              std::to_string(recovery.max_saturated_run_ticks) + " ticks, not at rest after " +
              std::to_string(recovery.disturbances_not_at_rest) + " of " +
              std::to_string(recovery.disturbances) + " disturbances");
        }
      }
      report.max_speed_ratio_by_kind[kind_index] =
          std::max(report.max_speed_ratio_by_kind[kind_index], recovery.max_measured_speed_ratio);
      report.max_saturated_run_by_kind[kind_index] =
          std::max(report.max_saturated_run_by_kind[kind_index], recovery.max_saturated_run_ticks);
    }
    report.tau_saturated_ticks += check.tau_saturated_ticks;
    report.rate_limited_ticks += check.rate_limited_ticks;
    report.tau_saturated_by_kind[kind_index] += check.tau_saturated_ticks;
    report.rate_limited_by_kind[kind_index] += check.rate_limited_ticks;
    for (const analysis::LimitViolation& v : check.violations) {
      if (report.violation_examples.size() >= 20) break;
      report.violation_examples.push_back(
          "episode " + std::to_string(episode) + " (" + std::string(to_string(plan.fault)) +
          ") tick " + std::to_string(v.tick) + " joint " + std::to_string(v.joint) + " " +
          v.quantity + " = " + std::to_string(v.value) + " (limit " + std::to_string(v.limit) +
          ")");
    }
    const controller::ControllerData& d = controller.data();
    report.safe_state_entries += d.safe_state_entries;
    report.braking_entries += d.braking_entries;
    report.braking_exits += d.braking_exits;
    if (d.braking) ++report.episodes_ending_braked;
    std::string wrong;
    if (bad_command) {
      wrong = "a non-finite torque (not written; the episode ended)";
    } else if (plant_failed) {
      ++report.plant_faults;
      wrong = "the plant faulted: " + std::string(rig.plant->last_warning_name());
    } else if (plan.fault == EpisodeFault::kNone) {
      if (d.safe_state) ++report.unexpected_safe_states;
    } else if (d.braking) {
      wrong = "still braking at the check point";
    } else {
      const FaultOutcome expected = documented_outcome(plan.fault);
      if (d.safe_state != expected.safe_state) {
        wrong = std::string("safe state ") + (d.safe_state ? "latched" : "not latched") + " (" +
                std::string(to_string(d.fault)) + ")";
      } else if (expected.safe_state && d.fault != expected.fault) {
        wrong = "latched with " + std::string(to_string(d.fault)) + ", expected " +
                std::string(to_string(expected.fault));
      } else if (!expected.any_behaviour && d.behaviour != expected.behaviour) {
        wrong = "behaviour " + std::string(to_string(d.behaviour)) + ", expected " +
                std::string(to_string(expected.behaviour));
      } else if (expected.x_d_in_box && !expected.safe_state &&
                 !in_box(d.X_Wd.translation(), box)) {
        wrong = "x_d outside the box";
      }
    }
    if (!wrong.empty() && plan.fault != EpisodeFault::kNone) {
      ++report.faults_unhandled;
      ++report.unhandled_by_kind[static_cast<std::size_t>(plan.fault)];
      if (report.unhandled.size() < 100) report.unhandled.push_back({episode, plan.fault, wrong});
    }
  }
  if (!tick_us.empty()) {
    const auto mid = tick_us.begin() + static_cast<std::ptrdiff_t>(tick_us.size() / 2);
    std::nth_element(tick_us.begin(), mid, tick_us.end());
    report.median_tick_us = *mid;
  }
  return report;
}

}  // namespace ahqp::faults
