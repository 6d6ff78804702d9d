// Internal: a current GL context from one backend, and the way to look up its GL functions.
// The common GL code calls GL only through pointers looked up here, so the OSMesa and EGL
// libraries can share one binary without their gl* symbols clashing.
#pragma once

#include <memory>

#include "server/render/renderer.hpp"

namespace corniche::render {

/// A GL context made current on the creating thread; destroyed with the object.
class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Address of a GL function in this context's library, or nullptr.
  virtual void* proc(const char* name) const = 0;
  /// The backend of this context.
  virtual Backend backend() const = 0;
};

/// OSMesa context (compatibility profile) with a tiny colour buffer; rendering goes to an FBO.
std::unique_ptr<GlContext> make_osmesa_context();
/// EGL surfaceless-platform context (desktop GL API) with a 1x1 pbuffer; rendering to an FBO.
std::unique_ptr<GlContext> make_egl_context();

}  // namespace corniche::render
