// Outcome channels of the hierarchical least-squares solver.
#pragma once

#include <string_view>

namespace ahqp::solver {

/// Says that a call was misused or its input was bad. Nothing is solved when an Error is returned.
enum class HlspError {
  kNone = 0,
  kCapacityExceeded,  ///< more levels or rows than the capacity given at setup
  kSizeMismatch,      ///< a matrix or vector does not have the problem's number of variables
  kNonFinite,         ///< NaN or ±Inf in a matrix, a right-hand side, or a damping value
  kLowerAboveUpper,   ///< an inequality or bound row with lower > upper (or a NaN bound)
  kBadIndex,          ///< a bound on a variable index outside [0, n), or with coefficient 0
  kBadSettings,       ///< HlspSettings::validate() failed
};

/// Says what a solve found. A level that cannot be met is not a failure: its least violation is
/// kept and the lower levels are solved in the set that keeps it (status stays kOptimal).
enum class HlspStatus {
  kOptimal = 0,     ///< every level solved to optimality (lexicographically exact)
  kIterationLimit,  ///< an iteration cap was hit: x is the best point found (finite, feasible for
                    ///< the levels completed), and HlspResult::levels tells which level stopped
  kInvalidInput,    ///< the problem failed validation: see HlspResult::error; x is left unchanged
};

std::string_view to_string(HlspError error);
std::string_view to_string(HlspStatus status);

}  // namespace ahqp::solver
