// libFuzzer target: the controller/stack configuration reader (io::parse_controller_config,
// YAML) for the shipped Panda model. Every input either builds a configuration or throws
// io::ConfigError whose message is one line starting with the source name; anything else is a
// finding.
#include "fuzz_input_file.hpp"

#include <ahqp/io/controller_config.hpp>
#include <ahqp/robot/robot_model.hpp>

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ahqp::robot::RobotModel model =
      ahqp::robot::RobotModel::load(std::string(AHQP_SOURCE_DIR) + "/models/panda/panda.xml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ahqp::io::ControllerConfig config =
        ahqp::io::parse_controller_config(text, "stack.yaml", model);
    if (!config.stack) std::abort();  // a configuration that reads has a stack
  } catch (const ahqp::io::ConfigError& e) {
    ahqp::fuzz::check_error_message(e.what(), "stack.yaml");
  }
  return 0;
}
