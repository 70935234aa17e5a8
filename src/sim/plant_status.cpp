#include <ahqp/sim/plant_status.hpp>

namespace ahqp::sim {

std::string_view to_string(PlantError error) {
  switch (error) {
    case PlantError::kNone:
      return "none";
    case PlantError::kSizeMismatch:
      return "size_mismatch";
    case PlantError::kNonFinite:
      return "non_finite";
    case PlantError::kBadId:
      return "bad_id";
    case PlantError::kCapacityExceeded:
      return "capacity_exceeded";
    case PlantError::kBadPayload:
      return "bad_payload";
    case PlantError::kBadArgument:
      return "bad_argument";
  }
  return "unknown";
}

std::string_view to_string(PlantStatus status) {
  switch (status) {
    case PlantStatus::kOk:
      return "ok";
    case PlantStatus::kMujocoWarning:
      return "mujoco_warning";
    case PlantStatus::kMujocoError:
      return "mujoco_error";
    case PlantStatus::kFaulted:
      return "faulted";
  }
  return "unknown";
}

}  // namespace ahqp::sim
