#include <ahqp/render/snapshot_renderer.hpp>

#include "egl_context.hpp"

#include <lodepng.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <string>

namespace ahqp::render {

struct SnapshotRenderer::Impl {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;

  ~Impl() {
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
    if (data) mj_deleteData(data);
    if (model) mj_deleteModel(model);
  }
};

SnapshotRenderer::SnapshotRenderer(const std::filesystem::path& scene_file,
                                   const SnapshotSettings& settings)
    : settings_(settings), impl_(std::make_unique<Impl>()) {
  if (settings.width < 16 || settings.height < 16 || settings.width > 4096 ||
      settings.height > 4096) {
    throw RenderError("snapshot size " + std::to_string(settings.width) + "x" +
                      std::to_string(settings.height) + " is outside 16..4096 pixels");
  }
  if (!std::filesystem::exists(scene_file)) {
    throw RenderError(scene_file.string() + ": no such scene file");
  }
  char error[1000] = "";
  impl_->model = mj_loadXML(scene_file.c_str(), nullptr, error, sizeof error);
  if (!impl_->model) throw RenderError(scene_file.string() + ": " + error);
  impl_->model->vis.global.offwidth = std::max(impl_->model->vis.global.offwidth, settings.width);
  impl_->model->vis.global.offheight =
      std::max(impl_->model->vis.global.offheight, settings.height);
  impl_->data = mj_makeData(impl_->model);

  mjv_defaultScene(&impl_->scene);
  mjv_defaultCamera(&impl_->camera);
  mjv_defaultOption(&impl_->option);
  mjr_defaultContext(&impl_->context);
  make_egl_context_current();
  mjv_makeScene(impl_->model, &impl_->scene, 2000);
  mjr_makeContext(impl_->model, &impl_->context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->context);
  if (impl_->context.currentBuffer != mjFB_OFFSCREEN) {
    throw RenderError(scene_file.string() + ": the OpenGL context has no offscreen buffer");
  }
  const CameraSettings& c = settings.camera;
  impl_->camera.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) impl_->camera.lookat[i] = c.lookat[i];
  impl_->camera.distance = c.distance;
  impl_->camera.azimuth = c.azimuth;
  impl_->camera.elevation = c.elevation;
}

SnapshotRenderer::~SnapshotRenderer() = default;

int SnapshotRenderer::num_positions() const {
  return impl_->model->nq;
}

std::vector<unsigned char> SnapshotRenderer::render(const Eigen::Ref<const Eigen::VectorXd>& qpos,
                                                    const std::vector<Marker>& markers) {
  if (qpos.size() != impl_->model->nq) {
    throw RenderError("snapshot: qpos has " + std::to_string(qpos.size()) +
                      " entries, the scene has nq = " + std::to_string(impl_->model->nq));
  }
  make_egl_context_current();
  mjModel* m = impl_->model;
  mjData* d = impl_->data;
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = qpos[i];
  mj_forward(m, d);
  mjv_updateScene(m, d, &impl_->option, nullptr, &impl_->camera, mjCAT_ALL, &impl_->scene);
  for (const Marker& marker : markers) {
    if (impl_->scene.ngeom >= impl_->scene.maxgeom) break;
    mjvGeom* g = impl_->scene.geoms + impl_->scene.ngeom++;
    const mjtNum size[3] = {marker.radius, marker.radius, marker.radius};
    const mjtNum pos[3] = {marker.position.x(), marker.position.y(), marker.position.z()};
    const float rgba[4] = {marker.rgba[0], marker.rgba[1], marker.rgba[2], marker.rgba[3]};
    mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba);
    g->category = mjCAT_DECOR;
  }
  const mjrRect viewport = {0, 0, settings_.width, settings_.height};
  mjr_render(viewport, &impl_->scene, &impl_->context);
  const std::size_t row = static_cast<std::size_t>(settings_.width) * 3;
  std::vector<unsigned char> bottom_up(row * static_cast<std::size_t>(settings_.height));
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &impl_->context);
  std::vector<unsigned char> top_down(bottom_up.size());
  for (int r = 0; r < settings_.height; ++r) {
    std::copy_n(bottom_up.begin() + static_cast<std::ptrdiff_t>(row * r), row,
                top_down.begin() + static_cast<std::ptrdiff_t>(row * (settings_.height - 1 - r)));
  }
  return top_down;
}

void SnapshotRenderer::render_png(const Eigen::Ref<const Eigen::VectorXd>& qpos,
                                  const std::filesystem::path& png_file,
                                  const std::vector<Marker>& markers) {
  const std::vector<unsigned char> rgb = render(qpos, markers);
  const unsigned status =
      lodepng::encode(png_file.string(), rgb, static_cast<unsigned>(settings_.width),
                      static_cast<unsigned>(settings_.height), LCT_RGB);
  if (status != 0) {
    throw RenderError(png_file.string() + ": cannot write PNG (" + lodepng_error_text(status) +
                      ")");
  }
}

}  // namespace ahqp::render
