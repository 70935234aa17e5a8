#include <ahqp/solver/hlsp_status.hpp>

namespace ahqp::solver {

std::string_view to_string(HlspError error) {
  switch (error) {
    case HlspError::kNone:
      return "none";
    case HlspError::kCapacityExceeded:
      return "capacity exceeded";
    case HlspError::kSizeMismatch:
      return "size mismatch";
    case HlspError::kNonFinite:
      return "non-finite value";
    case HlspError::kLowerAboveUpper:
      return "lower bound above upper bound";
    case HlspError::kBadIndex:
      return "bound index out of range";
    case HlspError::kBadSettings:
      return "bad settings";
  }
  return "unknown error";
}

std::string_view to_string(HlspStatus status) {
  switch (status) {
    case HlspStatus::kOptimal:
      return "optimal";
    case HlspStatus::kIterationLimit:
      return "iteration_limit";
    case HlspStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

}  // namespace ahqp::solver
