// MuJoCo's global error and warning handlers, installed once by the loading functions.
#include "robot_model_impl.hpp"

#include <mutex>
#include <string>

namespace ahqp::robot {
namespace {

// MuJoCo's default error handler prints and waits for Enter on stdin, then exits. Ours throws;
// the loading functions are the only callers that can reach it (mj_loadXML, mj_makeData): they
// run at setup time, and MuJoCo is built with unwind tables on the supported platforms.
void throw_on_mujoco_error(const char* message) {
  throw ModelError(std::string("MuJoCo error: ") + message);
}

// Warnings (e.g. a too-small arena) are counted in mjData::warning by MuJoCo itself; the handler
// only keeps MuJoCo from printing from inside a tick.
void ignore_mujoco_warning(const char* /*message*/) {}

}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Another layer (the simulator) may have installed its own; keep it.
    if (mju_user_error == nullptr) mju_user_error = throw_on_mujoco_error;
    if (mju_user_warning == nullptr) mju_user_warning = ignore_mujoco_warning;
  });
}

}  // namespace ahqp::robot
