// A simulated Franka Emika Panda that speaks libfranka 0.9.2's FCI protocol (research_interface
// version 5): the TCP command port 1337 and the 1 kHz UDP state/command stream, backed by the
// MuJoCo plant of a scenario with its person and pushes. `ahqp franka-sim` runs one
// (docs/franka.md: what it does as the robot does, what it answers for what is out of scope).
#pragma once
#include <ahqp/scenario/scenario.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace ahqp::franka {

/// A fault the simulated robot injects on purpose (tests of the client's stop).
struct FciSimFaults {
  /// Ignore the commands of `drop_count` consecutive ticks, starting `drop_at` ticks after the
  /// first command of the first torque-control motion (0: none).
  long drop_at = 0;
  long drop_count = 0;
  /// Send no state for `delay_ms` milliseconds, starting `delay_at` ticks after the first command
  /// of the first torque-control motion (0: none). The plant keeps running meanwhile.
  long delay_at = 0;
  long delay_ms = 0;
  /// The state sent `nan_at` ticks after the first torque command has q[0] = NaN (0: none).
  long nan_at = 0;
};

struct FciSimSettings {
  std::string address = "127.0.0.1";  ///< IPv4 address the command port listens on
  std::uint16_t command_port = 1337;  ///< research_interface::robot::kCommandPort
  std::filesystem::path out_dir;      ///< empty: no files written
  /// Wait for each command of a running motion (up to `lockstep_timeout_s`) instead of holding
  /// the 1 ms deadline, so that a loaded test machine does not trip the communication reflex;
  /// states are still sent at most every millisecond.
  bool lockstep = false;
  double lockstep_timeout_s = 0.5;
  /// Missed commands in a row during a motion that raise communication_constraints_violation.
  int max_missed_commands = 20;
  FciSimFaults faults;
  /// Called once, with the address, when the command port listens.
  std::function<void(const std::string&)> on_listening;
};

/// What one served connection did (also written to out_dir/metrics.json).
struct FciSimReport {
  long ticks = 0;     ///< states sent
  long commands = 0;  ///< commands applied on time
  long missed = 0;    ///< ticks of a running motion without a command on time
  long max_missed_in_row = 0;
  int motions = 0;                    ///< Move commands accepted
  std::vector<std::string> reflexes;  ///< "t=… s: error_name[, …]" per reflex
  int recoveries = 0;                 ///< automatic error recoveries performed
  /// Each accepted setLoad: t (s, on the scenario clock once it runs, else since connecting),
  /// the mass (kg) and the centre of mass in the flange frame (m).
  struct Load {
    double t = 0.0;
    double mass = 0.0;
    std::array<double, 3> com{};
  };
  std::vector<Load> loads;
  std::string end;  ///< why the connection ended
};

/// Loads the scenario's model and scene, listens on settings.address:command_port, serves one
/// connection until the client disconnects, writes out_dir/log.csv and metrics.json. Throws
/// std::runtime_error (naming the file or the address) when the setup fails.
FciSimReport run_fci_sim(const scenario::Scenario& scenario, const FciSimSettings& settings);

}  // namespace ahqp::franka
