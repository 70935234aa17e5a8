// Outcome channels of the simulated plant.
#pragma once

#include <stdexcept>
#include <string_view>

namespace ahqp::sim {

/// Thrown by the plant's setup only (bad settings, unreadable scene, unknown name); never from a
/// step. The message names the file or the settings field and what was expected.
class PlantSetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Says that a run-time call was misused; nothing was changed when it is not kNone.
enum class PlantError {
  kNone = 0,
  kSizeMismatch,      ///< a vector does not have the plant's number of arm joints
  kNonFinite,         ///< NaN or ±Inf in an input
  kBadId,             ///< an id (point load, grasp, body) that setup did not hand out
  kCapacityExceeded,  ///< more point loads than PlantSettings::max_point_loads
  kBadPayload,        ///< a payload that fails robot::validate()
  kBadArgument,       ///< an index or tick count out of its range
};

/// Says what a step found.
enum class PlantStatus {
  kOk = 0,
  kMujocoWarning,  ///< MuJoCo raised a warning (counted in mjData.warning) during this step; the
                   ///< plant is latched faulted until reset(), see MujocoPlant::last_warning()
  kMujocoError,    ///< MuJoCo reported an error (mju_error); latched as above
  kFaulted,        ///< an earlier step failed: nothing was simulated; call reset()
};

std::string_view to_string(PlantError error);
std::string_view to_string(PlantStatus status);

}  // namespace ahqp::sim
