// The figures of a run (metrics.json): the common ones, the limit checker's, and the scenario
// kind's own (issue 5; definitions in docs/scenarios.md).
#pragma once

#include <ahqp/analysis/recovery.hpp>
#include <ahqp/scenario/scenario.hpp>
#include <ahqp/scenario/scenario_runner.hpp>

#include <nlohmann/json.hpp>

namespace ahqp::scenario {

/// Every field of docs/scenarios.md for `run`; with `baseline` (the same scenario with the
/// supervisor off) its figures are added under "baseline".
nlohmann::ordered_json scenario_metrics(const Scenario& scenario, const RunResult& run,
                                        const RunResult* baseline = nullptr);

/// How the recovery figures of `scenario` are judged: its pushes are disturbances (the log's f_h
/// column does not carry them), besides the logged force.
analysis::RecoverySettings recovery_settings(const Scenario& scenario);

}  // namespace ahqp::scenario
