// Private: the one module that installs MuJoCo's global error and warning handlers, for every
// layer that calls MuJoCo (robot, sim, render). MuJoCo's default error handler prints and waits for
// Enter on stdin, then exits; ours records the text and throws, and warnings are recorded only, so
// nothing prints from inside a tick.
#pragma once

#include <exception>
#include <string_view>

namespace ahqp::robot::detail {

/// What the installed error handler throws. It carries no allocation: what() is the recorded
/// text (last_mujoco_message()). The loading functions turn it into their own error type
/// (robot::ModelError, sim::PlantSetupError, render::RenderError); the plant catches it in a step
/// and latches its fault.
struct MujocoAbort : std::exception {
  const char* what() const noexcept override;
};

/// Installs the handlers once per process (thread-safe; later calls do nothing). Every layer calls
/// it before its first MuJoCo call.
void install_mujoco_handlers();

/// The text of the last MuJoCo error or warning seen on this thread ("" when none).
std::string_view last_mujoco_message();
void clear_mujoco_message();

}  // namespace ahqp::robot::detail
