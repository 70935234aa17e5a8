// Readers of the hlsp-v1 (one problem) and hlsp-seq-v1 (consecutive ticks) JSON files of
// ../shared/hlsp-problems/FORMAT.md into solver problems and their references.
#pragma once

#include <ahqp/solver/hlsp_problem.hpp>
#include <ahqp/solver/hlsp_result.hpp>

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace ahqp::io {

/// A file that cannot be read or does not follow the format. what() is one line naming the file
/// and the place, e.g. `problem.json: levels[2].C[1]: expected 13 numbers, got 12`.
class HlspFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The optional `reference` object of a problem or tick.
struct HlspReference {
  bool present = false;
  Eigen::VectorXd x;  ///< empty when the file gives none
  bool x_unique = false;
  std::vector<double> violation;  ///< one per level of the problem as written in the file
};

/// The size cap of the readers (docs/solver.md): n variables at most (the solver's workspace is
/// O(n²): 2000 variables are about 32 MB per matrix).
inline constexpr int kMaxHlspVariables = 2000;
/// Every coefficient and bound has at most this magnitude (its square still fits a double, so a
/// violation cannot overflow to infinity).
inline constexpr double kMaxHlspMagnitude = 1e150;
/// Within one level, the largest nonzero row norm may be at most this multiple of the smallest:
/// beyond it the solver's rank decisions (relative tolerance 1e-12) cannot resolve the small rows.
inline constexpr double kMaxHlspRowNormRatio = 1e10;
/// A level of read_hlsp_problem whose largest row norm lies outside [low, high] is rescaled.
inline constexpr double kHlspScaleLow = 1e-6;
inline constexpr double kHlspScaleHigh = 1e6;

/// One hlsp-v1 file. Rows of C with exactly one non-zero entry become bound rows.
struct HlspInstance {
  std::string name;
  std::string kind;
  solver::HlspProblem problem;
  HlspReference reference;
  /// Per level, the power of two its rows, right-hand sides and bounds were multiplied by (a
  /// level of only tiny or only huge rows is brought near 1; 1 for every other level). The
  /// solution x is that of the file's problem; a level's violation in the file's units is the
  /// solver's divided by its factor (unscaled_violation()).
  std::vector<double> level_scale;
};

/// Level k's violation in the file's units from the solver's on the scaled problem.
inline double unscaled_violation(const HlspInstance& instance, int k, double violation) {
  return k < static_cast<int>(instance.level_scale.size())
             ? violation / instance.level_scale[static_cast<std::size_t>(k)]
             : violation;
}

/// One tick of a sequence. Every tick's problem has the sequence's level layout (the union of
/// the level names in order, so a task taken out of the stack leaves an empty level and the
/// other levels keep their index for the warm start); `level_of[j]` is the layout index of the
/// tick's own level j, in whose order `reference.violation` is written.
struct HlspTick {
  solver::HlspProblem problem;
  std::vector<int> level_of;
  HlspReference reference;
};

struct HlspSequence {
  std::string name;
  int num_variables = 0;
  double dt = 0.0;
  solver::HlspCapacity capacity;  ///< the largest row counts of every layout level
  std::vector<std::string> level_names;
  std::vector<HlspTick> ticks;
};

/// Reads an hlsp-v1 file. Throws HlspFileError.
HlspInstance read_hlsp_problem(const std::string& path);

/// The same from the text of an hlsp-v1 file; `source` takes the file's place in the errors.
HlspInstance parse_hlsp_problem(const std::string& text, const std::string& source);

/// Reads an hlsp-seq-v1 file, or an hlsp-v1 file as a one-tick sequence. Throws HlspFileError.
HlspSequence read_hlsp_sequence(const std::string& path);

/// The message for a problem the solver refused (status kInvalidInput): the error's name and,
/// when one level is to blame, "in levels[k] (name)". Shared by `ahqp hlsp` and the Python module.
std::string invalid_input_message(const solver::HlspResult& result,
                                  const solver::HlspProblem& problem);

}  // namespace ahqp::io
