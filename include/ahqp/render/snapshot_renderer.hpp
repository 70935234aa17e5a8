// Offscreen snapshots of a MuJoCo scene as PNG files, without a display (EGL, Mesa's software
// renderer on a machine without a GPU). MuJoCo types stay in the implementation.
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

struct mjModel_;

namespace ahqp::render {

/// Thrown when the scene cannot be loaded, no EGL/OpenGL context can be made, or a PNG cannot
/// be written. Rendering is for outer shells only (never inside a control tick).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A free camera looking at `lookat` (m, W) from `distance` (m); angles in degrees.
struct CameraSettings {
  Eigen::Vector3d lookat{0.45, 0.0, 0.3};
  double distance = 1.9;
  double azimuth = 150.0;
  double elevation = -22.0;
};

struct SnapshotSettings {
  int width = 800;
  int height = 600;
  CameraSettings camera;
  /// The shadow map's side (texels) is at most this (a scene asking for less keeps its own).
  /// MuJoCo's default, 4096, is a 64 MB depth texture (4096² × 4 bytes), 50 MB of a run's peak
  /// memory; at 2048 an 800 × 600 snapshot of the Panda scene differs in 37 pixels on the
  /// shadows' edges. 0: the scene's own size.
  int max_shadow_size = 2048;
};

/// A coloured sphere drawn on top of the scene (a target, the person's hand, x_d).
struct Marker {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double radius = 0.015;
  Eigen::Vector4f rgba{1.0f, 0.2f, 0.2f, 0.8f};
};

struct Overlay;  // render/overlay.hpp

class SnapshotRenderer {
 public:
  /// Loads its own copy of `scene_file` (MJCF). Throws RenderError naming the file.
  explicit SnapshotRenderer(const std::filesystem::path& scene_file,
                            const SnapshotSettings& settings = {});
  /// Renders its own copy of an already loaded MuJoCo model (e.g. a simulated plant's, whose scene
  /// is composed before loading). Throws RenderError when no context can be made.
  explicit SnapshotRenderer(const mjModel_* model, const SnapshotSettings& settings = {});
  ~SnapshotRenderer();
  SnapshotRenderer(const SnapshotRenderer&) = delete;
  SnapshotRenderer& operator=(const SnapshotRenderer&) = delete;

  /// Size of the scene's generalised position (MuJoCo nq, free joints included).
  int num_positions() const;

  /// Renders the scene at `qpos` (num_positions() entries) with `markers`, returns RGB rows top
  /// first (width·height·3 bytes).
  std::vector<unsigned char> render(const Eigen::Ref<const Eigen::VectorXd>& qpos,
                                    const std::vector<Marker>& markers = {});
  /// The same with an overlay (render/overlay.hpp: markers, arrows, text, a banner).
  std::vector<unsigned char> render(const Eigen::Ref<const Eigen::VectorXd>& qpos,
                                    const Overlay& overlay);
  /// render() then writes a PNG. Throws RenderError when the file cannot be written.
  void render_png(const Eigen::Ref<const Eigen::VectorXd>& qpos,
                  const std::filesystem::path& png_file, const std::vector<Marker>& markers = {});

  const SnapshotSettings& settings() const { return settings_; }

 private:
  struct Impl;
  void check_size() const;
  void set_up(const std::string& what);  // context, scene and camera for impl_->model
  SnapshotSettings settings_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ahqp::render
