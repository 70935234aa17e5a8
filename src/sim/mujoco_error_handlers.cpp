#include "mujoco_error_handlers.hpp"

#include <mujoco/mujoco.h>

#include <cstring>
#include <mutex>

namespace ahqp::sim::detail {

namespace {

thread_local char message_buffer[512] = "";

void record(const char* text) {
  std::strncpy(message_buffer, text ? text : "", sizeof(message_buffer) - 1);
  message_buffer[sizeof(message_buffer) - 1] = '\0';
}

void on_error(const char* text) {
  record(text);
  throw MujocoAbort{};
}

void on_warning(const char* text) {
  record(text);
}

}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    // The robot layer installs its own (throwing) handlers when it loads first; keep them.
    if (mju_user_error == nullptr) mju_user_error = on_error;
    if (mju_user_warning == nullptr) mju_user_warning = on_warning;
  });
}

std::string_view last_mujoco_message() {
  return message_buffer;
}

void clear_mujoco_message() {
  message_buffer[0] = '\0';
}

}  // namespace ahqp::sim::detail
