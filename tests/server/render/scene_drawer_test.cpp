// Our robot Mistral drawn through the scene adapter on both backends: every visual's centre
// (computed by forward kinematics, independently of the renderer) lands on robot pixels, and
// everything outside the projected bounds of the robot is background.
#include "server/render/scene_drawer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/model/data.hpp"
#include "control/model/kinematics.hpp"
#include "server/render/jpeg.hpp"
#include "server/render/renderer.hpp"

#include <cstdlib>
#include <fstream>

namespace corniche::render {
namespace {

constexpr int kW = 320, kH = 240;

struct Posed {
  std::shared_ptr<const model::RobotDescription> robot;
  core::Snapshot snapshot;
  std::vector<Eigen::Vector3f> centres;  // world centre of every primitive visual
  std::vector<float> radii;              // bounding radius of each
};

Posed mistral_half_sitting() {
  Posed p;
  p.robot = std::make_shared<const model::RobotDescription>(
      model::loadRobotDescription(model::defaultRobotPath(CORNICHE_SOURCE_DIR)));
  const model::Model& m = p.robot->model;
  model::Data data(m);
  model::forwardKinematics(m, data, p.robot->q_half_sitting);
  auto layout = std::make_shared<core::RobotLayout>();
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    layout->link_names.push_back(m.bodies[i].name);
    scene::Pose pose;
    pose.position = data.X_world_body[i].p;
    pose.orientation = Eigen::Quaterniond(data.X_world_body[i].R);
    p.snapshot.link_poses.push_back(pose);
    for (const model::Geometry& g : m.bodies[i].visuals) {
      const model::SE3 X = data.X_world_body[i] * g.X_body_geometry;
      p.centres.push_back(X.p.cast<float>());
      const double r = g.type == model::Geometry::Type::Box ? 0.5 * g.size.norm()
                       : g.type == model::Geometry::Type::Cylinder
                           ? std::hypot(g.radius, 0.5 * g.length)
                           : g.radius;
      p.radii.push_back(static_cast<float>(r));
    }
  }
  p.snapshot.layout = layout;
  p.snapshot.com = data.X_world_body[0].p;  // drawn as a small sphere inside the pelvis
  return p;
}

class SceneDrawerTest : public ::testing::TestWithParam<Backend> {};

TEST_P(SceneDrawerTest, MistralPixelsAppearWhereTheCameraProjectsIt) {
  const Posed p = mistral_half_sitting();
  ASSERT_FALSE(p.centres.empty());
  SceneDrawer drawer(p.robot);
  DrawList list;
  drawer.fill(p.snapshot, list);
  ASSERT_GE(list.shapes.size(), p.centres.size());

  Camera cam;
  cam.target = p.snapshot.link_poses[0].position.cast<float>();
  cam.target.z() -= 0.2f;
  cam.distance = 3.0f;
  auto renderer = make_renderer(GetParam(), kW, kH);
  const Image& img = renderer->render(list, cam);
  if (const char* dump = std::getenv("CORNICHE_RENDER_DUMP")) {  // for a look by eye
    std::vector<std::uint8_t> jpeg;
    JpegEncoder().encode(img, 90, jpeg);
    std::ofstream(std::string(dump) + "_" + std::string(backend_name(GetParam())) + ".jpg",
                  std::ios::binary)
        .write(reinterpret_cast<const char*>(jpeg.data()), jpeg.size());
  }
  const Color bg = list.background;
  auto background = [&](int x, int y) {
    const std::uint8_t* q = img.at(x, y);
    return std::abs(q[0] - int(bg.r * 255 + 0.5f)) <= 2 &&
           std::abs(q[1] - int(bg.g * 255 + 0.5f)) <= 2 &&
           std::abs(q[2] - int(bg.b * 255 + 0.5f)) <= 2;
  };

  // Every visual's centre is covered by the robot (itself or a part in front of it).
  Eigen::Vector2f lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
  const float f = 0.5f * kH / std::tan(0.5f * cam.fovy);
  for (std::size_t i = 0; i < p.centres.size(); ++i) {
    const auto px = cam.project(p.centres[i], kW, kH);
    ASSERT_TRUE(px);
    const int x = int(px->x()), y = int(px->y());
    ASSERT_TRUE(x >= 0 && x < kW && y >= 0 && y < kH);
    EXPECT_FALSE(background(x, y)) << "visual " << i << " at pixel " << x << "," << y;
    // Projected bounding circle of this visual, grown by 2 pixels.
    const float depth = (p.centres[i] - cam.eye()).norm();
    const float r = f * p.radii[i] / std::max(0.1f, depth - p.radii[i]) + 2.0f;
    lo = lo.cwiseMin(*px - Eigen::Vector2f(r, r));
    hi = hi.cwiseMax(*px + Eigen::Vector2f(r, r));
  }
  // Outside the robot's projected bounds, only background.
  int outside = 0, robot_pixels = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool in = x >= lo.x() && x <= hi.x() && y >= lo.y() && y <= hi.y();
      if (!background(x, y)) (in ? robot_pixels : outside)++;
    }
  EXPECT_EQ(outside, 0);
  EXPECT_GT(robot_pixels, 1000);
}

INSTANTIATE_TEST_SUITE_P(Backends, SceneDrawerTest,
                         ::testing::Values(Backend::OSMesa, Backend::Egl),
                         [](const auto& info) { return std::string(backend_name(info.param)); });

}  // namespace
}  // namespace corniche::render
