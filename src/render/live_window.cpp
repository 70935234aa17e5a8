#include <ahqp/render/live_window.hpp>

#include "../robot/mujoco_error_handlers.hpp"
#include "overlay_drawing.hpp"

#include <GLFW/glfw3.h>
#include <lodepng.h>
#include <mujoco/mujoco.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cstdlib>
#include <string>

namespace ahqp::render {
namespace {

std::string g_glfw_error;  // main thread only (GLFW's rule)

void glfw_error(int code, const char* text) {
  g_glfw_error = std::string(text ? text : "") + " (GLFW error " + std::to_string(code) + ")";
}

constexpr const char* kNoDisplayHint =
    "; a window needs a display: on a machine without one run it under a virtual X server, e.g. "
    "`xvfb-run -a -s \"-screen 0 1280x1024x24\" ahqp view SCENARIO.yaml` (Debian package xvfb)";

}  // namespace

struct LiveWindow::Impl {
  GLFWwindow* window = nullptr;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  int grab_root = -1;
  int width = 0, height = 0;  // framebuffer of the last draw

  // Mouse state, updated by the callbacks during poll().
  bool left = false, right = false, grabbing = false, pressed = false, released = false;
  double cursor_x = 0.0, cursor_y = 0.0;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  Eigen::Vector3d tool = Eigen::Vector3d::Zero();
  std::vector<WindowKey> keys;

  ~Impl() {
    if (window) glfwMakeContextCurrent(window);
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
    if (data) mj_deleteData(data);
    if (model) mj_deleteModel(model);
    if (window) glfwDestroyWindow(window);
    glfwTerminate();
  }

  // Metres per screen pixel in the plane through the tool point facing the camera.
  void camera_axes(Eigen::Vector3d& right_axis, Eigen::Vector3d& up_axis, double& scale) const {
    const mjvGLCamera cam = mjv_averageCamera(scene.camera, scene.camera + 1);
    const Eigen::Vector3d forward(cam.forward[0], cam.forward[1], cam.forward[2]);
    up_axis = Eigen::Vector3d(cam.up[0], cam.up[1], cam.up[2]);
    right_axis = forward.cross(up_axis).normalized();
    const Eigen::Vector3d position(cam.pos[0], cam.pos[1], cam.pos[2]);
    const double depth = std::max(0.05, (tool - position).dot(forward));
    int w = 0, h = 0;
    glfwGetWindowSize(window, &w, &h);
    scale = depth * (cam.frustum_top - cam.frustum_bottom) / cam.frustum_near / std::max(1, h);
  }

  void on_button(int button, int action, int mods) {
    // The cursor as the move events left it (glfwGetCursorPos would give the pointer's position
    // now, past moves still queued, and the queued moves would then look like no motion).
    const double x = cursor_x, y = cursor_y;
    if (button == GLFW_MOUSE_BUTTON_LEFT) {
      left = action == GLFW_PRESS;
      if (action == GLFW_PRESS) {
        bool grab = (mods & GLFW_MOD_CONTROL) != 0;
        if (!grab && width > 0 && height > 0) {
          int w = 0, h = 0;
          glfwGetWindowSize(window, &w, &h);
          mjtNum point[3];
          int geom = -1, skin = -1;
          const int body =
              mjv_select(model, data, &option, static_cast<mjtNum>(width) / std::max(1, height),
                         x / std::max(1, w), (h - y) / std::max(1, h), &scene, point, &geom, &skin);
          grab = body >= 0 && model->body_rootid[body] == grab_root;
        }
        if (grab && !grabbing) {
          grabbing = true;
          pressed = true;
          anchor = tool;
        }
      } else if (grabbing) {
        grabbing = false;
        released = true;
      }
    } else if (button == GLFW_MOUSE_BUTTON_RIGHT) {
      right = action == GLFW_PRESS;
    }
  }

  void on_move(double x, double y) {
    const double dx = x - cursor_x, dy = y - cursor_y;
    cursor_x = x;
    cursor_y = y;
    int w = 0, h = 0;
    glfwGetWindowSize(window, &w, &h);
    if (grabbing) {
      Eigen::Vector3d right_axis, up_axis;
      double scale = 0.0;
      camera_axes(right_axis, up_axis, scale);
      anchor += scale * (dx * right_axis - dy * up_axis);
    } else if (left) {
      mjv_moveCamera(model, mjMOUSE_ROTATE_V, dx / std::max(1, h), dy / std::max(1, h), &scene,
                     &camera);
    } else if (right) {
      mjv_moveCamera(model, mjMOUSE_MOVE_V, dx / std::max(1, h), dy / std::max(1, h), &scene,
                     &camera);
    }
  }

  void on_key(int key, int action) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    switch (key) {
      case GLFW_KEY_SPACE:
        keys.push_back(WindowKey::kPause);
        break;
      case GLFW_KEY_RIGHT:
      case GLFW_KEY_N:
        keys.push_back(WindowKey::kStep);
        break;
      case GLFW_KEY_R:
      case GLFW_KEY_BACKSPACE:
        keys.push_back(WindowKey::kReset);
        break;
      case GLFW_KEY_S:
        keys.push_back(WindowKey::kSlowMotion);
        break;
      case GLFW_KEY_B:
        keys.push_back(WindowKey::kBaseline);
        break;
      case GLFW_KEY_P:
        keys.push_back(WindowKey::kScreenshot);
        break;
      case GLFW_KEY_H:
      case GLFW_KEY_F1:
        keys.push_back(WindowKey::kHelp);
        break;
      case GLFW_KEY_Q:
      case GLFW_KEY_ESCAPE:
        keys.push_back(WindowKey::kQuit);
        break;
      default:
        break;
    }
  }
};

LiveWindow::LiveWindow(const mjModel_* model, int grab_body, const WindowSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  mjv_defaultScene(&impl_->scene);
  mjv_defaultCamera(&impl_->camera);
  mjv_defaultOption(&impl_->option);
  mjr_defaultContext(&impl_->context);
  if (!model) throw RenderError("window: no model given");
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((!display || !*display) && (!wayland || !*wayland)) {
    throw RenderError(std::string("cannot open a window: no display (DISPLAY is not set)") +
                      kNoDisplayHint);
  }
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) {
    throw RenderError("cannot open a window: " + g_glfw_error + kNoDisplayHint);
  }
  glfwWindowHint(GLFW_VISIBLE, GLFW_TRUE);
  impl_->window =
      glfwCreateWindow(settings.width, settings.height, settings.title.c_str(), nullptr, nullptr);
  if (!impl_->window) {
    throw RenderError("cannot open a window: " + g_glfw_error + kNoDisplayHint);
  }
  glfwMakeContextCurrent(impl_->window);
  glfwSwapInterval(1);
  glfwSetWindowUserPointer(impl_->window, impl_.get());
  glfwSetMouseButtonCallback(impl_->window, [](GLFWwindow* w, int button, int action, int mods) {
    static_cast<Impl*>(glfwGetWindowUserPointer(w))->on_button(button, action, mods);
  });
  glfwSetCursorPosCallback(impl_->window, [](GLFWwindow* w, double x, double y) {
    static_cast<Impl*>(glfwGetWindowUserPointer(w))->on_move(x, y);
  });
  glfwGetCursorPos(impl_->window, &impl_->cursor_x, &impl_->cursor_y);
  glfwSetCursorEnterCallback(impl_->window, [](GLFWwindow* w, int entered) {
    if (!entered) return;
    Impl* impl = static_cast<Impl*>(glfwGetWindowUserPointer(w));
    glfwGetCursorPos(w, &impl->cursor_x, &impl->cursor_y);
  });
  glfwSetScrollCallback(impl_->window, [](GLFWwindow* w, double, double y) {
    Impl* impl = static_cast<Impl*>(glfwGetWindowUserPointer(w));
    mjv_moveCamera(impl->model, mjMOUSE_ZOOM, 0.0, -0.05 * y, &impl->scene, &impl->camera);
  });
  glfwSetKeyCallback(impl_->window, [](GLFWwindow* w, int key, int, int action, int) {
    static_cast<Impl*>(glfwGetWindowUserPointer(w))->on_key(key, action);
  });

  robot::detail::install_mujoco_handlers();
  impl_->model = mj_copyModel(nullptr, model);
  if (!impl_->model) throw RenderError("window: cannot copy the model");
  impl_->data = mj_makeData(impl_->model);
  if (grab_body < 0 || grab_body >= impl_->model->nbody) {
    throw RenderError("window: no body with id " + std::to_string(grab_body));
  }
  impl_->grab_root = impl_->model->body_rootid[grab_body];
  mjv_makeScene(impl_->model, &impl_->scene, 2000);
  mjr_makeContext(impl_->model, &impl_->context, mjFONTSCALE_150);
  detail::set_camera(settings.camera, impl_->camera);
}

LiveWindow::~LiveWindow() = default;

WindowInput LiveWindow::poll(const Eigen::Vector3d& tool, double wait_s) {
  Impl& impl = *impl_;
  impl.tool = tool;
  impl.pressed = impl.released = false;
  impl.keys.clear();
  if (wait_s > 0.0)
    glfwWaitEventsTimeout(wait_s);
  else
    glfwPollEvents();
  WindowInput input;
  input.keys = impl.keys;
  input.pressed = impl.pressed;
  input.released = impl.released;
  input.grabbing = impl.grabbing || impl.pressed;
  input.anchor = impl.anchor;
  input.close_requested = glfwWindowShouldClose(impl.window) != 0;
  return input;
}

void LiveWindow::draw(const Eigen::Ref<const Eigen::VectorXd>& qpos, const Overlay& overlay,
                      std::vector<unsigned char>* capture) {
  Impl& impl = *impl_;
  if (qpos.size() != impl.model->nq) {
    throw RenderError("window: qpos has " + std::to_string(qpos.size()) +
                      " entries, the scene has nq = " + std::to_string(impl.model->nq));
  }
  glfwMakeContextCurrent(impl.window);
  for (int i = 0; i < impl.model->nq; ++i) impl.data->qpos[i] = qpos[i];
  mj_forward(impl.model, impl.data);
  glfwGetFramebufferSize(impl.window, &impl.width, &impl.height);
  const mjrRect viewport = {0, 0, impl.width, impl.height};
  mjv_updateScene(impl.model, impl.data, &impl.option, nullptr, &impl.camera, mjCAT_ALL,
                  &impl.scene);
  detail::add_overlay_geoms(overlay, impl.scene);
  mjr_render(viewport, &impl.scene, &impl.context);
  detail::draw_overlay_text(overlay, viewport, impl.context);
  if (capture && impl.width > 0 && impl.height > 0)
    *capture = detail::read_rgb(viewport, impl.context);
  glfwSwapBuffers(impl.window);
}

int LiveWindow::frame_width() const {
  return impl_->width;
}
int LiveWindow::frame_height() const {
  return impl_->height;
}

void write_png(const std::filesystem::path& file, const std::vector<unsigned char>& rgb, int width,
               int height) {
  if (width <= 0 || height <= 0 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
    throw RenderError(file.string() + ": no frame to write");
  }
  const unsigned status = lodepng::encode(file.string(), rgb, static_cast<unsigned>(width),
                                          static_cast<unsigned>(height), LCT_RGB);
  if (status != 0) {
    throw RenderError(file.string() + ": cannot write PNG (" + lodepng_error_text(status) + ")");
  }
}

}  // namespace ahqp::render
