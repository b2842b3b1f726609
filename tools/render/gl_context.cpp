#include "tools/render/gl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <cstdio>

namespace rtr::render {
namespace {

std::string eglFailure(const char* step) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "headless OpenGL unavailable: %s failed (EGL error 0x%04x)", step,
                static_cast<unsigned>(eglGetError()));
  return buf;
}

}  // namespace

GlContext::GlContext() {
  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client_ext == nullptr || std::string(client_ext).find("EGL_MESA_platform_surfaceless") == std::string::npos) {
    throw RenderUnavailable(
        "headless OpenGL unavailable: libEGL offers no EGL_MESA_platform_surfaceless (install "
        "libegl-mesa0 and libgl1-mesa-dri)");
  }
  const auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_display == nullptr) throw RenderUnavailable(eglFailure("eglGetProcAddress(eglGetPlatformDisplayEXT)"));
  EGLDisplay display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) throw RenderUnavailable(eglFailure("eglGetPlatformDisplayEXT(surfaceless)"));
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) throw RenderUnavailable(eglFailure("eglInitialize"));
  display_ = display;
  auto fail = [&](const char* step) {
    const std::string message = eglFailure(step);
    eglTerminate(display);
    display_ = nullptr;
    throw RenderUnavailable(message);
  };
  if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE) fail("eglBindAPI(EGL_OPENGL_ES_API)");
  // No surface at all: a configless context (EGL_KHR_no_config_context) when offered, else the
  // first ES 3 config.
  EGLConfig config = EGL_NO_CONFIG_KHR;
  const std::string display_ext = eglQueryString(display, EGL_EXTENSIONS);
  if (display_ext.find("EGL_KHR_no_config_context") == std::string::npos &&
      display_ext.find("EGL_MESA_configless_context") == std::string::npos) {
    const EGLint attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
    EGLint count = 0;
    if (eglChooseConfig(display, attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
      fail("eglChooseConfig(OpenGL ES 3)");
    }
  }
  if (display_ext.find("EGL_KHR_surfaceless_context") == std::string::npos) {
    fail("EGL_KHR_surfaceless_context lookup");
  }
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) fail("eglCreateContext(OpenGL ES 3.0)");
  context_ = context;
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
    eglDestroyContext(display, context);
    context_ = nullptr;
    fail("eglMakeCurrent(no surface)");
  }
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  description_ = std::string(renderer ? renderer : "?") + " | " + (version ? version : "?");
}

GlContext::~GlContext() {
  if (display_ == nullptr) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_ != nullptr) eglDestroyContext(display_, context_);
  eglTerminate(display_);
  eglReleaseThread();
}

}  // namespace rtr::render
