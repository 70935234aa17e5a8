// Private: MuJoCo's global error/warning callbacks, replaced so that nothing waits on stdin.
#pragma once

#include <string_view>

namespace ahqp::sim::detail {

/// Thrown by the installed error handler (carries no allocation: the text is in last_message()).
struct MujocoAbort {};

/// Installs the handlers once per process unless another layer (the robot model) has installed
/// its own: an error records its text and throws MujocoAbort, a warning records its text and
/// returns. The plant catches whatever an installed handler throws.
void install_mujoco_handlers();

/// The text of the last error or warning seen on this thread ("" when none).
std::string_view last_mujoco_message();
void clear_mujoco_message();

}  // namespace ahqp::sim::detail
