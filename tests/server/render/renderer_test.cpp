// Both backends draw what the camera model says they should: pixels are checked against an
// independent ray cast / projection computed on the CPU, not against a stored image.
#include "server/render/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "server/render/mesh_data.hpp"

namespace corniche::render {
namespace {

constexpr int kW = 320, kH = 240;

bool near_color(const std::uint8_t* p, int r, int g, int b, int tol) {
  return std::abs(p[0] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - b) <= tol;
}

bool is_background(const Image& img, int x, int y, const Color& bg) {
  return near_color(img.at(x, y), int(bg.r * 255 + 0.5f), int(bg.g * 255 + 0.5f),
                    int(bg.b * 255 + 0.5f), 2);
}

// Ray through the centre of pixel (x, y) from the camera eye, in world coordinates.
Eigen::Vector3f pixel_ray(const Camera& c, int x, int y) {
  const Eigen::Matrix4f inv = (c.projection(float(kW) / kH) * c.view()).inverse();
  const float ndc_x = 2.0f * (x + 0.5f) / kW - 1.0f, ndc_y = 1.0f - 2.0f * (y + 0.5f) / kH;
  const Eigen::Vector4f far = inv * Eigen::Vector4f(ndc_x, ndc_y, 1.0f, 1.0f);
  return (far.head<3>() / far.w() - c.eye()).normalized();
}

class RendererTest : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override { renderer_ = make_renderer(GetParam(), kW, kH); }
  std::unique_ptr<Renderer> renderer_;
};

TEST_P(RendererTest, SphereCoversExactlyTheRaysThatHitIt) {
  DrawList list;
  Shape s;
  s.kind = ShapeKind::Sphere;
  s.size = Eigen::Vector3f::Constant(0.4f);
  s.X_world_shape.translation() = Eigen::Vector3f(0.2f, -0.1f, 0.9f);
  s.color = {0.9f, 0.1f, 0.1f, 1.0f};
  list.shapes.push_back(s);
  Camera cam;
  const Image& img = renderer_->render(list, cam);
  ASSERT_EQ(img.width, kW);
  ASSERT_EQ(img.height, kH);

  int hits = 0, mismatches = 0;
  const Eigen::Vector3f c = s.X_world_shape.translation(), e = cam.eye();
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      // Distance from the sphere centre to the ray; a margin of one pixel's angle is ambiguous.
      const Eigen::Vector3f d = pixel_ray(cam, x, y);
      const float miss = ((c - e) - (c - e).dot(d) * d).norm() - 0.4f;
      const float pixel_size = 2.0f * (c - e).norm() * std::tan(0.5f * cam.fovy) / kH;
      if (std::abs(miss) < 1.5f * pixel_size) continue;
      const std::uint8_t* p = img.at(x, y);
      const bool red = p[0] > 60 && p[0] > 3 * p[1] && p[0] > 3 * p[2];
      if (miss < 0) {
        ++hits;
        mismatches += !red;
      } else {
        mismatches += !is_background(img, x, y, list.background);
      }
    }
  EXPECT_GT(hits, 1000);
  EXPECT_EQ(mismatches, 0);
}

TEST_P(RendererTest, RobotOfPrimitivesAppearsWhereProjected) {
  // A stick figure: box torso, capsule legs, sphere head, cylinder arm; each its own colour.
  DrawList list;
  auto add = [&](ShapeKind k, Eigen::Vector3f size, Eigen::Vector3f at, Color col) {
    Shape s;
    s.kind = k;
    s.size = size;
    s.X_world_shape.translation() = at;
    s.color = col;
    list.shapes.push_back(s);
  };
  add(ShapeKind::Box, {0.25f, 0.35f, 0.4f}, {0, 0, 1.0f}, {0.1f, 0.8f, 0.1f, 1});
  add(ShapeKind::Sphere, {0.12f, 0.12f, 0.12f}, {0, 0, 1.35f}, {0.1f, 0.1f, 0.9f, 1});
  add(ShapeKind::Capsule, {0.06f, 0.06f, 0.6f}, {0, 0.1f, 0.45f}, {0.9f, 0.1f, 0.1f, 1});
  add(ShapeKind::Cylinder, {0.04f, 0.04f, 0.5f}, {0, -0.3f, 1.0f}, {0.9f, 0.8f, 0.1f, 1});
  Camera cam;
  cam.target = {0, 0, 0.9f};
  const Image& img = renderer_->render(list, cam);

  auto pixel_at = [&](Eigen::Vector3f p) {
    const auto px = cam.project(p, kW, kH);
    EXPECT_TRUE(px);
    return img.at(int(px->x()), int(px->y()));
  };
  auto dominant = [](const std::uint8_t* p, int channel) {
    return p[channel] > 50 && p[channel] > 2 * p[(channel + 1) % 3] &&
           p[channel] > 2 * p[(channel + 2) % 3];
  };
  EXPECT_TRUE(dominant(pixel_at({0, 0, 1.0f}), 1)) << "torso";
  EXPECT_TRUE(dominant(pixel_at({0, 0, 1.35f}), 2)) << "head";
  EXPECT_TRUE(dominant(pixel_at({0, 0.1f, 0.45f}), 0)) << "leg";
  const std::uint8_t* arm = pixel_at({0, -0.3f, 1.0f});
  EXPECT_TRUE(arm[0] > 80 && arm[1] > 60 && arm[2] < arm[0] / 2) << "arm";
  // Far from the figure: background in all four corners.
  for (auto [x, y] : {std::pair{2, 2}, {kW - 3, 2}, {2, kH - 3}, {kW - 3, kH - 3}})
    EXPECT_TRUE(is_background(img, x, y, list.background)) << x << "," << y;
}

TEST_P(RendererTest, ArrowLineAndFootprintLandWhereProjected) {
  DrawList list;
  Shape ground;
  ground.kind = ShapeKind::Box;
  ground.size = {4, 4, 0.1f};
  ground.X_world_shape.translation() = Eigen::Vector3f(0, 0, -0.05f);
  ground.color = {0.5f, 0.5f, 0.5f, 1};
  list.shapes.push_back(ground);
  Footprint f;
  f.X_world_footprint.translation() = Eigen::Vector3f(0.5f, 0.5f, 0.0f);
  f.size = {0.3f, 0.2f};
  f.color = {0.0f, 0.0f, 1.0f, 0.8f};
  list.footprints.push_back(f);
  Arrow a;
  a.origin = {-0.5f, -0.5f, 0.0f};
  a.vector = {0, 0, 0.8f};
  a.radius = 0.03f;
  a.color = {1.0f, 0.0f, 0.0f, 1};
  list.arrows.push_back(a);
  LineStrip l;
  l.points = {{-1.0f, 0.8f, 0.8f}, {1.0f, 0.8f, 0.8f}};
  l.color = {0.0f, 1.0f, 0.0f, 1};
  l.width = 3.0f;
  list.lines.push_back(l);
  Camera cam;
  cam.target = {0, 0, 0.3f};
  cam.azimuth = 0.3f;
  cam.elevation = 0.6f;
  const Image& img = renderer_->render(list, cam);

  auto px = [&](Eigen::Vector3f p) {
    auto q = cam.project(p, kW, kH);
    EXPECT_TRUE(q);
    return Eigen::Vector2i(int(q->x()), int(q->y()));
  };
  const Eigen::Vector2i fp = px({0.5f, 0.5f, 0.0f});
  const std::uint8_t* pf = img.at(fp.x(), fp.y());
  EXPECT_GT(pf[2], pf[0] + 60) << "footprint is blue over grey";
  const Eigen::Vector2i ap = px({-0.5f, -0.5f, 0.3f});
  const std::uint8_t* pa = img.at(ap.x(), ap.y());
  EXPECT_GT(pa[0], 2 * pa[1]) << "arrow shaft is red";
  const Eigen::Vector2i lp = px({0.0f, 0.8f, 0.8f});
  bool green = false;
  for (int dy = -2; dy <= 2; ++dy) {
    const std::uint8_t* p = img.at(lp.x(), lp.y() + dy);
    green |= p[1] > 200 && p[0] < 60 && p[2] < 60;
  }
  EXPECT_TRUE(green) << "line strip is drawn flat green";
}

TEST_P(RendererTest, MeshIsUploadedOnceAndDrawnInsideItsProjectedBounds) {
  auto mesh = std::make_shared<MeshData>();
  const std::filesystem::path jvrc = CORNICHE_SHARED_DIR "/robots/jvrc1/meshes/PELVIS_S.dae";
  if (std::filesystem::exists(jvrc)) {
    *mesh = load_mesh(jvrc);
  } else {  // a tetrahedron
    mesh->positions = {{0, 0, 0}, {0.3f, 0, 0}, {0, 0.3f, 0}, {0, 0, 0.3f}};
    mesh->normals = {{-1, -1, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    mesh->indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  }
  DrawList list;
  Shape s;
  s.kind = ShapeKind::Mesh;
  s.mesh = mesh;
  s.size = Eigen::Vector3f::Constant(1.5f);
  s.X_world_shape.translation() = Eigen::Vector3f(0, 0, 0.9f);
  s.color = {0.8f, 0.3f, 0.1f, 1};
  list.shapes.push_back(s);
  Camera cam;
  cam.distance = 1.5f;
  const Image& img = renderer_->render(list, cam);
  renderer_->render(list, cam);
  EXPECT_EQ(renderer_->uploaded_meshes(), 1u);

  // Bounding rectangle of the projected vertices, grown by a pixel.
  Eigen::Vector2f lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
  for (const auto& p : mesh->positions) {
    const auto q = cam.project(s.X_world_shape * (1.5f * p), kW, kH);
    ASSERT_TRUE(q);
    lo = lo.cwiseMin(*q);
    hi = hi.cwiseMax(*q);
  }
  int inside = 0, outside = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      if (is_background(img, x, y, list.background)) continue;
      const bool in = x >= lo.x() - 1 && x <= hi.x() + 1 && y >= lo.y() - 1 && y <= hi.y() + 1;
      (in ? inside : outside)++;
    }
  EXPECT_GT(inside, 500);
  EXPECT_EQ(outside, 0);
}

TEST_P(RendererTest, ResizeChangesTheImageAndRejectsBadSizes) {
  renderer_->resize(64, 32);
  const Image& img = renderer_->render(DrawList{}, Camera{});
  EXPECT_EQ(img.width, 64);
  EXPECT_EQ(img.height, 32);
  EXPECT_THROW(renderer_->resize(0, 32), RenderError);
  EXPECT_NE(renderer_->gl_info().find(std::string(backend_name(GetParam()))), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Backends, RendererTest, ::testing::Values(Backend::OSMesa, Backend::Egl),
                         [](const auto& info) { return std::string(backend_name(info.param)); });

TEST(Backend, NamesRoundTrip) {
  EXPECT_EQ(parse_backend("osmesa"), Backend::OSMesa);
  EXPECT_EQ(parse_backend("egl"), Backend::Egl);
  EXPECT_FALSE(parse_backend("vulkan"));
}

}  // namespace
}  // namespace corniche::render
