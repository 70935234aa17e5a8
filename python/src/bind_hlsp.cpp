// ahqp.hlsp: the hierarchical least-squares solver. Files and dicts go through the library's
// hlsp-v1 reader (io::read_hlsp_problem / parse_hlsp_problem), so errors read as the CLI's.
#include "common.hpp"

#include <ahqp/io/hlsp_json.hpp>
#include <ahqp/solver/hlsp_solver.hpp>

#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace ahqp::python {

namespace {

using solver::HlspCapacity;
using solver::HlspLevel;
using solver::HlspProblem;
using solver::HlspResult;
using solver::HlspSettings;
using solver::HlspSolver;
using solver::HlspStatus;
using solver::LevelCapacity;

using CapacityTuple = std::tuple<int, int, int>;

PyObject* g_hlsp_error = nullptr;  // ahqp.hlsp.HlspError, set at module initialisation

[[noreturn]] void raise_hlsp_error(const std::string& message) {
  PyErr_SetString(g_hlsp_error, message.c_str());
  throw py::error_already_set();
}

using io::invalid_input_message;

// The fields `ahqp hlsp solve` prints; x and violation as numpy arrays.
py::dict result_dict(const HlspResult& result, const HlspProblem& problem) {
  py::dict out;
  out["status"] = std::string(solver::to_string(result.status));
  out["x"] = vector_copy(result.x);
  py::array_t<double> violation(result.num_levels);
  py::list levels;
  for (int k = 0; k < result.num_levels; ++k) {
    const auto& level = result.levels[static_cast<std::size_t>(k)];
    violation.mutable_data()[k] = level.violation;
    py::dict entry;
    entry["name"] = problem.level(k).name();
    entry["violation"] = level.violation;
    entry["active_rows"] = level.active_rows;
    entry["iterations"] = level.iterations;
    entry["rank"] = level.rank;
    entry["restarted_cold"] = level.restarted_cold;
    entry["kept_factorisation"] = level.kept_factorisation;
    levels.append(entry);
  }
  out["violation"] = violation;
  out["iterations"] = result.iterations;
  out["solve_us"] = result.solve_us;
  out["levels"] = levels;
  return out;
}

const HlspResult& solve_released(HlspSolver& solver, const HlspProblem& problem) {
  py::gil_scoped_release release;
  return solver.solve(problem);
}

// Solves a freshly read problem with a solver of its own capacity, as `ahqp hlsp solve` does.
py::dict solve_instance(const io::HlspInstance& instance, const std::string& source) {
  HlspSolver solver(instance.problem.capacity());
  const HlspResult& result = solve_released(solver, instance.problem);
  if (result.status == HlspStatus::kInvalidInput) {
    raise_hlsp_error(source + ": " + invalid_input_message(result, instance.problem));
  }
  return result_dict(result, instance.problem);
}

template <class F>
auto translate_file_errors(F&& f) {
  try {
    return f();
  } catch (const io::HlspFileError& e) {
    raise_hlsp_error(e.what());
  }
}

py::object reference_object(const io::HlspReference& reference) {
  if (!reference.present) return py::none();
  py::dict out;
  out["x"] = reference.x.size() > 0 ? py::object(vector_copy(reference.x)) : py::object(py::none());
  out["x_unique"] = reference.x_unique;
  out["violation"] = reference.violation;
  return out;
}

py::object problem_object(io::HlspInstance instance) {
  auto problem = std::make_shared<HlspProblem>(std::move(instance.problem));
  py::object out = py::cast(problem);
  out.attr("name") = instance.name;
  out.attr("kind") = instance.kind;
  out.attr("reference") = reference_object(instance.reference);
  return out;
}

HlspCapacity make_capacity(int n, const std::vector<CapacityTuple>& levels) {
  if (n < 1) throw py::value_error("n: expected an integer >= 1, got " + std::to_string(n));
  HlspCapacity capacity;
  capacity.num_variables = n;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const auto [e, i, b] = levels[k];
    if (e < 0 || i < 0 || b < 0) {
      throw py::value_error("levels[" + std::to_string(k) +
                            "]: expected row counts (equalities, inequalities, bounds) >= 0");
    }
    capacity.levels.push_back(LevelCapacity{e, i, b});
  }
  return capacity;
}

py::tuple capacity_tuple(const HlspCapacity& capacity) {
  py::list levels;
  for (const auto& c : capacity.levels)
    levels.append(py::make_tuple(c.max_equalities, c.max_inequalities, c.max_bounds));
  return py::make_tuple(capacity.num_variables, levels);
}

void apply_settings(HlspSettings& s, const py::kwargs& kwargs) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::cast<std::string>(key);
    if (name == "max_iterations") {
      s.max_iterations = py::cast<int>(value);
    } else if (name == "rank_tolerance") {
      s.rank_tolerance = py::cast<double>(value);
    } else if (name == "feasibility_tolerance") {
      s.feasibility_tolerance = py::cast<double>(value);
    } else if (name == "dual_tolerance") {
      s.dual_tolerance = py::cast<double>(value);
    } else if (name == "warm_start") {
      s.warm_start = py::cast<bool>(value);
    } else if (name == "warm_changes_per_row") {
      s.warm_changes_per_row = py::cast<int>(value);
    } else if (name == "keep_factorisation") {
      s.keep_factorisation = py::cast<bool>(value);
    } else {
      throw py::type_error("unknown solver setting '" + name +
                           "' (expected max_iterations, rank_tolerance, feasibility_tolerance, "
                           "dual_tolerance, warm_start, warm_changes_per_row or "
                           "keep_factorisation)");
    }
  }
  if (s.validate() != solver::HlspError::kNone) {
    throw py::value_error("solver settings: " + std::string(solver::to_string(s.validate())));
  }
}

py::dict settings_dict(const HlspSettings& s) {
  py::dict out;
  out["max_iterations"] = s.max_iterations;
  out["rank_tolerance"] = s.rank_tolerance;
  out["feasibility_tolerance"] = s.feasibility_tolerance;
  out["dual_tolerance"] = s.dual_tolerance;
  out["warm_start"] = s.warm_start;
  out["warm_changes_per_row"] = s.warm_changes_per_row;
  out["keep_factorisation"] = s.keep_factorisation;
  return out;
}

// Copies rows given as arrays into a level (resizing it); None leaves that kind empty.
void set_rows(HlspLevel& level, std::optional<Eigen::MatrixXd> A, std::optional<Eigen::VectorXd> b,
              std::optional<Eigen::MatrixXd> C, std::optional<Eigen::VectorXd> lower,
              std::optional<Eigen::VectorXd> upper, std::optional<Eigen::VectorXi> bound_index,
              std::optional<Eigen::VectorXd> bound_coefficient,
              std::optional<Eigen::VectorXd> bound_lower,
              std::optional<Eigen::VectorXd> bound_upper, int n) {
  const auto rows = [](const auto& v) { return v ? static_cast<int>(v->rows()) : 0; };
  const int ne = rows(A), ni = rows(C), nb = rows(bound_index);
  auto check = [](bool ok, const std::string& what) {
    if (!ok) throw py::value_error(what);
  };
  if (A) check(A->cols() == n, "A: expected " + std::to_string(n) + " columns");
  check(rows(b) == ne, "b: expected one entry per row of A");
  if (C) check(C->cols() == n, "C: expected " + std::to_string(n) + " columns");
  const double inf = std::numeric_limits<double>::infinity();
  check(!lower || rows(lower) == ni, "lower: expected one entry per row of C");
  check(!upper || rows(upper) == ni, "upper: expected one entry per row of C");
  check(!bound_coefficient || rows(bound_coefficient) == nb,
        "bound_coefficient: expected one entry per bound_index");
  check(!bound_lower || rows(bound_lower) == nb, "bound_lower: expected one entry per bound_index");
  check(!bound_upper || rows(bound_upper) == nb, "bound_upper: expected one entry per bound_index");
  if (level.resize(ne, ni, nb) != solver::HlspError::kNone) {
    const auto& c = level.capacity();
    throw py::value_error("capacity exceeded: the level holds at most " +
                          std::to_string(c.max_equalities) + " equalities, " +
                          std::to_string(c.max_inequalities) + " inequalities and " +
                          std::to_string(c.max_bounds) + " bounds");
  }
  if (ne > 0) {
    level.A() = *A;
    level.b() = *b;
  }
  if (ni > 0) {
    level.C() = *C;
    level.lower() = lower ? *lower : Eigen::VectorXd::Constant(ni, -inf);
    level.upper() = upper ? *upper : Eigen::VectorXd::Constant(ni, inf);
  }
  if (nb > 0) {
    level.bound_index() = *bound_index;
    level.bound_coefficient() = bound_coefficient ? *bound_coefficient : Eigen::VectorXd::Ones(nb);
    level.bound_lower() = bound_lower ? *bound_lower : Eigen::VectorXd::Constant(nb, -inf);
    level.bound_upper() = bound_upper ? *bound_upper : Eigen::VectorXd::Constant(nb, inf);
  }
}

// A solver that keeps its workspace and warm start across calls.
class PySolver {
 public:
  PySolver(const HlspCapacity& capacity, const py::kwargs& kwargs) : capacity_(capacity) {
    HlspSettings settings;
    apply_settings(settings, kwargs);
    solver_ = std::make_unique<HlspSolver>(capacity_, settings);
  }

  py::dict solve(const HlspProblem& problem) {
    const HlspResult& result = solve_released(*solver_, problem);
    if (result.status == HlspStatus::kInvalidInput) {
      raise_hlsp_error(invalid_input_message(result, problem));
    }
    return result_dict(result, problem);
  }

  HlspSolver& solver() { return *solver_; }
  const HlspCapacity& capacity() const { return capacity_; }

 private:
  HlspCapacity capacity_;
  std::unique_ptr<HlspSolver> solver_;
};

}  // namespace

void bind_hlsp(py::module_& m) {
  py::module_ h = m.def_submodule("hlsp", "The hierarchical least-squares solver (hlsp-v1).");
  auto& error = py::register_exception<io::HlspFileError>(h, "HlspError", PyExc_ValueError);
  g_hlsp_error = error.ptr();
  error.attr("__doc__") =
      "A problem that cannot be read or solved: the message is the one `ahqp hlsp solve` prints "
      "after its prefix, e.g. 'p.json: levels[2].C[1]: expected 13 numbers, got 12'.";

  py::class_<HlspLevel>(h, "Level", R"doc(
One priority level of a Problem. The row blocks A, b, C, lower, upper, bound_index,
bound_coefficient, bound_lower, bound_upper are numpy views (no copy) of the level's storage:
writing into them changes the problem. A view has the row counts of the moment it was taken; take
new views after resize().)doc")
      .def_property("name", &HlspLevel::name, &HlspLevel::set_name)
      .def_readwrite("damping", &HlspLevel::damping, "Damping rho >= 0 of the level (0: exact).")
      .def_property_readonly("num_equalities", &HlspLevel::num_equalities)
      .def_property_readonly("num_inequalities", &HlspLevel::num_inequalities)
      .def_property_readonly("num_bounds", &HlspLevel::num_bounds)
      .def_property_readonly(
          "capacity",
          [](const HlspLevel& l) {
            const auto& c = l.capacity();
            return py::make_tuple(c.max_equalities, c.max_inequalities, c.max_bounds);
          },
          "(max equalities, max inequalities, max bounds), fixed at construction.")
      .def(
          "resize",
          [](HlspLevel& l, int ne, int ni, int nb) {
            if (l.resize(ne, ni, nb) != solver::HlspError::kNone)
              throw py::value_error("capacity exceeded");
          },
          py::arg("num_equalities"), py::arg("num_inequalities"), py::arg("num_bounds"),
          "Selects the row counts used (within the capacity); never allocates.")
      .def(
          "set_rows",
          [](HlspLevel& l, std::optional<Eigen::MatrixXd> A, std::optional<Eigen::VectorXd> b,
             std::optional<Eigen::MatrixXd> C, std::optional<Eigen::VectorXd> lower,
             std::optional<Eigen::VectorXd> upper, std::optional<Eigen::VectorXi> bound_index,
             std::optional<Eigen::VectorXd> bound_coefficient,
             std::optional<Eigen::VectorXd> bound_lower,
             std::optional<Eigen::VectorXd> bound_upper) {
            const int n = l.A().cols();
            set_rows(l, std::move(A), std::move(b), std::move(C), std::move(lower),
                     std::move(upper), std::move(bound_index), std::move(bound_coefficient),
                     std::move(bound_lower), std::move(bound_upper), n);
          },
          py::kw_only(), py::arg("A") = py::none(), py::arg("b") = py::none(),
          py::arg("C") = py::none(), py::arg("lower") = py::none(), py::arg("upper") = py::none(),
          py::arg("bound_index") = py::none(), py::arg("bound_coefficient") = py::none(),
          py::arg("bound_lower") = py::none(), py::arg("bound_upper") = py::none(),
          R"doc(Resizes the level to the rows given and copies them in. Missing lower/upper
(or bound_lower/bound_upper) mean -inf/+inf; bound_coefficient defaults to 1.)doc")
      .def_property_readonly(
          "A", [](py::object self) { return matrix_view(self.cast<HlspLevel&>().A(), self); },
          "Equality rows A x = b (view).")
      .def_property_readonly(
          "b", [](py::object self) { return matrix_view(self.cast<HlspLevel&>().b(), self); })
      .def_property_readonly(
          "C", [](py::object self) { return matrix_view(self.cast<HlspLevel&>().C(), self); },
          "General inequality rows lower <= C x <= upper (view).")
      .def_property_readonly(
          "lower",
          [](py::object self) { return matrix_view(self.cast<HlspLevel&>().lower(), self); })
      .def_property_readonly(
          "upper",
          [](py::object self) { return matrix_view(self.cast<HlspLevel&>().upper(), self); })
      .def_property_readonly(
          "bound_index",
          [](py::object self) { return matrix_view(self.cast<HlspLevel&>().bound_index(), self); },
          "Bound rows bound_lower <= bound_coefficient * x[bound_index] <= bound_upper (int32).")
      .def_property_readonly("bound_coefficient",
                             [](py::object self) {
                               return matrix_view(self.cast<HlspLevel&>().bound_coefficient(),
                                                  self);
                             })
      .def_property_readonly(
          "bound_lower",
          [](py::object self) { return matrix_view(self.cast<HlspLevel&>().bound_lower(), self); })
      .def_property_readonly("bound_upper", [](py::object self) {
        return matrix_view(self.cast<HlspLevel&>().bound_upper(), self);
      });

  py::class_<HlspProblem, std::shared_ptr<HlspProblem>>(h, "Problem", py::dynamic_attr(), R"doc(
A hierarchical least-squares problem sized once: Problem(n, levels) with levels a list of
(max_equalities, max_inequalities, max_bounds) per level, or Problem.from_dict / from_file (the
hlsp-v1 reader; rows of C with one non-zero entry become bound rows). A problem read from a file
or dict carries `name`, `kind` and `reference` (None or a dict) attributes.)doc")
      .def(py::init([](int n, const std::vector<CapacityTuple>& levels) {
             auto p = std::make_shared<HlspProblem>(make_capacity(n, levels));
             return p;
           }),
           py::arg("n"), py::arg("levels"))
      .def_static(
          "from_file",
          [](const std::string& path) {
            return problem_object(
                translate_file_errors([&] { return io::read_hlsp_problem(path); }));
          },
          py::arg("path"), "Reads an hlsp-v1 file (errors as `ahqp hlsp solve`'s).")
      .def_static(
          "_from_json_text",
          [](const std::string& text, const std::string& source) {
            return problem_object(
                translate_file_errors([&] { return io::parse_hlsp_problem(text, source); }));
          },
          py::arg("text"), py::arg("source"))
      .def_property_readonly("num_variables", &HlspProblem::num_variables)
      .def_property(
          "num_levels", &HlspProblem::num_levels,
          [](HlspProblem& p, int k) {
            if (p.set_num_levels(k) != solver::HlspError::kNone)
              throw py::value_error("num_levels: expected 0.." + std::to_string(p.max_levels()));
          },
          "Levels used by a solve (the first num_levels of max_levels).")
      .def_property_readonly("max_levels", &HlspProblem::max_levels)
      .def_property_readonly(
          "capacity", [](const HlspProblem& p) { return capacity_tuple(p.capacity()); },
          "(n, [(max_equalities, max_inequalities, max_bounds), ...]).")
      .def("__len__", &HlspProblem::num_levels)
      .def(
          "level",
          [](HlspProblem& p, int k) -> HlspLevel& {
            if (k < 0) k += p.max_levels();
            if (k < 0 || k >= p.max_levels()) throw py::index_error("level index out of range");
            return p.level(k);
          },
          py::return_value_policy::reference_internal, py::arg("k"))
      .def(
          "__getitem__",
          [](HlspProblem& p, int k) -> HlspLevel& {
            if (k < 0) k += p.num_levels();
            if (k < 0 || k >= p.num_levels()) throw py::index_error("level index out of range");
            return p.level(k);
          },
          py::return_value_policy::reference_internal)
      .def(
          "validate",
          [](const HlspProblem& p) {
            int level = -1;
            const solver::HlspError e = p.validate(&level);
            if (e == solver::HlspError::kNone) return;
            HlspResult r;
            r.error = e;
            r.invalid_level = level;
            raise_hlsp_error(invalid_input_message(r, p));
          },
          "Raises HlspError when the solver would refuse the problem.");

  py::class_<PySolver>(h, "Solver", R"doc(
A solver that keeps its workspace (allocated once, for the capacity given) and its warm start
(the active set of the previous solve) across calls.

    Solver(problem, **settings)        # capacity of a Problem
    Solver(n, levels, **settings)      # capacity (n, [(max_eq, max_ineq, max_bounds), ...])

settings: max_iterations, rank_tolerance, feasibility_tolerance, dual_tolerance, warm_start,
warm_changes_per_row, keep_factorisation (docs/solver.md). Each entry of the result's "levels"
also says whether the anti-cycling guard restarted that level cold ("restarted_cold") and whether
its warm start updated the hard factorisation kept from the level above ("kept_factorisation"). solve(problem) on a Problem reads its storage in place (no
copy) and releases the GIL while it runs.)doc")
      .def(py::init([](const HlspProblem& p, const py::kwargs& kw) {
             return std::make_unique<PySolver>(p.capacity(), kw);
           }),
           py::arg("problem"))
      .def(py::init([](int n, const std::vector<CapacityTuple>& levels, const py::kwargs& kw) {
             return std::make_unique<PySolver>(make_capacity(n, levels), kw);
           }),
           py::arg("n"), py::arg("levels"))
      .def(
          "solve",
          [](PySolver& s, py::object problem) {
            if (py::isinstance<HlspProblem>(problem)) return s.solve(problem.cast<HlspProblem&>());
            // A dict (json.load's structure, lists or numpy arrays): through the hlsp-v1 reader.
            py::object parsed =
                py::module_::import("ahqp.hlsp").attr("Problem").attr("from_dict")(problem);
            return s.solve(parsed.cast<HlspProblem&>());
          },
          py::arg("problem"), R"doc(
Solves a Problem (in place, no copy) or an hlsp-v1 dict, warm-started from the previous solve.
Returns the dict of ahqp.hlsp.solve; raises HlspError when the problem is invalid (or larger than
the capacity).)doc")
      .def(
          "reset_warm_start", [](PySolver& s) { s.solver().reset_warm_start(); },
          "Forgets the active set: the next solve starts cold.")
      .def_property_readonly("capacity",
                             [](const PySolver& s) { return capacity_tuple(s.capacity()); })
      .def_property(
          "settings", [](PySolver& s) { return settings_dict(s.solver().settings()); },
          [](PySolver& s, const py::dict& d) {
            HlspSettings settings = s.solver().settings();
            apply_settings(settings, py::kwargs(d));
            s.solver().settings() = settings;
          },
          "The settings as a dict; assign a dict (of some of them) to change them.")
      .def_property_readonly(
          "x",
          [](py::object self) {
            const Eigen::VectorXd& x = self.cast<PySolver&>().solver().result().x;
            py::array_t<double> view({x.size()}, {static_cast<py::ssize_t>(sizeof(double))},
                                     x.data(), self);
            py::detail::array_proxy(view.ptr())->flags &=
                ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
            return view;
          },
          "The last solution, a read-only view (no copy) that the next solve overwrites.");

  h.def(
      "solve_file",
      [](const std::string& path) {
        const io::HlspInstance instance =
            translate_file_errors([&] { return io::read_hlsp_problem(path); });
        return solve_instance(instance, path);
      },
      py::arg("path"), R"doc(
Solves an hlsp-v1 file as `ahqp hlsp solve FILE` does and returns its fields: status, x (numpy),
violation (numpy, one per level), iterations, solve_us, levels (name, violation, active_rows,
iterations, rank, restarted_cold, kept_factorisation). Raises HlspError with the CLI's message.)doc");
  h.def(
      "_solve_json_text",
      [](const std::string& text, const std::string& source) {
        const io::HlspInstance instance =
            translate_file_errors([&] { return io::parse_hlsp_problem(text, source); });
        return solve_instance(instance, source);
      },
      py::arg("text"), py::arg("source"));
}

}  // namespace ahqp::python
