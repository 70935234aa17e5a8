#include <ahqp/io/hlsp_reference_check.hpp>

#include <algorithm>
#include <cmath>

namespace ahqp::io {

namespace {

// Calls f(row_norm, value, lower, upper) for every inequality row (general and bound) of a level.
template <typename F>
void for_each_inequality(const solver::HlspLevel& lv, const Eigen::VectorXd& x, F&& f) {
  for (int i = 0; i < lv.num_inequalities(); ++i) {
    f(lv.C().row(i).norm(), lv.C().row(i).dot(x), lv.lower()(i), lv.upper()(i));
  }
  for (int i = 0; i < lv.num_bounds(); ++i) {
    const double a = lv.bound_coefficient()(i);
    f(std::abs(a), a * x(lv.bound_index()(i)), lv.bound_lower()(i), lv.bound_upper()(i));
  }
}

}  // namespace

double level_violation(const solver::HlspProblem& problem, int k, const Eigen::VectorXd& x) {
  const solver::HlspLevel& lv = problem.level(k);
  double sum = (lv.A() * x - lv.b()).squaredNorm();
  for_each_inequality(lv, x, [&](double, double c, double lo, double up) {
    if (c < lo) sum += (lo - c) * (lo - c);
    if (c > up) sum += (c - up) * (c - up);
  });
  return std::sqrt(sum);
}

double level_scale(const solver::HlspProblem& problem, int k, const Eigen::VectorXd& x_ref) {
  const solver::HlspLevel& lv = problem.level(k);
  const double xs = std::max(1.0, x_ref.size() > 0 ? x_ref.lpNorm<Eigen::Infinity>() : 0.0);
  double s = 0.0;
  for (int i = 0; i < lv.num_equalities(); ++i) {
    s = std::max(s, lv.A().row(i).norm() * xs + std::abs(lv.b()(i)));
  }
  for_each_inequality(lv, x_ref, [&](double norm, double c, double lo, double up) {
    const double rn = norm * xs;
    for (const auto& [bound, sign] : {std::pair{lo, -1.0}, std::pair{up, 1.0}}) {
      if (!std::isfinite(bound)) continue;
      const bool near = std::abs(c - bound) <= 1e-7 * (rn + std::abs(bound));
      const bool outside = sign * (c - bound) > 0.0;
      if (near || outside) s = std::max(s, rn + std::abs(bound));
    }
  });
  return s;
}

HlspComparison compare_with_reference(const solver::HlspProblem& problem,
                                      const std::vector<int>& level_of, const Eigen::VectorXd& x,
                                      const HlspReference& reference, double tolerance) {
  HlspComparison out;
  const bool has_x = reference.x.size() == x.size();
  if (has_x) out.max_abs_x_error = (x - reference.x).lpNorm<Eigen::Infinity>();
  const Eigen::VectorXd& x_ref = has_x ? reference.x : x;
  for (std::size_t j = 0; j < reference.violation.size() && j < level_of.size(); ++j) {
    const int k = level_of[j];
    const double expected = reference.violation[j];
    const double allowed =
        std::max(tolerance * std::max(level_scale(problem, k, x_ref), std::abs(expected)), 1e-12);
    if (std::abs(level_violation(problem, k, x) - expected) > allowed) {
      out.violations_match = false;
      if (out.worst_level < 0) out.worst_level = static_cast<int>(j);
    }
  }
  if (has_x && reference.x_unique) {
    out.x_matches =
        out.max_abs_x_error <= tolerance * std::max(1.0, reference.x.lpNorm<Eigen::Infinity>());
  }
  return out;
}

}  // namespace ahqp::io
