// The render stream's options from the command line and the environment: valid values taken,
// each bad one rejected naming its flag or variable, flags applied over the variables.
#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>

#include "server/http/render_stream.hpp"

namespace corniche::http {
namespace {

// The message of the invalid_argument `f` throws ("" if it does not).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RenderOptions, ValidValuesAreTaken) {
  RenderStreamOptions o;
  o.set_backend("egl", "--render-backend");
  o.set_size("320x240", "--render-size");
  o.set_fps("15", "--render-fps");
  o.set_jpeg_quality("95", "--jpeg-quality");
  EXPECT_EQ(o.render.backend, render::Backend::Egl);
  EXPECT_EQ(o.render.width, 320);
  EXPECT_EQ(o.render.height, 240);
  EXPECT_EQ(o.render.fps, 15.0);
  EXPECT_EQ(o.render.jpeg_quality, 95);
  o.set_backend("osmesa", "--render-backend");
  EXPECT_EQ(o.render.backend, render::Backend::OSMesa);
}

TEST(RenderOptions, EachBadValueIsRejectedNamingItsSource) {
  RenderStreamOptions o;
  const RenderStreamOptions defaults;
  struct Case {
    std::string message, expected;
  };
  const Case cases[] = {
      {error_of([&] { o.set_backend("vulkan", "--render-backend"); }),
       "--render-backend=vulkan: expected osmesa or egl"},
      {error_of([&] { o.set_size("640", "--render-size"); }), "--render-size=640: expected WxH"},
      {error_of([&] { o.set_size("8x8", "--render-size"); }), "--render-size=8x8: expected WxH"},
      {error_of([&] { o.set_size("640x480px", "--render-size"); }), "--render-size=640x480px"},
      {error_of([&] { o.set_size("5000x480", "--render-size"); }), "within [16, 4096]"},
      {error_of([&] { o.set_fps("0", "--render-fps"); }), "--render-fps=0: expected an integer"},
      {error_of([&] { o.set_fps("30.5", "--render-fps"); }), "in [1, 120]"},
      {error_of([&] { o.set_fps("", "--render-fps"); }), "--render-fps=: expected"},
      {error_of([&] { o.set_jpeg_quality("101", "--jpeg-quality"); }),
       "--jpeg-quality=101: expected an integer in [1, 100]"},
      {error_of([&] { o.set_jpeg_quality("high", "CORNICHE_JPEG_QUALITY"); }),
       "CORNICHE_JPEG_QUALITY=high"},
  };
  for (const Case& c : cases) EXPECT_NE(c.message.find(c.expected), std::string::npos) << c.message;
  // a rejected value changes nothing
  EXPECT_EQ(o.render.backend, defaults.render.backend);
  EXPECT_EQ(o.render.width, defaults.render.width);
  EXPECT_EQ(o.render.height, defaults.render.height);
  EXPECT_EQ(o.render.fps, defaults.render.fps);
  EXPECT_EQ(o.render.jpeg_quality, defaults.render.jpeg_quality);
}

TEST(RenderOptions, VariablesAreReadAndFlagsWin) {
  ::setenv("CORNICHE_RENDER_SIZE", "800x600", 1);
  ::setenv("CORNICHE_JPEG_QUALITY", "60", 1);
  RenderStreamOptions o = RenderStreamOptions::from_env();
  EXPECT_EQ(o.render.width, 800);
  EXPECT_EQ(o.render.jpeg_quality, 60);
  o.set_jpeg_quality("90", "--jpeg-quality");  // as corniche-server applies a flag
  EXPECT_EQ(o.render.jpeg_quality, 90);
  EXPECT_EQ(o.render.height, 600);
  ::setenv("CORNICHE_RENDER_FPS", "fast", 1);
  const std::string e = error_of([] { RenderStreamOptions::from_env(); });
  EXPECT_NE(e.find("CORNICHE_RENDER_FPS=fast"), std::string::npos) << e;
  ::unsetenv("CORNICHE_RENDER_SIZE");
  ::unsetenv("CORNICHE_JPEG_QUALITY");
  ::unsetenv("CORNICHE_RENDER_FPS");
}

}  // namespace
}  // namespace corniche::http
