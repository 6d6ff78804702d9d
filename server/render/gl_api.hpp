// Internal: the GL functions the renderer uses, looked up from the current context's library.
#pragma once

#include <GL/glcorearb.h>

#include "server/render/gl_context.hpp"

namespace corniche::render {

// X(name, NAME): the function gl<name> whose pointer type is PFNGL<NAME>PROC.
#define CORNICHE_GL_FUNCTIONS(X)                        \
  X(GetString, GETSTRING)                               \
  X(GetError, GETERROR)                                 \
  X(Viewport, VIEWPORT)                                 \
  X(ClearColor, CLEARCOLOR)                             \
  X(Clear, CLEAR)                                       \
  X(Enable, ENABLE)                                     \
  X(Disable, DISABLE)                                   \
  X(DepthMask, DEPTHMASK)                               \
  X(BlendFunc, BLENDFUNC)                               \
  X(LineWidth, LINEWIDTH)                               \
  X(PolygonOffset, POLYGONOFFSET)                       \
  X(PixelStorei, PIXELSTOREI)                           \
  X(ReadPixels, READPIXELS)                             \
  X(Finish, FINISH)                                     \
  X(GenBuffers, GENBUFFERS)                             \
  X(BindBuffer, BINDBUFFER)                             \
  X(BufferData, BUFFERDATA)                             \
  X(DeleteBuffers, DELETEBUFFERS)                       \
  X(GenVertexArrays, GENVERTEXARRAYS)                   \
  X(BindVertexArray, BINDVERTEXARRAY)                   \
  X(DeleteVertexArrays, DELETEVERTEXARRAYS)             \
  X(EnableVertexAttribArray, ENABLEVERTEXATTRIBARRAY)   \
  X(VertexAttribPointer, VERTEXATTRIBPOINTER)           \
  X(VertexAttrib3f, VERTEXATTRIB3F)                     \
  X(DisableVertexAttribArray, DISABLEVERTEXATTRIBARRAY) \
  X(CreateShader, CREATESHADER)                         \
  X(ShaderSource, SHADERSOURCE)                         \
  X(CompileShader, COMPILESHADER)                       \
  X(GetShaderiv, GETSHADERIV)                           \
  X(GetShaderInfoLog, GETSHADERINFOLOG)                 \
  X(DeleteShader, DELETESHADER)                         \
  X(CreateProgram, CREATEPROGRAM)                       \
  X(AttachShader, ATTACHSHADER)                         \
  X(BindAttribLocation, BINDATTRIBLOCATION)             \
  X(LinkProgram, LINKPROGRAM)                           \
  X(GetProgramiv, GETPROGRAMIV)                         \
  X(GetProgramInfoLog, GETPROGRAMINFOLOG)               \
  X(UseProgram, USEPROGRAM)                             \
  X(DeleteProgram, DELETEPROGRAM)                       \
  X(GetUniformLocation, GETUNIFORMLOCATION)             \
  X(UniformMatrix4fv, UNIFORMMATRIX4FV)                 \
  X(UniformMatrix3fv, UNIFORMMATRIX3FV)                 \
  X(Uniform4fv, UNIFORM4FV)                             \
  X(Uniform3fv, UNIFORM3FV)                             \
  X(Uniform1i, UNIFORM1I)                               \
  X(DrawElements, DRAWELEMENTS)                         \
  X(DrawArrays, DRAWARRAYS)                             \
  X(GenFramebuffers, GENFRAMEBUFFERS)                   \
  X(BindFramebuffer, BINDFRAMEBUFFER)                   \
  X(DeleteFramebuffers, DELETEFRAMEBUFFERS)             \
  X(FramebufferRenderbuffer, FRAMEBUFFERRENDERBUFFER)   \
  X(CheckFramebufferStatus, CHECKFRAMEBUFFERSTATUS)     \
  X(GenRenderbuffers, GENRENDERBUFFERS)                 \
  X(BindRenderbuffer, BINDRENDERBUFFER)                 \
  X(DeleteRenderbuffers, DELETERENDERBUFFERS)           \
  X(RenderbufferStorage, RENDERBUFFERSTORAGE)

/// Pointers to every GL function in CORNICHE_GL_FUNCTIONS.
struct GlApi {
#define CORNICHE_GL_MEMBER(name, NAME) PFNGL##NAME##PROC name = nullptr;
  CORNICHE_GL_FUNCTIONS(CORNICHE_GL_MEMBER)
#undef CORNICHE_GL_MEMBER

  /// Looks every function up in `context`; throws RenderError naming the first missing one.
  void load(const GlContext& context);
};

}  // namespace corniche::render
