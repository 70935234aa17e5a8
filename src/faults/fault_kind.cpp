#include <ahqp/faults/fault_kind.hpp>

namespace ahqp::faults {

std::string_view to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::kNaN:
      return "nan";
    case FaultKind::kInf:
      return "inf";
    case FaultKind::kStale:
      return "stale";
    case FaultKind::kNoise:
      return "noise";
    case FaultKind::kDroppedCommand:
      return "dropped_command";
  }
  return "unknown";
}

std::string_view to_string(MeasuredChannel channel) {
  switch (channel) {
    case MeasuredChannel::kPosition:
      return "q";
    case MeasuredChannel::kVelocity:
      return "dq";
  }
  return "unknown";
}

}  // namespace ahqp::faults
