// ahqp.Controller and ahqp.Stack: the augmented HQP controller built from a YAML configuration
// (io::load_controller_config / parse_controller_config) and its stack's edits and fades.
#include "model.hpp"

#include <ahqp/controller/controller.hpp>
#include <ahqp/io/controller_config.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <memory>
#include <optional>
#include <string>

namespace ahqp::python {

namespace {

using controller::Controller;
using controller::Stack;
using controller::StackError;

struct PyController {
  std::shared_ptr<PyModel> model;  // the controller holds a reference to model->model
  std::unique_ptr<Controller> controller;
};

std::unique_ptr<PyController> make_controller(std::shared_ptr<PyModel> model,
                                              io::ControllerConfig config) {
  auto out = std::make_unique<PyController>();
  out->model = std::move(model);
  out->controller = std::make_unique<Controller>(out->model->model, std::move(*config.stack),
                                                 std::move(config.settings));
  return out;
}

void check_size(const Eigen::Ref<const Eigen::VectorXd>& v, int n, const char* what) {
  if (v.size() != n) {
    throw py::value_error(std::string(what) + ": expected " + std::to_string(n) + " values, got " +
                          std::to_string(v.size()));
  }
}

int task_id(const Stack& s, const py::object& task) {
  if (py::isinstance<py::int_>(task)) {
    const int id = task.cast<int>();
    if (id < 0 || id >= s.num_tasks())
      throw py::value_error("unknown task id " + std::to_string(id));
    return id;
  }
  const std::string name = task.cast<std::string>();
  const int id = s.find_task(name);
  if (id < 0) throw py::value_error("no task named '" + name + "' in the stack");
  return id;
}

int level_id(const Stack& s, const py::object& level) {
  if (py::isinstance<py::int_>(level)) {
    const int id = level.cast<int>();
    if (id < 0 || id >= s.num_levels())
      throw py::value_error("unknown level index " + std::to_string(id));
    return id;
  }
  const std::string name = level.cast<std::string>();
  const int id = s.find_level(name);
  if (id < 0) throw py::value_error("no level named '" + name + "' in the stack");
  return id;
}

void check_stack(StackError e) {
  if (e != StackError::kNone) throw py::value_error(std::string(controller::to_string(e)));
}

py::tuple placement_tuple(const controller::Placement& p) {
  return py::make_tuple(p.level, p.active);
}

py::array_t<double> pose7(const Eigen::Isometry3d& X) {
  py::array_t<double> out(7);
  double* d = out.mutable_data();
  for (int i = 0; i < 3; ++i) d[i] = X.translation()(i);
  const auto q = quaternion_wxyz(X.linear());
  for (int i = 0; i < 4; ++i) d[3 + i] = q.data()[i];
  return out;
}

tasks::TargetTask& target_task(Stack& s, const py::object& task) {
  if (task.is_none()) {
    for (int id = 0; id < s.num_tasks(); ++id) {
      if (auto* t = s.task(id).as_target()) return *t;
    }
    throw py::value_error("the stack has no target task");
  }
  auto* t = s.task(task_id(s, task)).as_target();
  if (t == nullptr) throw py::value_error("task is not a target task");
  return *t;
}

}  // namespace

void bind_controller(py::module_& m) {
  py::register_exception<io::ConfigError>(m, "ConfigError", PyExc_ValueError);

  py::class_<Stack>(m, "Stack", R"doc(
The controller's stack of tasks (a view owned by its Controller). Tasks and levels are given by
name or by index. Edits change the requested placement; when it differs from the placement in
use, a transition blends the two solutions over fade_time seconds (docs/controller.md). Edits
never allocate; a misuse raises ValueError.)doc")
      .def_property_readonly("num_levels", &Stack::num_levels)
      .def_property_readonly("num_tasks", &Stack::num_tasks)
      .def_property_readonly("level_names",
                             [](const Stack& s) {
                               std::vector<std::string> out;
                               for (int k = 0; k < s.num_levels(); ++k)
                                 out.push_back(s.level_name(k));
                               return out;
                             })
      .def_property_readonly("task_names",
                             [](const Stack& s) {
                               std::vector<std::string> out;
                               for (int k = 0; k < s.num_tasks(); ++k)
                                 out.push_back(s.task(k).name());
                               return out;
                             })
      .def(
          "find_task", [](const Stack& s, const std::string& n) { return s.find_task(n); },
          py::arg("name"), "Task id, or -1.")
      .def(
          "find_level", [](const Stack& s, const std::string& n) { return s.find_level(n); },
          py::arg("name"), "Level index, or -1.")
      .def(
          "placement",
          [](const Stack& s, py::object task) {
            return placement_tuple(s.placement(task_id(s, task)));
          },
          py::arg("task"), "(level, active) in use; level -1: not in the stack.")
      .def(
          "requested_placement",
          [](const Stack& s, py::object task) {
            return placement_tuple(s.requested_placement(task_id(s, task)));
          },
          py::arg("task"))
      .def(
          "activate", [](Stack& s, py::object t) { check_stack(s.activate(task_id(s, t))); },
          py::arg("task"))
      .def(
          "deactivate", [](Stack& s, py::object t) { check_stack(s.deactivate(task_id(s, t))); },
          py::arg("task"))
      .def(
          "insert",
          [](Stack& s, py::object t, py::object l) {
            check_stack(s.insert(task_id(s, t), level_id(s, l)));
          },
          py::arg("task"), py::arg("level"), "Places a removed task (or moves a placed one).")
      .def(
          "remove", [](Stack& s, py::object t) { check_stack(s.remove(task_id(s, t))); },
          py::arg("task"))
      .def(
          "move",
          [](Stack& s, py::object t, py::object l) {
            check_stack(s.move(task_id(s, t), level_id(s, l)));
          },
          py::arg("task"), py::arg("level"))
      .def(
          "swap",
          [](Stack& s, py::object out, py::object in) {
            check_stack(s.swap(task_id(s, out), task_id(s, in)));
          },
          py::arg("out"), py::arg("in_"),
          "Deactivates `out` and activates `in_` in one transition.")
      .def_property_readonly("in_transition", &Stack::in_transition)
      .def_property_readonly("blend", &Stack::blend,
                             "Weight s in [0, 1] of the requested placement's solution.")
      .def_property("fade_time", &Stack::fade_time, &Stack::set_fade_time, "Transition time (s).")
      .def("finish_transition", &Stack::finish_transition, "Ends a transition at once.");

  py::class_<PyController>(m, "Controller", R"doc(
The augmented HQP controller for a RobotModel:

    Controller(model, "examples/panda_stack.yaml")    # a configuration file (docs/configuration.md)
    Controller(model, yaml="layout: augmented\n...")  # the same as text
    Controller(model)                                 # the default stack of DESIGN.md
    Controller(model, stack=ahqp.StackBuilder(...))   # built in Python (ahqp.StackBuilder)

Call reset(q, dq) with the measured state first, then tick(q, dq) once per period dt; tick
returns the torque command tau (N m) and leaves the tick's data in the properties (q_d, dq_d,
xdot_d, X_Wd, behaviour, e_q, status, ...). The tick releases the GIL and does not allocate in
C++; q and dq as contiguous float64 arrays are read without a copy.)doc")
      .def(py::init([](std::shared_ptr<PyModel> model, const std::optional<std::string>& config,
                       const std::optional<std::string>& yaml, const std::string& source) {
             if (config && yaml)
               throw py::value_error("give a configuration file or yaml, not both");
             io::ControllerConfig c =
                 config ? io::load_controller_config(*config, model->model)
                        : io::parse_controller_config(yaml ? *yaml : std::string("{}"), source,
                                                      model->model);
             return make_controller(std::move(model), std::move(c));
           }),
           py::arg("model"), py::arg("config") = py::none(), py::kw_only(),
           py::arg("yaml") = py::none(), py::arg("source") = "<yaml>")
      .def(
          "reset",
          [](PyController& c, const Eigen::Ref<const Eigen::VectorXd>& q,
             const Eigen::Ref<const Eigen::VectorXd>& dq) {
            const int n = c.model->model.num_joints();
            check_size(q, n, "q");
            check_size(dq, n, "dq");
            c.controller->reset(q, dq);
          },
          py::arg("q"), py::arg("dq"),
          "Re-anchors at the measured state (q_d = q, x_d = x_a); call before the first tick.")
      .def(
          "tick",
          [](PyController& c, const Eigen::Ref<const Eigen::VectorXd>& q,
             const Eigen::Ref<const Eigen::VectorXd>& dq, py::object out) -> py::object {
            const int n = c.model->model.num_joints();
            check_size(q, n, "q");
            check_size(dq, n, "dq");
            double* destination = nullptr;
            if (!out.is_none()) {
              // Checked before the tick, so that a bad `out` changes nothing.
              if (!py::isinstance<py::array_t<double>>(out)) {
                throw py::type_error("out: expected a float64 numpy array");
              }
              auto array = out.cast<py::array>();
              const bool contiguous = (array.flags() & py::array::c_style) != 0;
              if (array.ndim() != 1 || array.size() != n || !contiguous || !array.writeable()) {
                throw py::value_error("out: expected a writeable contiguous array of " +
                                      std::to_string(n) + " float64");
              }
              destination = static_cast<double*>(array.mutable_data());
            }
            {
              py::gil_scoped_release release;
              c.controller->tick(q, dq);
            }
            const Eigen::VectorXd& tau = c.controller->data().tau;
            if (destination == nullptr) return vector_copy(tau);
            std::copy(tau.data(), tau.data() + n, destination);
            return out;
          },
          py::arg("q"), py::arg("dq"), py::arg("out") = py::none(),
          "One control tick from the measured q (rad), dq (rad/s); returns tau (N m), a new array, "
          "or `out` (a float64 array of n) written in place. A fault (NaN measurement, invalid "
          "problem, ...) does not raise: status says it and tau is the safe state's command.")
      .def(
          "set_target",
          [](PyController& c, const Eigen::Vector3d& position,
             const std::optional<Eigen::Vector4d>& quaternion, py::object task) {
            tasks::TargetTask& t = target_task(c.controller->stack(), task);
            Eigen::Isometry3d X = t.target();
            X.translation() = position;
            if (quaternion) {
              const Eigen::Vector4d& w = *quaternion;
              Eigen::Quaterniond qn(w(0), w(1), w(2), w(3));
              if (!(qn.norm() > 0.0))
                throw py::value_error("quaternion: expected a non-zero quaternion");
              X.linear() = qn.normalized().toRotationMatrix();
            }
            if (!X.matrix().allFinite()) throw py::value_error("target: expected finite values");
            t.set_target(X);
          },
          py::arg("position"), py::arg("quaternion") = py::none(), py::arg("task") = py::none(),
          "Moves the target of (12) (m, W; quaternion w, x, y, z, default: kept). task: name or "
          "id of a target task (default: the first one).")
      .def(
          "target",
          [](PyController& c, py::object task) {
            return pose_matrix(target_task(c.controller->stack(), task).target());
          },
          py::arg("task") = py::none(), "The target pose as a 4 x 4 matrix.")
      .def(
          "set_payload",
          [](PyController& c, double mass, const Eigen::Vector3d& com,
             const std::optional<Eigen::Matrix3d>& inertia, double ramp_time) {
            robot::Payload p;
            p.mass = mass;
            p.com = com;
            if (inertia) p.inertia = *inertia;
            const robot::PayloadError e = c.controller->set_payload(p, ramp_time);
            if (e != robot::PayloadError::none)
              throw py::value_error("payload: " + std::string(robot::to_string(e)));
          },
          py::arg("mass"), py::arg("com") = Eigen::Vector3d::Zero().eval(),
          py::arg("inertia") = py::none(), py::arg("ramp_time") = 0.0,
          "Payload at the flange (kg; COM in m and inertia in kg m^2 about the COM, flange axes), "
          "ramped in over ramp_time seconds.")
      .def_property_readonly(
          "stack", [](PyController& c) -> Stack& { return c.controller->stack(); },
          py::return_value_policy::reference_internal)
      .def_property_readonly("model", [](const PyController& c) { return c.model; })
      .def_property_readonly("dt",
                             [](const PyController& c) { return c.controller->settings().dt; })
      .def_property_readonly("num_joints",
                             [](const PyController& c) { return c.model->model.num_joints(); })
      // The tick's data (copies).
      .def_property_readonly(
          "tau", [](const PyController& c) { return vector_copy(c.controller->data().tau); },
          "The command sent (after saturation and rate limiting), N m.")
      .def_property_readonly(
          "tau_unlimited",
          [](const PyController& c) { return vector_copy(c.controller->data().tau_unlimited); })
      .def_property_readonly(
          "q_d", [](const PyController& c) { return vector_copy(c.controller->data().q_d); })
      .def_property_readonly(
          "dq_d", [](const PyController& c) { return vector_copy(c.controller->data().dq_d); })
      .def_property_readonly(
          "ddq_d", [](const PyController& c) { return vector_copy(c.controller->data().ddq_d); })
      .def_property_readonly(
          "xdot_d", [](const PyController& c) { return vector_copy(c.controller->data().xdot_d); },
          "The Cartesian reference velocity (linear, angular; m/s, rad/s, W).")
      .def_property_readonly(
          "X_Wd", [](const PyController& c) { return pose_matrix(c.controller->data().X_Wd); },
          "The Cartesian reference pose x_d as a 4 x 4 matrix.")
      .def_property_readonly(
          "x_d", [](const PyController& c) { return pose7(c.controller->data().X_Wd); },
          "x_d as (x, y, z, qw, qx, qy, qz), the log's columns.")
      .def_property_readonly(
          "X_Wa",
          [](const PyController& c) { return pose_matrix(c.controller->data().context.X_Wa); },
          "The controlled frame at the measured q (x_a), 4 x 4.")
      .def_property_readonly(
          "chi", [](const PyController& c) { return vector_copy(c.controller->data().chi); },
          "The (blended) solution chi = [dq; xdot_d].")
      .def_property_readonly(
          "e_q", [](const PyController& c) { return c.controller->data().e_q; },
          "max |q - q_d| of the tick (rad).")
      .def_property_readonly(
          "behaviour",
          [](const PyController& c) {
            return std::string(controller::to_string(c.controller->data().behaviour));
          },
          "'constrained' or 'free'.")
      .def_property_readonly(
          "status",
          [](const PyController& c) {
            return std::string(controller::to_string(c.controller->data().status));
          })
      .def_property_readonly(
          "fault",
          [](const PyController& c) {
            return std::string(controller::to_string(c.controller->data().fault));
          })
      .def_property_readonly("safe_state",
                             [](const PyController& c) { return c.controller->data().safe_state; })
      .def_property_readonly("saturated",
                             [](const PyController& c) { return c.controller->data().saturated; })
      .def_property_readonly(
          "rate_limited", [](const PyController& c) { return c.controller->data().rate_limited; })
      .def_property_readonly(
          "solver_status",
          [](const PyController& c) {
            return std::string(solver::to_string(c.controller->data().solver_status));
          })
      .def_property_readonly("solve_us",
                             [](const PyController& c) { return c.controller->data().solve_us; })
      .def_property_readonly(
          "solver_iterations",
          [](const PyController& c) { return c.controller->data().solver_iterations; })
      .def_property_readonly(
          "in_transition", [](const PyController& c) { return c.controller->data().in_transition; })
      .def_property_readonly(
          "active_hard_rows",
          [](const PyController& c) { return c.controller->data().active_hard_rows; })
      .def_property_readonly(
          "t", [](const PyController& c) { return c.controller->data().t; },
          "Time since reset (s).")
      .def_property_readonly("ticks",
                             [](const PyController& c) { return c.controller->data().ticks; })
      .def_property_readonly(
          "counters",
          [](const PyController& c) {
            const auto& d = c.controller->data();
            py::dict out;
            out["ticks"] = d.ticks;
            out["tau_saturated_ticks"] = d.tau_saturated_ticks;
            out["rate_limited_ticks"] = d.rate_limited_ticks;
            out["active_inequality_ticks"] = d.active_inequality_ticks;
            out["safe_state_entries"] = d.safe_state_entries;
            out["bridged_ticks"] = d.bridged_ticks;
            return out;
          },
          "Counters since reset().")
      .def(
          "tick_data",
          [](const PyController& c) {
            const auto& d = c.controller->data();
            py::dict out;
            out["t"] = d.t;
            out["tau"] = vector_copy(d.tau);
            out["q_d"] = vector_copy(d.q_d);
            out["dq_d"] = vector_copy(d.dq_d);
            out["xdot_d"] = vector_copy(d.xdot_d);
            out["X_Wd"] = pose_matrix(d.X_Wd);
            out["behaviour"] = std::string(controller::to_string(d.behaviour));
            out["e_q"] = d.e_q;
            out["status"] = std::string(controller::to_string(d.status));
            out["solve_us"] = d.solve_us;
            out["in_transition"] = d.in_transition;
            return out;
          },
          "The last tick's data as one dict (t, tau, q_d, dq_d, xdot_d, X_Wd, behaviour, e_q, "
          "status, solve_us, in_transition).")
      .def_property_readonly(
          "switches",
          [](const PyController& c) {
            const auto& s = c.controller->supervisor();
            py::list out;
            for (int k = 0; k < std::min(s.num_events(), s.max_events()); ++k) {
              py::dict e;
              e["t"] = s.event(k).t;
              e["to"] = std::string(controller::to_string(s.event(k).to));
              e["e_q"] = s.event(k).e_q;
              out.append(e);
            }
            return out;
          },
          "The supervisor's switches since construction: [{'t', 'to', 'e_q'}].");
}

}  // namespace ahqp::python
