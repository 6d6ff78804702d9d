#include "server/render/jpeg.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace corniche::render {
namespace {

TEST(Jpeg, RoundTripKeepsImageAndOrientation) {
  // Top half red, bottom half blue, stored bottom-up as GL gives it.
  Image img;
  img.width = 64;
  img.height = 48;
  img.rgba.resize(4 * 64 * 48);
  for (int y = 0; y < 48; ++y)  // y counted from the top
    for (int x = 0; x < 64; ++x) {
      std::uint8_t* p = const_cast<std::uint8_t*>(img.at(x, y));
      p[0] = y < 24 ? 220 : 20;
      p[1] = 30;
      p[2] = y < 24 ? 20 : 220;
      p[3] = 255;
    }
  JpegEncoder enc;
  std::vector<std::uint8_t> jpeg;
  enc.encode(img, 90, jpeg);
  ASSERT_GT(jpeg.size(), 100u);
  EXPECT_EQ(jpeg[0], 0xFF);
  EXPECT_EQ(jpeg[1], 0xD8);  // SOI marker
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgb;
  ASSERT_TRUE(decode_jpeg(jpeg, w, h, rgb));
  ASSERT_EQ(w, 64);
  ASSERT_EQ(h, 48);
  const std::uint8_t* top = &rgb[3 * (5 * 64 + 10)];
  const std::uint8_t* bottom = &rgb[3 * (40 * 64 + 10)];
  EXPECT_NEAR(top[0], 220, 12);
  EXPECT_NEAR(top[2], 20, 12);
  EXPECT_NEAR(bottom[0], 20, 12);
  EXPECT_NEAR(bottom[2], 220, 12);
}

TEST(Jpeg, MalformedStreamIsRejected) {
  std::vector<std::uint8_t> junk(100, 0x42);
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgb;
  EXPECT_FALSE(decode_jpeg(junk, w, h, rgb));
}

}  // namespace
}  // namespace corniche::render
