// The offscreen renderer: one interface, two GL backends (OSMesa and EGL surfaceless), chosen
// at start-up through make_renderer(). A Renderer is bound to the thread that created it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "server/render/camera.hpp"
#include "server/render/draw_list.hpp"

namespace corniche::render {

/// Which GL context provider renders the frames (both use Mesa's llvmpipe here).
enum class Backend {
  OSMesa,  ///< Mesa's offscreen library (Mesa <= 25.0; the design's choice on Debian 12)
  Egl,     ///< EGL on the surfaceless platform with a pbuffer (what newer Mesa keeps)
};

/// "osmesa" or "egl".
std::string_view backend_name(Backend b);
/// Parses "osmesa" or "egl"; empty for anything else.
std::optional<Backend> parse_backend(std::string_view name);

/// A context or GL resource that cannot be created; what() says which and why.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An RGBA image, 4 bytes per pixel, rows stored bottom-up as GL reads them.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // (4 * width * height)

  /// The pixel at column x, row y counted from the top: pointer to its 4 bytes (R, G, B, A).
  const std::uint8_t* at(int x, int y) const {
    return rgba.data() + 4 * (static_cast<std::size_t>(height - 1 - y) * width + x);
  }
};

/// Draws DrawLists offscreen and reads the pixels back.
class Renderer {
 public:
  virtual ~Renderer() = default;
  Renderer() = default;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders one frame at the current size and returns it (valid until the next call).
  virtual const Image& render(const DrawList& list, const Camera& camera) = 0;
  /// Changes the output size in pixels (both in [16, 4096]); throws RenderError otherwise.
  virtual void resize(int width, int height) = 0;
  /// The backend this renderer uses.
  virtual Backend backend() const = 0;
  /// GL_VERSION and GL_RENDERER strings of the context, e.g. for logs.
  virtual std::string gl_info() const = 0;
  /// Number of distinct meshes uploaded into buffer objects so far.
  virtual std::size_t uploaded_meshes() const = 0;
};

/// Creates a renderer of the given backend and size on the calling thread; throws RenderError
/// when the backend's context cannot be created.
std::unique_ptr<Renderer> make_renderer(Backend backend, int width, int height);

}  // namespace corniche::render
