#include <ahqp/io/hlsp_json.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

namespace ahqp::io {

namespace {

using nlohmann::json;
using solver::HlspCapacity;
using solver::HlspLevel;
using solver::HlspProblem;
using solver::LevelCapacity;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string file_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Errors name the file and a JSON path such as `ticks[3].levels[2].C[1]`.
class Context {
 public:
  explicit Context(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    std::string message = file_ + ": " + (where.empty() ? "" : where + ": ") + what;
    // One line: a control character quoted from the file (a "\n" in a string) shows as '?'.
    for (char& c : message) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    }
    throw HlspFileError(message);
  }

 private:
  std::string file_;
};

std::string describe(const json& value) {
  if (value.is_null()) return "null";
  if (value.is_string()) return "a string";
  if (value.is_boolean()) return "a boolean";
  if (value.is_array()) return "a list";
  if (value.is_object()) return "an object";
  return "a number";
}

double number(const Context& ctx, const json& value, const std::string& where) {
  if (!value.is_number()) ctx.fail(where, "expected a number, got " + describe(value));
  const double v = value.get<double>();
  if (!std::isfinite(v)) ctx.fail(where, "expected a finite number");
  if (std::abs(v) > kMaxHlspMagnitude) {
    std::ostringstream what;
    what << "expected a number of magnitude <= " << kMaxHlspMagnitude << " (products and squares "
         << "of larger ones overflow a double), got " << v;
    ctx.fail(where, what.str());
  }
  return v;
}

// A bound: a finite number or null (−∞ for lower, +∞ for upper).
double bound(const Context& ctx, const json& value, const std::string& where, double absent) {
  if (value.is_null()) return absent;
  return number(ctx, value, where);
}

const json& list(const Context& ctx, const json& parent, const char* key,
                 const std::string& where) {
  static const json kEmpty = json::array();
  const auto it = parent.find(key);
  if (it == parent.end()) return kEmpty;
  if (!it->is_array()) ctx.fail(where + key, "expected a list, got " + describe(*it));
  return *it;
}

void check_rows(const Context& ctx, const json& rows, int n, const std::string& where) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (!rows[i].is_array()) ctx.fail(at, "expected a list of " + std::to_string(n) + " numbers");
    if (static_cast<int>(rows[i].size()) != n) {
      ctx.fail(at,
               "expected " + std::to_string(n) + " numbers, got " + std::to_string(rows[i].size()));
    }
    for (std::size_t j = 0; j < rows[i].size(); ++j) {
      number(ctx, rows[i][j], at + "[" + std::to_string(j) + "]");
    }
  }
}

void check_length(const Context& ctx, const json& values, std::size_t expected,
                  const std::string& where, const char* rows_name) {
  if (values.size() != expected) {
    ctx.fail(where, "expected " + std::to_string(expected) + " entries (one per row of " +
                        rows_name + "), got " + std::to_string(values.size()));
  }
}

// The Euclidean norm of a row, without underflow or overflow (rows of 1e-200 are not zero).
double row_norm(const json& row) {
  double biggest = 0.0;
  for (const json& v : row) biggest = std::max(biggest, std::abs(v.get<double>()));
  if (biggest == 0.0) return 0.0;
  double sum = 0.0;
  for (const json& v : row) sum += (v.get<double>() / biggest) * (v.get<double>() / biggest);
  return biggest * std::sqrt(sum);
}

int nonzero_column(const json& row) {
  int column = -1;
  for (std::size_t j = 0; j < row.size(); ++j) {
    if (row[j].get<double>() != 0.0) {
      if (column >= 0) return -1;
      column = static_cast<int>(j);
    }
  }
  return column;
}

// Validates one level object and returns its capacity (bound rows split out of C).
LevelCapacity check_level(const Context& ctx, const json& level, int n, const std::string& where) {
  if (!level.is_object()) ctx.fail(where, "expected an object, got " + describe(level));
  const std::string at = where + ".";
  const json& A = list(ctx, level, "A", at);
  const json& b = list(ctx, level, "b", at);
  const json& C = list(ctx, level, "C", at);
  const json& lower = list(ctx, level, "lower", at);
  const json& upper = list(ctx, level, "upper", at);
  check_rows(ctx, A, n, at + "A");
  check_length(ctx, b, A.size(), at + "b", "A");
  for (std::size_t i = 0; i < b.size(); ++i) number(ctx, b[i], at + "b[" + std::to_string(i) + "]");
  check_rows(ctx, C, n, at + "C");
  check_length(ctx, lower, C.size(), at + "lower", "C");
  check_length(ctx, upper, C.size(), at + "upper", "C");
  LevelCapacity capacity;
  capacity.max_equalities = static_cast<int>(A.size());
  for (std::size_t i = 0; i < C.size(); ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    const double lo = bound(ctx, lower[i], at + "lower" + index, -kInf);
    const double up = bound(ctx, upper[i], at + "upper" + index, kInf);
    if (lo > up) {
      std::ostringstream what;
      what.precision(17);
      what << "lower" << index << " > upper" << index << " (" << lo << " > " << up << ")";
      ctx.fail(where, what.str());
    }
    if (nonzero_column(C[i]) >= 0) {
      ++capacity.max_bounds;
    } else {
      ++capacity.max_inequalities;
    }
  }
  if (const auto it = level.find("damping"); it != level.end()) {
    const double rho = number(ctx, *it, at + "damping");
    if (rho < 0.0) ctx.fail(at + "damping", "expected a number >= 0");
  }
  // Rows whose norms span more than the solver's rank tolerance can resolve: the small ones would
  // be taken for zero (and a solution reported optimal that ignores them). Refused, with the rows.
  double smallest = kInf, largest = 0.0;
  std::string smallest_at, largest_at;
  const auto consider = [&](const json& rows, const char* name) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double norm = row_norm(rows[i]);
      if (norm == 0.0) continue;
      const std::string here = at + name + "[" + std::to_string(i) + "]";
      if (norm < smallest) {
        smallest = norm;
        smallest_at = here;
      }
      if (norm > largest) {
        largest = norm;
        largest_at = here;
      }
    }
  };
  consider(A, "A");
  consider(C, "C");
  if (largest > kMaxHlspRowNormRatio * smallest) {
    std::ostringstream what;
    what.precision(3);
    what << "badly scaled: row norms from " << smallest << " (" << smallest_at << ") to " << largest
         << " (" << largest_at << ") span more than " << kMaxHlspRowNormRatio
         << ", below the solver's rank resolution; rescale the rows";
    ctx.fail(where, what.str());
  }
  return capacity;
}

// Fills `out` (with capacity at least check_level's answer) from a checked level object.
void fill_level(const json& level, HlspLevel& out) {
  static const json kEmpty = json::array();
  auto get = [&](const char* key) -> const json& {
    const auto it = level.find(key);
    return it == level.end() ? kEmpty : *it;
  };
  const json& A = get("A");
  const json& b = get("b");
  const json& C = get("C");
  const json& lower = get("lower");
  const json& upper = get("upper");
  int num_general = 0;
  int num_bounds = 0;
  for (const json& row : C) (nonzero_column(row) >= 0 ? num_bounds : num_general)++;
  out.resize(static_cast<int>(A.size()), num_general, num_bounds);
  for (std::size_t i = 0; i < A.size(); ++i) {
    for (std::size_t j = 0; j < A[i].size(); ++j) out.A()(i, j) = A[i][j].get<double>();
    out.b()(i) = b[i].get<double>();
  }
  int g = 0;
  int s = 0;
  for (std::size_t i = 0; i < C.size(); ++i) {
    const double lo = lower[i].is_null() ? -kInf : lower[i].get<double>();
    const double up = upper[i].is_null() ? kInf : upper[i].get<double>();
    const int column = nonzero_column(C[i]);
    if (column >= 0) {
      out.bound_index()(s) = column;
      out.bound_coefficient()(s) = C[i][column].get<double>();
      out.bound_lower()(s) = lo;
      out.bound_upper()(s) = up;
      ++s;
    } else {
      for (std::size_t j = 0; j < C[i].size(); ++j) out.C()(g, j) = C[i][j].get<double>();
      out.lower()(g) = lo;
      out.upper()(g) = up;
      ++g;
    }
  }
  const auto name = level.find("name");
  out.set_name(name != level.end() && name->is_string() ? name->get<std::string>() : std::string{});
  const auto damping = level.find("damping");
  out.damping = damping != level.end() ? damping->get<double>() : 0.0;
}

// A level whose rows are all tiny or all huge is multiplied through by a power of two (exact in
// floating point) that brings its largest row norm near 1: the level's least-squares optimum and
// its feasible set are unchanged, and the solver's tolerances (relative to 1 in places) see a
// well-scaled level. Returns the factor (1: untouched); the level's violation is divided by it.
double scale_level(HlspLevel& level) {
  if (level.damping != 0.0) return 1.0;  // a damped level's balance would change
  double largest = 0.0;
  for (int i = 0; i < level.A().rows(); ++i) {
    largest = std::max(largest, level.A().row(i).stableNorm());
  }
  for (int i = 0; i < level.C().rows(); ++i) {
    largest = std::max(largest, level.C().row(i).stableNorm());
  }
  for (int i = 0; i < level.bound_coefficient().size(); ++i) {
    largest = std::max(largest, std::abs(level.bound_coefficient()(i)));
  }
  if (largest == 0.0 || (largest >= kHlspScaleLow && largest <= kHlspScaleHigh)) return 1.0;
  const double s = std::ldexp(1.0, -std::ilogb(largest));
  level.A() *= s;
  level.b() *= s;
  level.C() *= s;
  level.lower() *= s;
  level.upper() *= s;
  level.bound_coefficient() *= s;
  level.bound_lower() *= s;
  level.bound_upper() *= s;
  return s;
}

HlspReference read_reference(const Context& ctx, const json& parent, int n, std::size_t levels,
                             const std::string& where) {
  HlspReference reference;
  const auto it = parent.find("reference");
  if (it == parent.end() || it->is_null()) return reference;
  const std::string at = where + "reference";
  if (!it->is_object()) ctx.fail(at, "expected an object, got " + describe(*it));
  reference.present = true;
  if (const auto x = it->find("x"); x != it->end()) {
    if (!x->is_array() || static_cast<int>(x->size()) != n) {
      ctx.fail(at + ".x", "expected " + std::to_string(n) + " numbers");
    }
    reference.x.resize(n);
    for (int j = 0; j < n; ++j)
      reference.x(j) = number(ctx, (*x)[j], at + ".x[" + std::to_string(j) + "]");
  }
  if (const auto u = it->find("x_unique"); u != it->end() && u->is_boolean()) {
    reference.x_unique = u->get<bool>();
  }
  if (const auto v = it->find("violation"); v != it->end()) {
    if (!v->is_array() || v->size() != levels) {
      ctx.fail(at + ".violation",
               "expected " + std::to_string(levels) + " numbers (one per level)");
    }
    for (std::size_t k = 0; k < levels; ++k) {
      reference.violation.push_back(
          number(ctx, (*v)[k], at + ".violation[" + std::to_string(k) + "]"));
    }
  }
  return reference;
}

json parse_text(const std::string& text, const Context& ctx) {
  // Duplicate keys: nlohmann keeps the last value silently; every reader of the project refuses
  // them (issue 11.4), so the parser's key events are checked against the keys of each open object.
  struct OpenObject {
    std::set<std::string> keys;
    std::string reading;  // the key whose value is being read (the parent of a nested object)
  };
  std::vector<OpenObject> open_objects;
  std::string duplicate, duplicate_parent;
  const json::parser_callback_t check_keys = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) {
      open_objects.emplace_back();
    } else if (event == json::parse_event_t::object_end && !open_objects.empty()) {
      open_objects.pop_back();
    } else if (event == json::parse_event_t::key && !open_objects.empty() && parsed.is_string()) {
      const std::string& key = parsed.get_ref<const std::string&>();
      if (!open_objects.back().keys.insert(key).second && duplicate.empty()) {
        duplicate = key;
        if (open_objects.size() >= 2)
          duplicate_parent = open_objects[open_objects.size() - 2].reading;
      }
      open_objects.back().reading = key;
    }
    return true;
  };
  json parsed;
  try {
    parsed = json::parse(text, check_keys);
  } catch (const json::parse_error& e) {
    // Report the line and column of the byte where parsing stopped.
    const std::size_t byte = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const std::size_t line =
        1 + static_cast<std::size_t>(
                std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(byte), '\n'));
    const std::size_t line_start = text.rfind('\n', byte == 0 ? 0 : byte - 1);
    const std::size_t column = line_start == std::string::npos ? byte + 1 : byte - line_start;
    std::string what =
        "invalid JSON at line " + std::to_string(line) + ", column " + std::to_string(column);
    const std::string near = text.substr(byte, 8);
    if (near.rfind("NaN", 0) == 0 || near.rfind("Infinity", 0) == 0 ||
        near.rfind("-Infinity", 0) == 0 || near.rfind("nan", 0) == 0 || near.rfind("inf", 0) == 0) {
      what += ": NaN and Infinity are not allowed (every number must be finite)";
    } else {
      what += " (the file is not valid JSON)";
    }
    ctx.fail("", what);
  } catch (const json::out_of_range& e) {
    // A number too large for a double (e.g. 1e1299): nlohmann reports it as out_of_range.
    ctx.fail("", std::string("a number does not fit a double (") + e.what() + ")");
  }
  if (!duplicate.empty()) {
    ctx.fail("",
             "duplicate key \"" + duplicate + "\"" +
                 (duplicate_parent.empty() ? std::string()
                                           : " (in an object under \"" + duplicate_parent + "\")") +
                 ": each key may be given once in an object (the first value would be lost)");
  }
  return parsed;
}

json parse_file(const std::string& path, const Context& ctx) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ctx.fail("", "cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_text(buffer.str(), ctx);
}

int read_n(const Context& ctx, const json& root) {
  const auto it = root.find("n");
  if (it == root.end()) ctx.fail("n", "missing");
  if (!it->is_number_integer()) ctx.fail("n", "expected an integer, got " + describe(*it));
  const long long n = it->get<long long>();
  if (n < 1 || n > kMaxHlspVariables) {
    ctx.fail("n", "expected an integer in [1, " + std::to_string(kMaxHlspVariables) +
                      "] (the size cap: the solver's workspace grows as n^2), got " +
                      std::to_string(n));
  }
  return static_cast<int>(n);
}

std::string read_format(const Context& ctx, const json& root) {
  if (!root.is_object()) ctx.fail("", "expected a JSON object at the top level");
  const auto it = root.find("format");
  if (it == root.end()) ctx.fail("format", "missing (expected \"hlsp-v1\" or \"hlsp-seq-v1\")");
  if (!it->is_string()) ctx.fail("format", "expected a string, got " + describe(*it));
  return it->get<std::string>();
}

const json& levels_of(const Context& ctx, const json& parent, const std::string& where) {
  const auto it = parent.find("levels");
  if (it == parent.end()) ctx.fail(where + "levels", "missing");
  if (!it->is_array()) ctx.fail(where + "levels", "expected a list, got " + describe(*it));
  return *it;
}

std::string string_or_empty(const json& root, const char* key) {
  const auto it = root.find(key);
  return it != root.end() && it->is_string() ? it->get<std::string>() : std::string{};
}

HlspSequence sequence_from_problem(HlspInstance instance, int n) {
  HlspSequence sequence;
  sequence.name = instance.name;
  sequence.num_variables = n;
  sequence.capacity = instance.problem.capacity();
  for (int k = 0; k < instance.problem.num_levels(); ++k) {
    sequence.level_names.push_back(instance.problem.level(k).name());
  }
  HlspTick tick{std::move(instance.problem), {}, std::move(instance.reference)};
  for (int k = 0; k < static_cast<int>(sequence.level_names.size()); ++k)
    tick.level_of.push_back(k);
  sequence.ticks.push_back(std::move(tick));
  return sequence;
}

HlspInstance problem_from_json(const Context& ctx, const json& root) {
  const std::string format = read_format(ctx, root);
  if (format != "hlsp-v1") ctx.fail("format", "expected \"hlsp-v1\", got \"" + format + "\"");
  const int n = read_n(ctx, root);
  const json& levels = levels_of(ctx, root, "");
  HlspCapacity capacity;
  capacity.num_variables = n;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    capacity.levels.push_back(check_level(ctx, levels[k], n, "levels[" + std::to_string(k) + "]"));
  }
  HlspInstance instance{
      string_or_empty(root, "name"), string_or_empty(root, "kind"), HlspProblem(capacity), {}, {}};
  for (std::size_t k = 0; k < levels.size(); ++k) {
    fill_level(levels[k], instance.problem.level(static_cast<int>(k)));
    instance.level_scale.push_back(scale_level(instance.problem.level(static_cast<int>(k))));
  }
  instance.reference = read_reference(ctx, root, n, levels.size(), "");
  return instance;
}

}  // namespace

HlspInstance read_hlsp_problem(const std::string& path) {
  const Context ctx(file_name(path));
  return problem_from_json(ctx, parse_file(path, ctx));
}

HlspInstance parse_hlsp_problem(const std::string& text, const std::string& source) {
  const Context ctx(source);
  return problem_from_json(ctx, parse_text(text, ctx));
}

HlspSequence read_hlsp_sequence(const std::string& path) {
  const Context ctx(file_name(path));
  const json root = parse_file(path, ctx);
  const std::string format = read_format(ctx, root);
  if (format == "hlsp-v1")
    return sequence_from_problem(problem_from_json(ctx, root), read_n(ctx, root));
  if (format != "hlsp-seq-v1") {
    ctx.fail("format", "expected \"hlsp-v1\" or \"hlsp-seq-v1\", got \"" + format + "\"");
  }
  const int n = read_n(ctx, root);
  const auto ticks_it = root.find("ticks");
  if (ticks_it == root.end() || !ticks_it->is_array())
    ctx.fail("ticks", "expected a list of ticks");
  const json& ticks = *ticks_it;
  if (ticks.empty()) ctx.fail("ticks", "expected at least one tick");

  // First pass: check every tick, collect the level layout by name and the capacities.
  std::vector<std::vector<LevelCapacity>> tick_capacity(ticks.size());
  std::vector<std::vector<std::string>> tick_names(ticks.size());
  std::size_t most_levels = 0;
  for (std::size_t t = 0; t < ticks.size(); ++t) {
    const std::string where = "ticks[" + std::to_string(t) + "]";
    if (!ticks[t].is_object()) ctx.fail(where, "expected an object, got " + describe(ticks[t]));
    const json& levels = levels_of(ctx, ticks[t], where + ".");
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const std::string at = where + ".levels[" + std::to_string(k) + "]";
      tick_capacity[t].push_back(check_level(ctx, levels[k], n, at));
      tick_names[t].push_back(string_or_empty(levels[k], "name"));
    }
    most_levels = std::max(most_levels, levels.size());
  }
  HlspSequence sequence;
  sequence.name = string_or_empty(root, "name");
  sequence.num_variables = n;
  if (const auto dt = root.find("dt"); dt != root.end()) sequence.dt = number(ctx, *dt, "dt");
  // The layout: level names merged in order; a tick whose names are not an ordered subset of
  // it (or that has unnamed levels) falls back to levels by index.
  std::vector<std::string> layout;
  for (const auto& names : tick_names) {
    if (names.size() == most_levels) {
      layout = names;
      break;
    }
  }
  bool by_name =
      std::all_of(layout.begin(), layout.end(), [](const auto& s) { return !s.empty(); });
  std::vector<std::vector<int>> level_of(ticks.size());
  for (std::size_t t = 0; by_name && t < ticks.size(); ++t) {
    std::size_t next = 0;
    for (const auto& name : tick_names[t]) {
      while (next < layout.size() && layout[next] != name) ++next;
      if (next == layout.size()) {
        by_name = false;
        break;
      }
      level_of[t].push_back(static_cast<int>(next++));
    }
  }
  if (!by_name) {
    layout.assign(most_levels, std::string{});
    for (std::size_t t = 0; t < ticks.size(); ++t) {
      level_of[t].clear();
      for (std::size_t k = 0; k < tick_names[t].size(); ++k)
        level_of[t].push_back(static_cast<int>(k));
    }
  }
  sequence.level_names = layout;
  sequence.capacity.num_variables = n;
  sequence.capacity.levels.assign(layout.size(), LevelCapacity{});
  for (std::size_t t = 0; t < ticks.size(); ++t) {
    for (std::size_t k = 0; k < tick_capacity[t].size(); ++k) {
      LevelCapacity& c = sequence.capacity.levels[static_cast<std::size_t>(level_of[t][k])];
      const LevelCapacity& tc = tick_capacity[t][k];
      c.max_equalities = std::max(c.max_equalities, tc.max_equalities);
      c.max_inequalities = std::max(c.max_inequalities, tc.max_inequalities);
      c.max_bounds = std::max(c.max_bounds, tc.max_bounds);
    }
  }
  sequence.ticks.reserve(ticks.size());
  for (std::size_t t = 0; t < ticks.size(); ++t) {
    HlspTick tick{HlspProblem(sequence.capacity), level_of[t], {}};
    for (int k = 0; k < tick.problem.max_levels(); ++k) {
      tick.problem.level(k).resize(0, 0, 0);
      tick.problem.level(k).set_name(layout[static_cast<std::size_t>(k)]);
    }
    const json& levels = ticks[t]["levels"];
    for (std::size_t k = 0; k < levels.size(); ++k)
      fill_level(levels[k], tick.problem.level(level_of[t][k]));
    tick.reference =
        read_reference(ctx, ticks[t], n, levels.size(), "ticks[" + std::to_string(t) + "].");
    sequence.ticks.push_back(std::move(tick));
  }
  return sequence;
}

std::string invalid_input_message(const solver::HlspResult& result, const HlspProblem& problem) {
  std::string what(solver::to_string(result.error));
  if (result.invalid_level >= 0) {
    const std::string& name = problem.level(result.invalid_level).name();
    what += " in levels[" + std::to_string(result.invalid_level) + "]";
    if (!name.empty()) what += " (" + name + ")";
  }
  return what;
}

}  // namespace ahqp::io
