#include <ahqp/render/snapshot_renderer.hpp>

#include "../robot/mujoco_error_handlers.hpp"
#include "egl_context.hpp"
#include "overlay_drawing.hpp"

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

void SnapshotRenderer::check_size() const {
  if (settings_.width < 16 || settings_.height < 16 || settings_.width > 4096 ||
      settings_.height > 4096) {
    throw RenderError("snapshot size " + std::to_string(settings_.width) + "x" +
                      std::to_string(settings_.height) + " is outside 16..4096 pixels");
  }
}

SnapshotRenderer::SnapshotRenderer(const std::filesystem::path& scene_file,
                                   const SnapshotSettings& settings)
    : settings_(settings), impl_(std::make_unique<Impl>()) {
  check_size();
  if (!std::filesystem::exists(scene_file)) {
    throw RenderError(scene_file.string() + ": no such scene file");
  }
  robot::detail::install_mujoco_handlers();
  char error[1000] = "";
  try {
    impl_->model = mj_loadXML(scene_file.c_str(), nullptr, error, sizeof error);
  } catch (const robot::detail::MujocoAbort& e) {
    throw RenderError(scene_file.string() + ": MuJoCo error: " + e.what());
  }
  if (!impl_->model) throw RenderError(scene_file.string() + ": " + error);
  set_up(scene_file.string());
}

SnapshotRenderer::SnapshotRenderer(const mjModel_* model, const SnapshotSettings& settings)
    : settings_(settings), impl_(std::make_unique<Impl>()) {
  check_size();
  if (!model) throw RenderError("snapshot: no model given");
  robot::detail::install_mujoco_handlers();
  impl_->model = mj_copyModel(nullptr, model);
  if (!impl_->model) throw RenderError("snapshot: cannot copy the model");
  set_up("the given model");
}

void SnapshotRenderer::set_up(const std::string& what) {
  impl_->model->vis.global.offwidth = std::max(impl_->model->vis.global.offwidth, settings_.width);
  impl_->model->vis.global.offheight =
      std::max(impl_->model->vis.global.offheight, settings_.height);
  if (settings_.max_shadow_size > 0) {
    impl_->model->vis.quality.shadowsize =
        std::min(impl_->model->vis.quality.shadowsize, settings_.max_shadow_size);
  }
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
    throw RenderError(what + ": the OpenGL context has no offscreen buffer");
  }
  detail::set_camera(settings_.camera, impl_->camera);
}

SnapshotRenderer::~SnapshotRenderer() = default;

int SnapshotRenderer::num_positions() const {
  return impl_->model->nq;
}

std::vector<unsigned char> SnapshotRenderer::render(const Eigen::Ref<const Eigen::VectorXd>& qpos,
                                                    const std::vector<Marker>& markers) {
  Overlay overlay;
  overlay.markers = markers;
  return render(qpos, overlay);
}

std::vector<unsigned char> SnapshotRenderer::render(const Eigen::Ref<const Eigen::VectorXd>& qpos,
                                                    const Overlay& overlay) {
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
  detail::add_overlay_geoms(overlay, impl_->scene);
  const mjrRect viewport = {0, 0, settings_.width, settings_.height};
  mjr_render(viewport, &impl_->scene, &impl_->context);
  detail::draw_overlay_text(overlay, viewport, impl_->context);
  return detail::read_rgb(viewport, impl_->context);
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
