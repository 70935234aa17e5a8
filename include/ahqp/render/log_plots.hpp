// The paper-style figures of a run (Fig. 2-4 of Tassi et al.), drawn with gnuplot from a RunLog.
#pragma once

#include <ahqp/analysis/run_log.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace ahqp::render {

struct PlotSettings {
  std::string title;      ///< shown on every figure (e.g. the scenario name)
  int max_points = 4000;  ///< rows are thinned to at most this many per curve
  int width = 1000, height = 620;
  std::string gnuplot = "gnuplot";  ///< the program to run
};

/// Writes into `out_dir`: ee_position.png (actual vs desired tool position, x/y/z panels),
/// joint_torques.png (τ_i), joint_velocity_ref.png (q̇_d,i), joint_positions.png (q_i vs q_d,i),
/// with the free-behaviour intervals shaded and every switch marked. When `baseline` is given
/// (the same scenario with fixed stiffness) its curves are drawn dashed beside the run's.
/// Also leaves plot_data.dat and plots.gp there so a figure can be restyled by hand.
/// Returns the PNG paths. Throws std::runtime_error when gnuplot fails or is missing.
std::vector<std::filesystem::path> write_log_plots(const analysis::RunLog& log,
                                                   const std::filesystem::path& out_dir,
                                                   const PlotSettings& settings = {},
                                                   const analysis::RunLog* baseline = nullptr);

}  // namespace ahqp::render
