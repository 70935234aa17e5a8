// libFuzzer target: the scenario file reader (scenario::load_scenario, YAML). The input is
// written to <tmp>/scenarios/input.yaml beside a link <tmp>/models to the repository's models, so
// the shipped scenarios' relative model and scene paths resolve and the fuzzer gets past them.
// Every input either loads or throws scenario::ScenarioError whose message is one line starting
// with the file's path; anything else is a finding.
#include "fuzz_input_file.hpp"

#include <ahqp/scenario/scenario_file.hpp>

#include <string>

namespace {

const std::filesystem::path& scenario_path() {
  static const std::filesystem::path path = [] {
    const std::filesystem::path dir = ahqp::fuzz::input_path("scenarios").parent_path();
    std::filesystem::create_directories(dir / "scenarios");
    std::error_code ignored;
    std::filesystem::create_directory_symlink(std::string(AHQP_SOURCE_DIR) + "/models",
                                              dir / "models", ignored);
    return dir / "scenarios" / "input.yaml";
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& path = scenario_path();
  ahqp::fuzz::write_input(path, data, size);
  try {
    (void)ahqp::scenario::load_scenario(path);
  } catch (const ahqp::scenario::ScenarioError& e) {
    ahqp::fuzz::check_error_message(e.what(), path.string());
  }
  return 0;
}
