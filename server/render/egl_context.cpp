// EGL backend on Mesa's surfaceless platform: no display server, no GPU needed (llvmpipe).
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <string>

#include "server/render/gl_context.hpp"

namespace corniche::render {
namespace {

std::string egl_error(const char* what) {
  return std::string("egl: ") + what + " failed (error 0x" + [] {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04x", static_cast<unsigned>(eglGetError()));
    return std::string(buf);
  }() + ")";
}

class EglContext final : public GlContext {
 public:
  EglContext() {
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) throw RenderError("egl: no eglGetPlatformDisplayEXT");
    display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) throw RenderError(egl_error("eglGetPlatformDisplayEXT"));
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) throw RenderError(egl_error("eglInitialize"));
    try {
      const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                       EGL_PBUFFER_BIT,
                                       EGL_RENDERABLE_TYPE,
                                       EGL_OPENGL_BIT,
                                       EGL_RED_SIZE,
                                       8,
                                       EGL_GREEN_SIZE,
                                       8,
                                       EGL_BLUE_SIZE,
                                       8,
                                       EGL_DEPTH_SIZE,
                                       24,
                                       EGL_NONE};
      EGLConfig config = nullptr;
      EGLint n = 0;
      if (!eglChooseConfig(display_, config_attribs, &config, 1, &n) || n < 1)
        throw RenderError(egl_error("eglChooseConfig"));
      const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
      surface_ = eglCreatePbufferSurface(display_, config, pbuffer_attribs);
      if (surface_ == EGL_NO_SURFACE) throw RenderError(egl_error("eglCreatePbufferSurface"));
      if (!eglBindAPI(EGL_OPENGL_API)) throw RenderError(egl_error("eglBindAPI"));
      context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
      if (context_ == EGL_NO_CONTEXT) throw RenderError(egl_error("eglCreateContext"));
      if (!eglMakeCurrent(display_, surface_, surface_, context_))
        throw RenderError(egl_error("eglMakeCurrent"));
    } catch (...) {
      release();
      throw;
    }
  }
  ~EglContext() override { release(); }

  void* proc(const char* name) const override {
    return reinterpret_cast<void*>(eglGetProcAddress(name));
  }
  Backend backend() const override { return Backend::Egl; }

 private:
  void release() {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    // The display is left initialised: eglTerminate would pull it away from any other
    // renderer in the process sharing the same (default) surfaceless display.
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLSurface surface_ = EGL_NO_SURFACE;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> make_egl_context() {
  return std::make_unique<EglContext>();
}

}  // namespace corniche::render
