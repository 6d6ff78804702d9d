// A small deterministic plant for loop tests: joints as unit masses under the PD law
// (semi-implicit Euler), a fixed base, two soles on a floor plane, and one box object. The
// scene is built in code so the tests need neither Bullet nor the scene files.
#pragma once

#include <memory>

#include "server/core/hold_brain.hpp"
#include "server/core/world.hpp"

namespace corniche::core::testing {

inline scene::Contact sole(const std::string& side, double x, double y) {
  scene::Contact k;
  k.robot_surface = side;
  k.environment_surface = "floor";
  k.pose.position = Eigen::Vector3d(x, y, 0.0);
  return k;
}

/// Floor plane, a table box (top at z = 0.7) and a box object on it; a 5-stance walk.
inline std::shared_ptr<scene::Scene> make_scene() {
  auto s = std::make_shared<scene::Scene>();
  s->name = "fake";
  scene::Terrain floor;
  floor.name = "floor";
  floor.kind = scene::TerrainKind::Plane;
  s->terrain.push_back(floor);
  scene::Terrain table;
  table.name = "table";
  table.kind = scene::TerrainKind::Box;
  table.pose.position = Eigen::Vector3d(0.6, 0.0, 0.35);
  table.size = Eigen::Vector3d(0.4, 0.8, 0.7);
  s->terrain.push_back(table);
  scene::Object box;
  box.name = "box";
  box.size = Eigen::Vector3d(0.2, 0.2, 0.2);
  box.pose.position = Eigen::Vector3d(0.6, 0.0, 0.8);
  s->objects.push_back(box);
  scene::Object far_box = box;
  far_box.name = "far_box";
  far_box.pose.position = Eigen::Vector3d(5.0, 0.0, 0.1);
  s->objects.push_back(far_box);
  for (int i = 0; i < 5; ++i) {
    scene::Stance st;
    st.label = "s" + std::to_string(i);
    st.contacts.push_back(sole("left_sole", 0.1 * i, 0.1));
    st.contacts.push_back(sole("right_sole", 0.1 * i, -0.1));
    s->stances.push_back(st);
  }
  return s;
}

/// The left sole's measured load: force (world) applied at a world offset from the sole frame's
/// origin, the frame yawed by `yaw` about world z. Both soles' polygons are 0.2 m x 0.1 m.
struct FakeSoleLoad {
  Eigen::Vector3d force = Eigen::Vector3d(0.0, 0.0, 300.0);
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

class FakePlant final : public Plant {
 public:
  /// From sim time `touch_at` on (< 0: never), link l1 is pressed by the floor with
  /// `touch_force` N (an unplanned contact, for the fall check).
  explicit FakePlant(const scene::Scene& s, double touch_at = -1.0, double touch_force = 0.0,
                     FakeSoleLoad left = {})
      : scene_(s), touch_at_(touch_at), touch_force_(touch_force), left_(left) {
    layout_.joint_names = {"j0", "j1", "j2"};
    layout_.link_names = {"base", "l0", "l1", "l2"};
    for (const auto& o : s.objects) layout_.object_names.push_back(o.name);
    layout_.surface_names = {"left_sole", "right_sole", "left_palm"};
    const std::vector<Eigen::Vector2d> sole{{0.1, 0.05}, {-0.1, 0.05}, {-0.1, -0.05}, {0.1, -0.05}};
    layout_.surface_polygons = {sole, sole, {}};
    layout_.surface_friction = {0.7, 0.7, 0.7};  // the floor's 1.0 combines to 0.7
    reset();
  }
  const RobotLayout& layout() const override { return layout_; }
  double dt() const override { return 1e-3; }
  void reset() override {
    q_ = Eigen::Vector3d(0.3, -0.2, 0.1);
    v_ = Eigen::Vector3d::Zero();
    tau_ = Eigen::Vector3d::Zero();
    target_ =
        JointTargets{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    t_ = 0.0;
  }
  void command(const JointTargets& t) override { target_ = t; }
  void step() override {
    // a slow oscillation of the targets' reference keeps the state changing under a hold
    tau_ = 40.0 * (target_.q - q_) + 2.0 * (target_.v - v_) + target_.tau;
    tau_[0] += std::sin(7.0 * t_);
    v_ += dt() * tau_;
    q_ += dt() * v_;
    t_ += dt();
  }
  void measure(PlantState& out) const override {
    out.base.position = Eigen::Vector3d(0.0, 0.0, 0.8);
    out.base_twist.setZero();
    out.q = q_;
    out.dq = v_;
    out.tau = tau_;
    out.link_poses.assign(4, out.base);
    out.object_poses.clear();
    for (const auto& o : scene_.objects) out.object_poses.push_back(o.pose);
    out.object_twists.assign(scene_.objects.size(), Eigen::Matrix<double, 6, 1>::Zero());
    out.contacts.resize(2);
    scene::Pose left_pose;
    left_pose.orientation = Eigen::AngleAxisd(left_.yaw, Eigen::Vector3d::UnitZ());
    out.contacts[0] = ContactWrench{"left_sole", "floor", left_.force,
                                    left_.offset.cross(left_.force), left_pose};
    out.contacts[1] = ContactWrench{"right_sole", "floor", Eigen::Vector3d(0, 0, 300),
                                    Eigen::Vector3d::Zero(), scene::Pose{}};
    out.com = Eigen::Vector3d(0.0, 0.0, 0.75);
    out.link_touches.clear();
    if (touch_at_ >= 0.0 && t_ >= touch_at_)
      out.link_touches.push_back({"l1", "floor", touch_force_});
  }

 private:
  const scene::Scene& scene_;
  RobotLayout layout_;
  Eigen::Vector3d q_, v_, tau_;
  JointTargets target_;
  double t_ = 0.0;
  double touch_at_, touch_force_;
  FakeSoleLoad left_;
};

/// A factory of fake worlds; any scene name loads the fake scene, except "missing".
inline WorldFactory fake_factory(double touch_at = -1.0, double touch_force = 0.0,
                                 FakeSoleLoad left = {}) {
  return [touch_at, touch_force, left](const std::filesystem::path& file) {
    if (file == "missing") throw std::runtime_error("missing: no such scene file");
    World w;
    auto s = make_scene();
    s->name = file.string();
    w.scene = s;
    w.plant = std::make_unique<FakePlant>(*s, touch_at, touch_force, left);
    w.brain = std::make_unique<HoldBrain>(w.scene, w.plant->layout().surface_names);
    return w;
  };
}

}  // namespace corniche::core::testing
