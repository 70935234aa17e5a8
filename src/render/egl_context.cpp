#include "egl_context.hpp"

#include <ahqp/render/snapshot_renderer.hpp>

#include <EGL/egl.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>

namespace ahqp::render {

namespace {

struct EglContext {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
  return std::string("EGL: ") + what + " failed (error " + code +
         "); offscreen rendering needs Mesa's EGL (package libegl-mesa0)";
}

EglContext create_context() {
  // Mesa's surfaceless platform renders without any display server.
  setenv("EGL_PLATFORM", "surfaceless", /*overwrite=*/0);
  EglContext egl;
  egl.display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  EGLint major = 0, minor = 0;
  if (egl.display == EGL_NO_DISPLAY || !eglInitialize(egl.display, &major, &minor)) {
    throw RenderError(egl_error("eglInitialize"));
  }
  const EGLint attributes[] = {EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_ALPHA_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(egl.display, attributes, &config, 1, &count) || count < 1) {
    throw RenderError(egl_error("eglChooseConfig"));
  }
  if (!eglBindAPI(EGL_OPENGL_API)) throw RenderError(egl_error("eglBindAPI"));
  egl.context = eglCreateContext(egl.display, config, EGL_NO_CONTEXT, nullptr);
  if (egl.context == EGL_NO_CONTEXT) throw RenderError(egl_error("eglCreateContext"));
  return egl;
}

}  // namespace

void make_egl_context_current() {
  static std::mutex mutex;
  static EglContext egl;
  std::lock_guard<std::mutex> lock(mutex);
  if (egl.context == EGL_NO_CONTEXT) egl = create_context();
  if (!eglMakeCurrent(egl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl.context)) {
    throw RenderError(egl_error("eglMakeCurrent"));
  }
}

}  // namespace ahqp::render
