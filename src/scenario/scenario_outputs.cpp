#include <ahqp/render/log_plots.hpp>
#include <ahqp/render/snapshot_renderer.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/scenario/scenario_metrics.hpp>
#include <ahqp/scenario/scenario_outputs.hpp>
#include <ahqp/sim/mujoco_plant.hpp>

#include <algorithm>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <cctype>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace ahqp::scenario {
namespace {

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text << '\n';
  out.close();  // a full disk shows at the latest when the buffer is flushed
  if (!out) throw std::runtime_error(file.string() + ": cannot write (disk full or not writable)");
}

bool ends_with(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() &&
         text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

// A file name from a snapshot name: letters, digits, '-' and '_' only.
std::string file_stem(const std::string& name) {
  std::string stem;
  for (char c : name) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
    stem += keep ? c : '_';
  }
  return stem;
}

void write_snapshots(const Scenario& scenario, const RunResult& run,
                     const std::filesystem::path& out_dir, WrittenOutputs& written) {
  // A plant with the scenario's settings gives the composed, perturbed model to render.
  const robot::RobotModel model =
      robot::RobotModel::load(scenario.robot_model, scenario.robot_limits);
  sim::PlantSettings settings = scenario.plant;
  sim::use_robot(settings, model);
  const sim::MujocoPlant plant(settings);
  render::SnapshotSettings snapshot;
  snapshot.width = 800;
  snapshot.height = 600;
  render::SnapshotRenderer renderer(plant.mj_model(), snapshot);
  for (const SceneState& scene : run.scenes) {
    std::vector<render::Marker> markers;
    render::Marker target;
    target.position = scene.target;
    target.rgba = Eigen::Vector4f(0.1f, 0.8f, 0.2f, 0.8f);  // green: the target of (12)
    markers.push_back(target);
    if (scene.hand) {
      render::Marker hand;
      hand.position = *scene.hand;
      hand.radius = 0.025;
      hand.rgba = Eigen::Vector4f(0.95f, 0.6f, 0.2f, 0.8f);  // orange: the person's hand
      markers.push_back(hand);
    }
    const std::filesystem::path png = out_dir / ("snapshot_" + file_stem(scene.name) + ".png");
    try {
      renderer.render_png(scene.qpos, png, markers);
    } catch (const std::exception& e) {
      written.errors.push_back(png.string() + ": " + e.what());
    }
    written.files.push_back(png);
  }
}

}  // namespace

std::string check_output_file(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) return "missing";
  const auto size = std::filesystem::file_size(file, error);
  if (error) return "cannot read its size (" + error.message() + ")";
  if (size == 0) return "empty (0 bytes)";
  std::ifstream in(file, std::ios::binary);
  const std::string name = file.filename().string();
  if (ends_with(name, ".png")) {
    static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    // The last chunk: length 0, "IEND", its CRC.
    static const unsigned char kEnd[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    if (size < 8 + 25 + 12) return "not a whole PNG (" + std::to_string(size) + " bytes)";
    unsigned char head[8], tail[12];
    in.read(reinterpret_cast<char*>(head), 8);
    in.seekg(static_cast<std::streamoff>(size - 12));
    in.read(reinterpret_cast<char*>(tail), 12);
    if (!in) return "cannot read it back";
    if (!std::equal(head, head + 8, kSignature)) return "not a PNG (bad signature)";
    if (!std::equal(tail, tail + 12, kEnd)) return "an incomplete PNG (no IEND chunk at its end)";
    return "";
  }
  if (ends_with(name, ".csv") || ends_with(name, ".json")) {
    in.seekg(static_cast<std::streamoff>(size - 1));
    char last = 0;
    in.get(last);
    if (!in) return "cannot read it back";
    if (last != '\n') return "incomplete (does not end with a whole line)";
  }
  return "";
}

void prepare_output_folder(const std::filesystem::path& out_dir) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::exists(out_dir, error)) {
    fs::create_directories(out_dir, error);
    if (error) {
      throw std::runtime_error(out_dir.string() + ": cannot create (" + error.message() + ")");
    }
    return;
  }
  if (!fs::is_directory(out_dir, error)) {
    throw std::runtime_error(out_dir.string() + ": exists and is not a folder");
  }
  std::vector<fs::path> listed;
  const fs::path manifest = out_dir / kOutputManifest;
  if (fs::is_regular_file(manifest, error)) {
    std::ifstream in(manifest);
    std::string line;
    while (std::getline(in, line)) {
      const fs::path relative = fs::path(line).lexically_normal();
      // Only plain relative paths inside the folder: a manifest cannot point outside it.
      if (line.empty() || relative.is_absolute() || *relative.begin() == "..") continue;
      listed.push_back(relative);
    }
  }
  // Anything not listed is refused before a single file is removed.
  for (auto it = fs::recursive_directory_iterator(out_dir, error);
       it != fs::recursive_directory_iterator(); it.increment(error)) {
    if (error) break;
    if (it->is_directory(error) || it->path() == manifest) continue;
    const fs::path relative = it->path().lexically_relative(out_dir).lexically_normal();
    if (std::find(listed.begin(), listed.end(), relative) == listed.end()) {
      throw std::runtime_error(
          out_dir.string() + ": refused: it holds " + it->path().string() +
          ", which an earlier `ahqp run` did not write (give a new or empty folder, or remove it)");
    }
  }
  for (const fs::path& relative : listed) fs::remove(out_dir / relative, error);
  fs::remove(manifest, error);
}

void record_output_folder(const std::filesystem::path& out_dir) {
  namespace fs = std::filesystem;
  std::error_code error;
  std::string text;
  for (auto it = fs::recursive_directory_iterator(out_dir, error);
       it != fs::recursive_directory_iterator(); it.increment(error)) {
    if (error) break;
    if (it->is_regular_file(error) && it->path().filename() != kOutputManifest) {
      text += it->path().lexically_relative(out_dir).string() + "\n";
    }
  }
  std::ofstream out(out_dir / kOutputManifest);
  out << text;
  out.close();
  if (!out) throw std::runtime_error((out_dir / kOutputManifest).string() + ": cannot write");
}

namespace {

// Frees the rows a run kept for its figures and plots, and gives the freed heap back to the system
// (glibc keeps freed small blocks otherwise; the renderer's large buffers are mapped afresh).
void release_rows(RunResult& run) {
  std::vector<analysis::RunLogSample>().swap(run.log.samples);
  std::vector<double>().swap(run.tau_dev);
  std::vector<Eigen::Vector3d>().swap(run.tool_position);
}

WrittenOutputs write_all(const Scenario& scenario, const RunResult& run, const RunResult* baseline,
                         const std::filesystem::path& out_dir, const OutputSettings& settings,
                         const std::function<void()>& before_snapshots) {
  WrittenOutputs written;
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error)
    throw std::runtime_error(out_dir.string() + ": cannot create (" + error.message() + ")");

  // A log streamed during the run is where it belongs already (or failed: say so).
  const auto log_of = [&](const RunResult& r, const std::filesystem::path& file) {
    std::error_code same_error;
    if (!r.log_file.empty() && std::filesystem::equivalent(r.log_file, file, same_error)) {
      if (!r.log_error.empty()) written.errors.push_back(r.log_error);
    } else {
      if (r.log_stride != 1) {
        throw std::runtime_error(file.string() + ": the run kept every " +
                                 std::to_string(r.log_stride) + "th row only; its full log is " +
                                 r.log_file.string());
      }
      try {
        analysis::write_run_log(r.log, file);
      } catch (const std::exception& e) {
        written.errors.push_back(e.what());
      }
    }
    written.files.push_back(file);
  };
  log_of(run, out_dir / "log.csv");
  if (baseline) {
    std::filesystem::create_directories(out_dir / "baseline");
    log_of(*baseline, out_dir / "baseline" / "log.csv");
  }
  written.metrics = scenario_metrics(scenario, run, baseline);
  try {
    write_text(out_dir / "metrics.json", written.metrics.dump(2));
  } catch (const std::exception& e) {
    written.errors.push_back(e.what());
  }
  written.files.push_back(out_dir / "metrics.json");

  if (settings.plots && scenario.plots) {
    try {
      render::PlotSettings plot;
      plot.title = scenario.name + (baseline ? " (dashed: baseline, fixed stiffness)" : "");
      for (const auto& png :
           render::write_log_plots(run.log, out_dir, plot, baseline ? &baseline->log : nullptr)) {
        written.files.push_back(png);
      }
    } catch (const std::exception& e) {
      written.errors.push_back(std::string("plots: ") + e.what());
    }
  }
  if (before_snapshots) before_snapshots();
  if (settings.snapshots) {
    try {
      write_snapshots(scenario, run, out_dir, written);
    } catch (const std::exception& e) {
      written.errors.push_back(std::string("snapshots: ") + e.what());
    }
  }
  for (const std::filesystem::path& file : written.files) {
    const std::string problem = check_output_file(file);
    if (!problem.empty()) written.errors.push_back(file.string() + ": " + problem);
  }
  try {
    record_output_folder(out_dir);
  } catch (const std::exception& e) {
    written.errors.push_back(e.what());
  }
  return written;
}

}  // namespace

WrittenOutputs write_outputs(const Scenario& scenario, const RunResult& run,
                             const RunResult* baseline, const std::filesystem::path& out_dir,
                             const OutputSettings& settings) {
  return write_all(scenario, run, baseline, out_dir, settings, nullptr);
}

WrittenOutputs write_outputs_releasing_rows(const Scenario& scenario, RunResult& run,
                                            RunResult* baseline,
                                            const std::filesystem::path& out_dir,
                                            const OutputSettings& settings) {
  return write_all(scenario, run, baseline, out_dir, settings, [&run, baseline] {
    release_rows(run);
    if (baseline) release_rows(*baseline);
#ifdef __GLIBC__
    malloc_trim(0);
#endif
  });
}

}  // namespace ahqp::scenario
