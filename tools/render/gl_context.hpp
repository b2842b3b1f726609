#pragma once
// A headless OpenGL ES 3 context: EGL on Mesa's surfaceless platform (EGL_PLATFORM_SURFACELESS_MESA
// through eglGetPlatformDisplayEXT), no window and no pbuffer; drawing goes into framebuffer
// objects (scene_renderer.hpp). Works on llvmpipe (CPU) as well as on a GPU driver.
#include <stdexcept>
#include <string>

namespace rtr::render {

/// EGL or the GL ES 3 context cannot be created on this machine (no libEGL driver, no surfaceless
/// platform). The message says which step failed and the EGL error code.
class RenderUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Owns the EGL display and context and makes the context current on the creating thread.
/// One per process at a time is enough; it is not copyable.
class GlContext {
 public:
  /// Throws RenderUnavailable when EGL or the context cannot be set up.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// "llvmpipe (LLVM 15.0.6, 256 bits) | OpenGL ES 3.2 Mesa 22.3.6" (GL_RENDERER | GL_VERSION).
  const std::string& description() const { return description_; }

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string description_;
};

}  // namespace rtr::render
