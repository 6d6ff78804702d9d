// JPEG encoding of rendered frames with libjpeg-turbo.
#pragma once

#include <cstdint>
#include <vector>

#include "server/render/renderer.hpp"

namespace corniche::render {

/// Owns one turbojpeg compressor; not thread-safe, use one per thread.
class JpegEncoder {
 public:
  /// Creates the compressor; throws RenderError if libjpeg-turbo fails.
  JpegEncoder();
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  /// Encodes a bottom-up RGBA image at `quality` (1-100, 4:2:0 subsampling) into `out`
  /// (resized to the JPEG's length); throws RenderError on failure.
  void encode(const Image& image, int quality, std::vector<std::uint8_t>& out);

 private:
  void* handle_ = nullptr;  // tjhandle
};

/// Decodes a JPEG into a top-down RGB buffer (3 bytes per pixel) for tests and tools; returns
/// false on a malformed stream.
bool decode_jpeg(const std::vector<std::uint8_t>& jpeg, int& width, int& height,
                 std::vector<std::uint8_t>& rgb);

}  // namespace corniche::render
