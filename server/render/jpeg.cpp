#include "server/render/jpeg.hpp"

#include <turbojpeg.h>

#include <algorithm>
#include <string>

namespace corniche::render {

JpegEncoder::JpegEncoder() : handle_(tjInitCompress()) {
  if (!handle_) throw RenderError(std::string("turbojpeg: ") + tjGetErrorStr2(nullptr));
}

JpegEncoder::~JpegEncoder() {
  tjDestroy(static_cast<tjhandle>(handle_));
}

void JpegEncoder::encode(const Image& image, int quality, std::vector<std::uint8_t>& out) {
  quality = std::clamp(quality, 1, 100);
  // Compress into our own buffer, sized to the worst case once, so turbojpeg never allocates.
  const unsigned long bound = tjBufSize(image.width, image.height, TJSAMP_420);
  out.resize(bound);
  unsigned char* dst = out.data();
  unsigned long size = bound;
  if (tjCompress2(static_cast<tjhandle>(handle_), image.rgba.data(), image.width, 0, image.height,
                  TJPF_RGBX, &dst, &size, TJSAMP_420, quality,
                  TJFLAG_BOTTOMUP | TJFLAG_NOREALLOC | TJFLAG_FASTDCT) != 0)
    throw RenderError(std::string("turbojpeg: ") + tjGetErrorStr2(static_cast<tjhandle>(handle_)));
  out.resize(size);
}

bool decode_jpeg(const std::vector<std::uint8_t>& jpeg, int& width, int& height,
                 std::vector<std::uint8_t>& rgb) {
  tjhandle h = tjInitDecompress();
  if (!h) return false;
  int subsamp = 0, colorspace = 0;
  bool ok =
      tjDecompressHeader3(h, jpeg.data(), jpeg.size(), &width, &height, &subsamp, &colorspace) == 0;
  if (ok) {
    rgb.resize(3 * static_cast<std::size_t>(width) * height);
    ok = tjDecompress2(h, jpeg.data(), jpeg.size(), rgb.data(), width, 0, height, TJPF_RGB, 0) == 0;
  }
  tjDestroy(h);
  return ok;
}

}  // namespace corniche::render
