// The process's one headless OpenGL context (EGL, surfaceless platform).
#pragma once

namespace ahqp::render {

/// Makes the shared EGL context current on the calling thread, creating it on first use.
/// Throws RenderError when EGL cannot provide a desktop-OpenGL context.
void make_egl_context_current();

}  // namespace ahqp::render
