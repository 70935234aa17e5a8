#include <ahqp/controller/control_loop.hpp>
#include <ahqp/controller/controller.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/scenario/scenario_metrics.hpp>
#include <ahqp/scenario/scenario_runner.hpp>
#include <ahqp/scenario/scenario_stack.hpp>
#include <ahqp/scenario/scene_setup.hpp>
#include <ahqp/sim/force_impulse.hpp>
#include <ahqp/sim/human_hand.hpp>
#include <ahqp/sim/mujoco_plant.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

namespace ahqp::scenario {
namespace {

// The log's status text, written into `text` (its capacity reserved at setup, so no allocation).
void status_text(const controller::ControllerData& data, std::string& text) {
  text.assign(to_string(data.status));
  if (data.saturated) text += "+tau_saturated";
  if (data.rate_limited) text += "+rate_limited";
}

// The contact figures of the box-filling scenario, from the plant's contacts of this tick.
class ContactMonitor {
 public:
  ContactMonitor(const sim::MujocoPlant& plant, const std::vector<std::string>& items) {
    robot_root_ = plant.root_body(plant.hand_body());
    for (const std::string& item : items) item_bodies_.push_back(plant.body_id(item));
    container_ = plant.find_body("container");
  }

  // Largest normal force this tick that an item or the container receives from the robot or
  // from the item the robot holds (`held`, -1 when none).
  double peak(const sim::MujocoPlant& plant, int held) const {
    double peak = 0.0;
    for (int i = 0; i < plant.num_contacts(); ++i) {
      const sim::ContactInfo c = plant.contact(i);
      const auto pusher = [&](int body) {
        return plant.root_body(body) == robot_root_ || (held >= 0 && body == held);
      };
      const auto receiver = [&](int body) {
        if (body == container_) return true;
        return std::find(item_bodies_.begin(), item_bodies_.end(), body) != item_bodies_.end();
      };
      if ((pusher(c.body1) && receiver(c.body2) && c.body2 != held) ||
          (pusher(c.body2) && receiver(c.body1) && c.body1 != held)) {
        peak = std::max(peak, c.normal_force);
      }
    }
    return peak;
  }

  const std::vector<int>& items() const { return item_bodies_; }
  int container() const { return container_; }

 private:
  int robot_root_ = -1;
  int container_ = -1;
  std::vector<int> item_bodies_;
};

// The far wall's inner face (x in W) and the container's inner footprint, from its geoms.
struct ContainerGeometry {
  double far_wall_x = 0.0;
  double x_min = 0.0, y_min = 0.0, y_max = 0.0;
};

ContainerGeometry container_geometry(const sim::MujocoPlant& plant, const std::string& far_wall) {
  const std::optional<sim::GeomBox> wall = plant.find_geom(far_wall);
  if (!wall) throw std::runtime_error("box_filling.far_wall_geom: no geom '" + far_wall + "'");
  ContainerGeometry g;
  g.far_wall_x = wall->center.x() - wall->half_size.x();
  if (const std::optional<sim::GeomBox> floor = plant.find_geom("container_floor")) {
    g.x_min = floor->center.x() - floor->half_size.x();
    g.y_min = floor->center.y() - floor->half_size.y();
    g.y_max = floor->center.y() + floor->half_size.y();
  } else {
    g.x_min = -1e9;
    g.y_min = -1e9;
    g.y_max = 1e9;
  }
  return g;
}

robot::Payload payload_of(const sim::MujocoPlant& plant, int object,
                          const Eigen::Isometry3d& X_WF) {
  robot::Payload payload;
  payload.mass = plant.body_mass(object);
  payload.com = X_WF.inverse() * plant.body_pose(object).translation();
  return payload;
}

// The payload the controller is told about changes at a grasp over this time (s)
// (Controller::set_payload's ramp, linear in mass and in mass-weighted centre of mass): a step
// of g(q) would step τ by more than the torque-rate limit allows in one tick (0.2 kg at 0.5 m is
// 1 N·m), and the output rate limiter would engage. The plant's weld changes the real load at
// once; the controller's error meanwhile is small (docs/scenarios.md).
constexpr double kPayloadRampTime = 0.2;

// The scene's hook into the control loop: `F` runs after each tick, before the plant steps.
template <class F>
class CommandHook final : public controller::StepObserver {
 public:
  explicit CommandHook(F& f) : f_(f) {}
  void on_command(const controller::StepRecord& record) override { f_(record); }

 private:
  F& f_;
};

}  // namespace

Eigen::Isometry3d target_pose(const TargetEvent& event, const Eigen::Isometry3d& current) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = event.orientation ? event.orientation->toRotationMatrix() : current.linear();
  X.translation() = event.position;
  return X;
}

Eigen::Matrix<double, 7, 1> pose_row(const Eigen::Isometry3d& X, Eigen::Vector4d& previous) {
  Eigen::Quaterniond quaternion(X.linear());
  Eigen::Vector4d wxyz(quaternion.w(), quaternion.x(), quaternion.y(), quaternion.z());
  if (wxyz.dot(previous) < 0.0) quaternion.coeffs() = -quaternion.coeffs();
  previous << quaternion.w(), quaternion.x(), quaternion.y(), quaternion.z();
  Eigen::Matrix<double, 7, 1> row;
  row << X.translation(), quaternion.w(), quaternion.x(), quaternion.y(), quaternion.z();
  return row;
}

void finish_run(RunResult& result, long ticks_run, analysis::LimitChecker& checker,
                const analysis::RecoveryTracker& recovery,
                std::optional<analysis::RunLogWriter>& writer) {
  result.ticks_run = ticks_run;
  result.limit_report = checker.finish();
  result.recovery_report = recovery.finish();
  if (writer) {
    try {
      writer->close();
    } catch (const std::exception& e) {
      result.log_error = e.what();
    }
  }
}

RunResult run_scenario(const Scenario& scenario, const RunOptions& options) {
  RunResult result;
  result.seed = options.seed.value_or(scenario.seed);
  result.baseline = options.baseline;
  const robot::RobotModel model = [&] {
    try {
      return robot::RobotModel::load(scenario.robot_model, scenario.robot_limits);
    } catch (const std::exception& e) {
      throw std::runtime_error(scenario.file.string() + ": robot.model: " + e.what());
    }
  }();
  const int n = model.num_joints();
  result.limits = model.limits();

  sim::PlantSettings plant_settings = scenario.plant;
  sim::use_robot(plant_settings, model);
  plant_settings.noise.seed = result.seed;
  plant_settings.perturbation.link_mass_seed = result.seed;
  sim::MujocoPlant plant = [&]() -> sim::MujocoPlant {
    try {
      return sim::MujocoPlant(plant_settings);
    } catch (const std::exception& e) {
      throw std::runtime_error(scenario.file.string() + ": plant: " + e.what());
    }
  }();
  const double dt = plant.period();
  result.dt = dt;

  Eigen::VectorXd q0 = model.home();
  if (scenario.initial_q) {
    if (scenario.initial_q->size() != n) {
      throw std::runtime_error(scenario.file.string() + ": robot.initial_q has " +
                               std::to_string(scenario.initial_q->size()) + " entries, the model " +
                               std::to_string(n) + " joints");
    }
    q0 = *scenario.initial_q;
    // A start just outside a range is brought inside (the references start in the range, the
    // impedance pulls the arm in within the limits); further out than the controller's
    // plausibility margin it is no state a robot can be in (its joint stop): the plant's stop
    // threw the arm back at up to 5 q̇_max (0.57 rad beyond joint 4's range). Refused.
    const double margin = controller::ControllerSettings{}.position_margin;
    const robot::JointLimits& limits = model.limits();
    for (int i = 0; i < n; ++i) {
      const double below = limits.q_min(i) - q0(i), above = q0(i) - limits.q_max(i);
      if (below > margin || above > margin) {
        char text[320];
        std::snprintf(text, sizeof text,
                      ": robot.initial_q[%d]: %g rad is %.3g rad %s %s's range [%g, %g] rad; a "
                      "start may lie at most %g rad outside it (the controller's position margin)",
                      i, q0(i), std::max(below, above), below > margin ? "below" : "above",
                      model.joint_names()[static_cast<std::size_t>(i)].c_str(), limits.q_min(i),
                      limits.q_max(i), margin);
        throw std::runtime_error(scenario.file.string() + text);
      }
    }
  }
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  plant.reset(q0, zero);

  // Seeded placement of the first item (box filling).
  const BoxFillingSection& box = scenario.box_filling;
  place_seeded_items(plant, scenario, result.seed);

  // The controller's own model instance and an independent data for g(q) and the flange pose.
  robot::RobotData probe(model);
  robot::update(model, probe, q0, zero);
  const Eigen::Isometry3d X_Wa0 = robot::frame_pose(model, probe, model.tool_frame());
  Eigen::Isometry3d X_Wt =
      scenario.initial_target ? target_pose(*scenario.initial_target, X_Wa0) : X_Wa0;
  ScenarioController made = [&] {
    try {
      return make_scenario_controller(scenario, model, q0, X_Wt, dt);
    } catch (const std::exception& e) {
      throw std::runtime_error(scenario.file.string() + ": controller: " + e.what());
    }
  }();
  if (options.baseline) made.settings.supervisor.enabled = false;
  controller::Controller controller(model, std::move(*made.stack), made.settings);
  const std::vector<int> target_ids = controller.stack().ids_of(&tasks::Task::as_target);
  if (target_ids.empty()) {
    throw std::runtime_error(scenario.file.string() +
                             ": the controller's stack has no target task");
  }
  tasks::TargetTask& target_task = controller.stack().target_task(target_ids.front());

  std::optional<sim::HumanHand> hand;
  if (scenario.human) hand.emplace(*scenario.human);
  const sim::DisturbanceSchedule pushes(scenario.disturbances);
  const int tool = plant.add_point_load(scenario.tool_point);
  // τ deviation (from the true gravity) is a figure of the kinds where a person holds the tool.
  const bool true_gravity = options.record && (scenario.kind == ScenarioKind::kLift ||
                                               scenario.kind == ScenarioKind::kReachInterrupted);
  if (true_gravity) plant.enable_true_gravity();
  Eigen::VectorXd g_true = Eigen::VectorXd::Zero(n);

  std::vector<int> grasp_ids, grasp_bodies;
  for (const GraspEvent& g : scenario.grasps) {
    grasp_ids.push_back(plant.grasp_id(g.object));
    grasp_bodies.push_back(plant.body_id(g.object));
  }
  std::optional<ContactMonitor> contacts;
  ContainerGeometry container;
  if (scenario.kind == ScenarioKind::kBoxFilling) {
    contacts.emplace(plant, box.items);
    container = container_geometry(plant, box.far_wall_geom);
    result.box.far_wall_x = container.far_wall_x;
    for (int body : contacts->items()) {
      result.box.items_x_start.push_back(plant.body_pose(body).translation().x());
    }
  }

  const long ticks = std::max(1L, std::lround(scenario.duration / dt));
  const bool record = options.record;
  result.log.num_joints = n;
  // Streamed to a file, the log is written row by row and only every log_stride-th row is kept in
  // memory (figures, plots); otherwise every row is kept.
  std::optional<analysis::RunLogWriter> writer;
  if (!options.log_file.empty()) {
    writer.emplace(options.log_file, n);
    result.log_file = options.log_file;
    const long most = std::max(1L, options.max_kept_rows);
    result.log_stride = (ticks + most - 1) / most;
  }
  const long stride = result.log_stride;
  // Without records (the live viewer), no row is kept: each tick is written into `row` alone.
  const long kept_rows = record ? (ticks + stride - 1) / stride : 0;
  analysis::RunLogSample row;
  {
    // Every row sized here, so that logging a tick copies into it without allocating.
    analysis::RunLogSample blank;
    blank.q = blank.dq = blank.q_d = blank.dq_d = blank.tau = Eigen::VectorXd::Zero(n);
    blank.behaviour.reserve(16);
    blank.status.reserve(64);
    result.log.samples.assign(static_cast<std::size_t>(kept_rows), blank);
    row = blank;
  }
  analysis::LimitChecker checker(model.limits(), n);
  analysis::RecoveryTracker recovery(model.limits(), n, recovery_settings(scenario));
  if (true_gravity) result.tau_dev.reserve(static_cast<std::size_t>(kept_rows));
  if (record) result.tool_position.reserve(static_cast<std::size_t>(kept_rows));
  result.target_events.resize(scenario.target_events.size());
  for (std::size_t i = 0; i < scenario.target_events.size(); ++i) {
    result.target_events[i].t_requested = scenario.target_events[i].t;
  }

  std::size_t next_target = 0, next_grasp = 0;
  std::vector<bool> snapshot_done(scenario.snapshots.size(), false);
  int held = -1;
  int switches_seen = 0;
  // Both logged quaternions start on the hemisphere of the initial tool orientation with w ≥ 0.
  Eigen::Quaterniond q_start(X_Wa0.linear());
  if (q_start.w() < 0.0) q_start.coeffs() = -q_start.coeffs();
  Eigen::Vector4d hemisphere_a(q_start.w() + 1e-3, q_start.x(), q_start.y(), q_start.z());
  Eigen::Vector4d hemisphere_d = hemisphere_a;
  const auto scene_state = [&](const std::string& name, double t) {
    if (!record) return;
    SceneState s;
    s.name = name;
    s.t = t;
    s.qpos = plant.scene_qpos();
    s.target = target_task.target().translation();
    if (hand && hand->grasping(t)) s.hand = hand->hand_position(t);
    result.scenes.push_back(std::move(s));
  };

  // The tick's time and index, read by the observer below.
  double t = 0.0;
  long k = 0;
  bool ticks_stop = false;
  // The scene's part of a tick, between the controller's tick and the plant's step (the plant is
  // still where it was measured): the person's and the scripted forces, the log row, the figures.
  const auto on_command = [&](const controller::StepRecord& record_of_step) {
    const controller::ControllerData& data = *record_of_step.data;
    const robot::RobotState& state = *record_of_step.state;

    const Eigen::Vector3d p_tool = plant.point_position(tool);
    Eigen::Vector3d f_h = Eigen::Vector3d::Zero();
    if (hand) f_h = hand->force(t, p_tool, plant.point_velocity(tool));
    Eigen::Vector3d f_tool = f_h + pushes.force(t);
    if (options.on_tick) {
      TickView view;
      view.t = t;
      view.controller = &controller;
      view.plant = &plant;
      view.tool_position = p_tool;
      view.tool_velocity = plant.point_velocity(tool);
      view.target = target_task.target().translation();
      view.scripted_force = f_tool;
      if (hand && hand->grasping(t)) view.hand = hand->hand_position(t);
      options.on_tick(view);
      f_tool += view.extra_force;
      if (view.stop) ticks_stop = true;
    }
    plant.set_point_force(tool, f_tool);

    analysis::RunLogSample& sample = row;
    sample.t = t;
    sample.behaviour.assign(to_string(data.behaviour));
    sample.q = state.q;
    sample.dq = state.dq;
    sample.q_d = data.q_d;
    sample.dq_d = data.dq_d;
    sample.tau = data.tau;
    sample.x_a = pose_row(data.context.X_Wa, hemisphere_a);
    sample.x_d = pose_row(data.X_Wd, hemisphere_d);
    sample.xdot_d = data.xdot_d;
    sample.f_h = f_h;
    sample.solve_us = options.log_solve_time ? data.solve_us : 0.0;
    status_text(data, sample.status);
    checker.add(sample);
    recovery.add(sample);
    if (writer) writer->write(sample);
    if (controller::is_fault(data.status)) {
      if (result.safe_state_ticks == 0) {
        result.first_safe_state_t = t;
        result.first_safe_state_status = std::string(to_string(data.status));
      }
      ++result.safe_state_ticks;
    }
    const bool kept = record && k % stride == 0;
    if (kept) result.log.samples[static_cast<std::size_t>(k / stride)] = sample;
    if (true_gravity && kept) {
      plant.true_gravity(g_true);
      result.tau_dev.push_back((data.tau - g_true).cwiseAbs().maxCoeff());
    }
    if (kept) result.tool_position.push_back(p_tool);
    result.max_solve_us = std::max(result.max_solve_us, data.solve_us);

    const controller::ComplianceSupervisor& supervisor = controller.supervisor();
    while (switches_seen < supervisor.num_events()) {
      const int kept_events = std::min(supervisor.num_events(), supervisor.max_events());
      const int index = kept_events - (supervisor.num_events() - switches_seen);
      if (index >= 0 && record) {
        // On the log's time base (the controller counts time from its first tick at Δt).
        controller::SwitchEvent event = supervisor.event(index);
        event.t = t;
        result.switches.push_back(event);
        scene_state("switch_" + std::to_string(switches_seen + 1) + "_" +
                        std::string(to_string(supervisor.event(index).to)),
                    t);
      }
      ++switches_seen;
    }
    if (contacts)
      result.box.peak_contact_force =
          std::max(result.box.peak_contact_force, contacts->peak(plant, held));
  };
  CommandHook<decltype(on_command)> observer(on_command);
  controller::ControlLoop loop(controller, plant, &observer);

  const auto start = std::chrono::steady_clock::now();
  const controller::StepStatus reset = loop.reset();
  if (reset != controller::StepStatus::kOk) {
    result.failure = "the plant's first reading: " + std::string(to_string(reset));
  }
  long progress_step = std::max(1L, ticks / 100);
  long ticks_run = 0;
  for (k = 0; k < ticks && reset == controller::StepStatus::kOk; ++k) {
    t = static_cast<double>(k) * dt;
    ticks_run = k + 1;
    // Scene and script events due at t.
    // A target event due in the free behaviour waits until the controller is constrained again:
    // the return sets the target to the new equilibrium (x_d), which would overwrite it.
    while (next_target < scenario.target_events.size() &&
           scenario.target_events[next_target].t <= t + 0.5 * dt &&
           controller.data().behaviour != controller::Behaviour::kFree) {
      target_task.set_target(
          target_pose(scenario.target_events[next_target], target_task.target()));
      result.target_events[next_target].t_applied = t;
      ++next_target;
    }
    while (next_grasp < scenario.grasps.size() && scenario.grasps[next_grasp].t <= t + 0.5 * dt) {
      const GraspEvent& g = scenario.grasps[next_grasp];
      const int id = grasp_ids[next_grasp];
      if (g.attach) {
        plant.attach(id);
        held = grasp_bodies[next_grasp];
      } else {
        plant.release(id);
        if (held == grasp_bodies[next_grasp]) held = -1;
      }
      if (g.payload) {
        robot::update(model, probe, plant.true_q(), zero);
        const Eigen::Isometry3d X_WF = robot::frame_pose(model, probe, model.flange_frame());
        controller.set_payload(
            g.attach ? payload_of(plant, grasp_bodies[next_grasp], X_WF) : robot::Payload{},
            kPayloadRampTime);
      }
      if (record) scene_state(std::string(g.attach ? "attach_" : "release_") + g.object, t);
      ++next_grasp;
    }
    for (std::size_t i = 0; i < scenario.snapshots.size(); ++i) {
      if (!snapshot_done[i] && scenario.snapshots[i].t >= 0.0 &&
          scenario.snapshots[i].t <= t + 0.5 * dt) {
        scene_state(scenario.snapshots[i].name, t);
        snapshot_done[i] = true;
      }
    }
    if (hand && std::abs(t - hand->settings().grasp_time) < 0.5 * dt) scene_state("grasp", t);
    if (hand && std::abs(t - hand->settings().release_time) < 0.5 * dt) scene_state("release", t);

    const controller::StepStatus status = loop.step();
    if (status == controller::StepStatus::kWriteFailed) {
      result.failure = "plant fault at t = " + std::to_string(t) +
                       " s: " + std::string(to_string(plant.last_status())) + " " +
                       std::string(plant.last_message());
      break;
    }
    if (!controller::continues(status)) {
      result.failure = "control loop stopped at t = " + std::to_string(t) +
                       " s: " + std::string(to_string(status));
      break;
    }
    if (options.progress && ((k + 1) % progress_step == 0 || k + 1 == ticks)) {
      options.progress(static_cast<double>(k + 1) / static_cast<double>(ticks));
    }
    if (ticks_stop) break;
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Shorter after a plant fault or a stop.
  if (record)
    result.log.samples.resize(static_cast<std::size_t>((ticks_run + stride - 1) / stride));
  if (hand) result.hand_path_end_t = hand->path_end_time();
  finish_run(result, ticks_run, checker, recovery, writer);
  for (std::size_t i = 0; i < result.target_events.size(); ++i) {
    const RunResult::AppliedEvent& e = result.target_events[i];
    const std::string name = "target_events[" + std::to_string(i) + "]";
    char text[160];
    if (e.t_requested > scenario.duration) continue;  // the scenario reader warned about it
    if (e.t_applied < 0.0) {
      std::snprintf(text, sizeof text,
                    "%s (t = %g s) was never applied: the run ended in the free behaviour",
                    name.c_str(), e.t_requested);
      result.notes.emplace_back(text);
    } else if (e.t_applied > e.t_requested + dt) {
      std::snprintf(text, sizeof text,
                    "%s (t = %g s) came in the free behaviour; applied at t = %g s, when the "
                    "controller was constrained again",
                    name.c_str(), e.t_requested, e.t_applied);
      result.notes.emplace_back(text);
    }
  }
  for (std::size_t i = 0; i < scenario.snapshots.size(); ++i) {
    if (!snapshot_done[i]) scene_state(scenario.snapshots[i].name, plant.time());
  }
  scene_state("end", plant.time());
  if (contacts) {
    for (int body : contacts->items()) {
      const Eigen::Vector3d p = plant.body_pose(body).translation();
      result.box.items_x_end.push_back(p.x());
      result.box.items_z_end.push_back(p.z());
      result.box.items_inside_end.push_back(
          p.x() > container.x_min && p.x() < container.far_wall_x && p.y() > container.y_min &&
          p.y() < container.y_max && p.z() < 0.08);
    }
  }
  return result;
}

}  // namespace ahqp::scenario
