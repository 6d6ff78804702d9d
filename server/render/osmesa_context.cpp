// OSMesa backend. Only libOSMesa provides GL here (linking libGL too gives blank images).
#include <GL/osmesa.h>

#include <vector>

#include "server/render/gl_context.hpp"

namespace corniche::render {
namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext() {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw RenderError("osmesa: OSMesaCreateContextAttribs failed");
    // The default framebuffer is never read: frames go to an FBO of the requested size.
    buffer_.assign(4 * 4 * 4, 0);
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 4, 4)) {
      OSMesaDestroyContext(ctx_);
      throw RenderError("osmesa: OSMesaMakeCurrent failed");
    }
  }
  ~OsMesaContext() override { OSMesaDestroyContext(ctx_); }

  void* proc(const char* name) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }
  Backend backend() const override { return Backend::OSMesa; }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context() {
  return std::make_unique<OsMesaContext>();
}

}  // namespace corniche::render
