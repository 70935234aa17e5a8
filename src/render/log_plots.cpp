#include <ahqp/render/log_plots.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ahqp::render {

namespace {

// Columns of plot_data.dat (1-based for gnuplot): t, x_a xyz, x_d xyz, then per joint
// tau, dq_d, q, q_d.
constexpr int kColT = 1;
constexpr int kColXa = 2;
constexpr int kColXd = 5;
constexpr int kColJoints = 8;
constexpr int kPerJoint = 4;

int joint_column(int joint, int which) {
  return kColJoints + kPerJoint * joint + which;
}

void write_data(const analysis::RunLog& log, const std::filesystem::path& file, int max_points) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error(file.string() + ": cannot open for writing");
  const std::size_t count = log.samples.size();
  const std::size_t stride =
      std::max<std::size_t>(1, (count + static_cast<std::size_t>(max_points) - 1) /
                                   static_cast<std::size_t>(std::max(1, max_points)));
  char buffer[64];
  auto put = [&](double v) {
    std::snprintf(buffer, sizeof buffer, " %.9g", v);
    out << buffer;
  };
  for (std::size_t k = 0; k < count; k += stride) {
    const analysis::RunLogSample& s = log.samples[k];
    put(s.t);
    for (int i = 0; i < 3; ++i) put(s.x_a[i]);
    for (int i = 0; i < 3; ++i) put(s.x_d[i]);
    for (int j = 0; j < log.num_joints; ++j) {
      put(s.tau[j]);
      put(s.dq_d[j]);
      put(s.q[j]);
      put(s.q_d[j]);
    }
    // The person's force norm and the tool speed (central difference of x_a over the kept rows).
    const std::size_t a = k >= stride ? k - stride : k;
    const std::size_t b = std::min(count - 1, k + stride);
    const double span = log.samples[b].t - log.samples[a].t;
    put(s.f_h.norm());
    put(span > 0.0 ? (log.samples[b].x_a.head<3>() - log.samples[a].x_a.head<3>()).norm() / span
                   : 0.0);
    out << '\n';
  }
}

/// Shaded free intervals and switch lines, as gnuplot `set object`/`set arrow` commands.
std::string behaviour_marks(const analysis::RunLog& log) {
  std::ostringstream marks;
  double free_start = -1.0;
  int object = 1;
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    const analysis::RunLogSample& s = log.samples[k];
    const bool free = s.behaviour == "free";
    const bool was_free = free_start >= 0.0;
    if (free != was_free && k > 0) {
      marks << "set arrow from " << s.t << ", graph 0 to " << s.t
            << ", graph 1 nohead lc rgb '#6060a0' dt 2\n";
    }
    if (free && !was_free) free_start = s.t;
    if (!free && was_free) {
      marks << "set object " << object++ << " rect from " << free_start << ", graph 0 to " << s.t
            << ", graph 1 fc rgb '#dde8ff' fs solid 0.6 noborder behind\n";
      free_start = -1.0;
    }
  }
  if (free_start >= 0.0 && !log.samples.empty()) {
    marks << "set object " << object << " rect from " << free_start << ", graph 0 to "
          << log.samples.back().t << ", graph 1 fc rgb '#dde8ff' fs solid 0.6 noborder behind\n";
  }
  return marks.str();
}

const char* const kJointColours[7] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                      "#9467bd", "#8c564b", "#e377c2"};

std::string colour(int joint) {
  return kJointColours[joint % 7];
}

}  // namespace

std::vector<std::filesystem::path> write_log_plots(const analysis::RunLog& log,
                                                   const std::filesystem::path& out_dir,
                                                   const PlotSettings& settings,
                                                   const analysis::RunLog* baseline) {
  if (log.samples.empty()) throw std::runtime_error("plots: the log has no samples");
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path data = out_dir / "plot_data.dat";
  const std::filesystem::path baseline_data = out_dir / "plot_data_baseline.dat";
  write_data(log, data, settings.max_points);
  if (baseline) write_data(*baseline, baseline_data, settings.max_points);

  const int n = log.num_joints;
  const std::string title_prefix = settings.title.empty() ? "" : settings.title + ": ";
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << settings.width << "," << settings.height
     << " font 'sans,10'\n"
     << "set grid lc rgb '#dddddd'\nset key outside right top\nset xlabel 't [s]'\n"
     << behaviour_marks(log);
  auto data_file = [&](bool base) { return "'" + (base ? baseline_data : data).string() + "'"; };

  std::vector<std::filesystem::path> pngs;
  // Tool position, actual vs desired, one panel per axis.
  pngs.push_back(out_dir / "ee_position.png");
  gp << "set output '" << pngs.back().string() << "'\n"
     << "set multiplot layout 3,1 title '" << title_prefix
     << "tool position: actual x_a (solid) vs desired x_d (dashed); shaded = free'\n";
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    gp << "set ylabel '" << axes[a] << " [m]'\nplot " << data_file(false) << " u " << kColT << ":"
       << kColXa + a << " w l lw 2 lc rgb '#c0392b' t '" << axes[a] << "_a', " << data_file(false)
       << " u " << kColT << ":" << kColXd + a << " w l lw 2 dt 2 lc rgb '#d4ac0d' t '" << axes[a]
       << "_d'";
    if (baseline) {
      gp << ", " << data_file(true) << " u " << kColT << ":" << kColXa + a
         << " w l lw 1 lc rgb '#7f8c8d' t '" << axes[a] << "_a baseline'";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";

  auto joint_plot = [&](const std::string& file, const std::string& title,
                        const std::string& ylabel, int which, int dashed_which) {
    pngs.push_back(out_dir / file);
    gp << "set output '" << pngs.back().string() << "'\nset title '" << title_prefix << title
       << "'\nset ylabel '" << ylabel << "'\nplot ";
    for (int j = 0; j < n; ++j) {
      gp << (j ? ", " : "") << data_file(false) << " u " << kColT << ":" << joint_column(j, which)
         << " w l lw 1.5 lc rgb '" << colour(j) << "' t 'joint " << j + 1 << "'";
      if (dashed_which >= 0) {
        gp << ", " << data_file(false) << " u " << kColT << ":" << joint_column(j, dashed_which)
           << " w l lw 1.5 dt 2 lc rgb '" << colour(j) << "' notitle";
      }
      if (baseline && dashed_which < 0) {
        gp << ", " << data_file(true) << " u " << kColT << ":" << joint_column(j, which)
           << " w l lw 1 dt 3 lc rgb '" << colour(j) << "' notitle";
      }
    }
    gp << "\nunset title\n";
  };
  joint_plot(
      "joint_torques.png",
      baseline ? "joint torques tau (dotted: baseline, fixed stiffness)" : "joint torques tau",
      "tau [N m]", 0, -1);
  joint_plot("joint_velocity_ref.png", "desired joint velocity dq_d from the hierarchy",
             "dq_d [rad/s]", 1, -1);
  joint_plot("joint_positions.png", "joint positions q (solid) vs q_d (dashed)", "q [rad]", 2, 3);

  // Issue 12.1: the person's force against the tool speed, when a person touched the tool.
  const bool person =
      std::any_of(log.samples.begin(), log.samples.end(),
                  [](const analysis::RunLogSample& s) { return s.f_h.norm() > 0.0; });
  if (person) {
    const int force_column = kColJoints + kPerJoint * n;
    pngs.push_back(out_dir / "human_force_speed.png");
    gp << "set output '" << pngs.back().string() << "'\nunset object\nunset arrow\nset title '"
       << title_prefix
       << "human force against tool speed (while grasping)'\nset xlabel 'tool speed [m/s]'\n"
       << "set ylabel '|f_h| [N]'\nplot " << data_file(false) << " u " << force_column + 1 << ":("
       << "$" << force_column << " > 0 ? $" << force_column
       << " : 1/0) w p pt 7 ps 0.3 lc rgb '#c0392b' t 'this run'\nunset title\n";
  }

  const std::filesystem::path script = out_dir / "plots.gp";
  std::ofstream(script) << gp.str();
  const std::string command = settings.gnuplot + " '" + script.string() + "' 2>&1";
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("plots: cannot run " + settings.gnuplot);
  std::string output;
  char chunk[256];
  while (std::fgets(chunk, sizeof chunk, pipe)) output += chunk;
  const int status = pclose(pipe);
  if (status != 0) {
    throw std::runtime_error("plots: " + settings.gnuplot + " failed on " + script.string() +
                             (output.empty() ? "" : ": " + output.substr(0, output.find('\n'))));
  }
  for (const auto& png : pngs) {
    if (!std::filesystem::exists(png))
      throw std::runtime_error("plots: " + png.string() + " was not written");
  }
  return pngs;
}

}  // namespace ahqp::render
