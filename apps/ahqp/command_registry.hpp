// The ahqp command line: each cmd_*.cpp file registers its subcommands here at static
// initialisation, so adding a command touches no other file.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace ahqp::cli {

/// Adds one or more subcommands to `root`. A subcommand's callback stores its process exit
/// status in `exit_code` (0 on success) and prints errors as one line on stderr.
using CommandRegistration = std::function<void(CLI::App& root, int& exit_code)>;

std::vector<CommandRegistration>& command_registrations();

struct CommandRegistrar {
  explicit CommandRegistrar(CommandRegistration registration) {
    command_registrations().push_back(std::move(registration));
  }
};

/// The subcommand `name` of `parent`, created with `description` when it does not exist yet
/// (for groups such as `ahqp hlsp …` and `ahqp bench …` that several files extend).
CLI::App* subcommand_group(CLI::App& parent, const std::string& name,
                           const std::string& description);

/// The folder of the ahqp source tree the binary was built from (models/, scenarios/).
std::string source_dir();

}  // namespace ahqp::cli
