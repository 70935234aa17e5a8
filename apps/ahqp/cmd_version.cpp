// `ahqp version`: prints the library version.
#include "command_registry.hpp"

#include <ahqp/version.hpp>

#include <cstdio>

namespace {

const ahqp::cli::CommandRegistrar kRegistrar([](CLI::App& root, int& /*exit_code*/) {
  root.add_subcommand("version", "Print the ahqp version")->callback([] {
    std::printf("ahqp %s\n", ahqp::kVersionString);
  });
});

}  // namespace
