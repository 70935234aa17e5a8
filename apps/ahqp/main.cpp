// ahqp — the command-line tool. Subcommands live in cmd_*.cpp; see `ahqp --help`.
#include "command_registry.hpp"

#include <cstdio>
#include <exception>

namespace ahqp::cli {

std::vector<CommandRegistration>& command_registrations() {
  static std::vector<CommandRegistration> registrations;
  return registrations;
}

CLI::App* subcommand_group(CLI::App& parent, const std::string& name,
                           const std::string& description) {
  for (CLI::App* sub : parent.get_subcommands([](CLI::App*) { return true; })) {
    if (sub->get_name() == name) return sub;
  }
  CLI::App* group = parent.add_subcommand(name, description);
  group->require_subcommand(1);
  return group;
}

std::string source_dir() { return AHQP_SOURCE_DIR; }

}  // namespace ahqp::cli

int main(int argc, char** argv) {
  CLI::App app{"ahqp: augmented hierarchical quadratic programming for collaborative robot arms"};
  app.require_subcommand(1);
  int exit_code = 0;
  for (auto& registration : ahqp::cli::command_registrations()) registration(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ahqp: %s\n", e.what());
    return 1;
  }
  return exit_code;
}
