// libFuzzer target: the hlsp-v1 / hlsp-seq-v1 JSON readers (ahqp::io). Every input either reads
// or throws io::HlspFileError whose message is one line naming the file; anything else (another
// exception, a crash, a sanitizer report, a leak) is a finding.
#include "fuzz_input_file.hpp"

#include <ahqp/io/hlsp_json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& path = ahqp::fuzz::input_path("input.json");
  ahqp::fuzz::write_input(path, data, size);
  try {
    const ahqp::io::HlspSequence sequence = ahqp::io::read_hlsp_sequence(path.string());
    // A sequence that reads must be usable: every tick's problem has the sequence's width.
    for (const ahqp::io::HlspTick& tick : sequence.ticks) {
      if (tick.problem.num_variables() != sequence.num_variables) std::abort();
    }
  } catch (const ahqp::io::HlspFileError& e) {
    ahqp::fuzz::check_error_message(e.what(), "input.json");
  }
  try {
    (void)ahqp::io::read_hlsp_problem(path.string());
  } catch (const ahqp::io::HlspFileError& e) {
    ahqp::fuzz::check_error_message(e.what(), "input.json");
  }
  return 0;
}
