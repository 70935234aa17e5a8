#include "mujoco_error_handlers.hpp"

#include <mujoco/mujoco.h>

#include <cstring>
#include <mutex>

namespace ahqp::robot::detail {
namespace {

thread_local char message_buffer[512] = "";

void record(const char* text) {
  std::strncpy(message_buffer, text ? text : "", sizeof(message_buffer) - 1);
  message_buffer[sizeof(message_buffer) - 1] = '\0';
}

// MuJoCo is built with unwind tables on the supported platforms, so the throw crosses it.
void on_error(const char* text) {
  record(text);
  throw MujocoAbort{};
}

void on_warning(const char* text) {
  record(text);
}

}  // namespace

const char* MujocoAbort::what() const noexcept {
  return message_buffer;
}

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_error;
    mju_user_warning = on_warning;
  });
}

std::string_view last_mujoco_message() {
  return message_buffer;
}

void clear_mujoco_message() {
  message_buffer[0] = '\0';
}

}  // namespace ahqp::robot::detail
