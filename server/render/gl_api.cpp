#include "server/render/gl_api.hpp"

#include <string>

namespace corniche::render {

void GlApi::load(const GlContext& context) {
#define CORNICHE_GL_LOAD(name, NAME)                                    \
  name = reinterpret_cast<PFNGL##NAME##PROC>(context.proc("gl" #name)); \
  if (!name) throw RenderError(std::string(backend_name(context.backend())) + ": no gl" #name);
  CORNICHE_GL_FUNCTIONS(CORNICHE_GL_LOAD)
#undef CORNICHE_GL_LOAD
}

}  // namespace corniche::render
