// Closed loop in Bullet: the paper's carry scenario (Fig. 4, Section V-C) on Mistral. The box
// is taken from its pedestal with both hands, lifted, and carried over a stair step, a slope
// and a landing; the box's height and distance to the hands are measured by the simulator
// (an independent reference for "the box is held"), not taken from the controller.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "control/model/data.hpp"
#include "control/model/kinematics.hpp"
#include "control/preview/plan.hpp"
#include "control/scene/parse.hpp"
#include "tests/closed_loop/run_scene.hpp"

namespace cm = corniche::model;
namespace cs = corniche::scene;
namespace cw = corniche::wholebody;
namespace cl = corniche::closed_loop;

namespace {

using cl::mistral;

struct CarryRun {
  cl::RunResult r;
  double box_z_min_held = 1e9;  ///< lowest box height over the ground under it while held
  double hands_box_max = 0.0;   ///< largest distance of the box centre to the hands' midpoint
  double box_final_z = 0.0;     ///< box centre height at the end, m
  double final_ground_z = 0.0;  ///< ground height under the final stance, m
  double held_time = 0.0;       ///< s during which the controller reported the box held
  int picked_at_stance = -1;    ///< first stance index with the box held
  double box_turn_max = 0.0;    ///< largest turn of the box in a palm (|GraspGap::tilt.z|), rad
};

/// A palm on the box in the simulator: its rotation vector in the ideal palm frame on the box
/// face (x up the face, z the face's outward normal: the scene's grasp), and the gaps of its
/// polygon's corners to the face, m. tilt.z is the box turning in the palm about the axis
/// between the palms (the box's weight pulls its nose down, its CoM being ahead of the palms).
struct GraspGap {
  Eigen::Vector3d tilt = Eigen::Vector3d::Zero();
  double gap[4] = {0.0, 0.0, 0.0, 0.0};
};

GraspGap grasp_gap(const cm::SE3& X_palm, const Eigen::Isometry3d& X_box,
                   const cm::ContactSurface& surface, int side, double half_width) {
  Eigen::Matrix3d Rf;  // ideal palm frame in the box frame (side +1: the +y face)
  Rf.col(0) = Eigen::Vector3d::UnitZ();
  Rf.col(2) = side * Eigen::Vector3d::UnitY();
  Rf.col(1) = Rf.col(2).cross(Rf.col(0));
  const Eigen::AngleAxisd rel((X_box.linear() * Rf).transpose() * X_palm.R);
  GraspGap g;
  g.tilt = rel.angle() * rel.axis();
  for (std::size_t k = 0; k < 4 && k < surface.vertices.size(); ++k) {
    const Eigen::Vector3d v = X_palm.R * surface.vertices[k] + X_palm.p;
    g.gap[k] = side * (X_box.inverse() * v).y() - half_width;
  }
  return g;
}

CarryRun run_carry(const cs::Scene& scene, const cw::ControllerConfig& config, double max_time) {
  const auto& robot = mistral();
  corniche::sim::World world(robot, scene);
  cw::Controller c(robot.model, robot, scene, config);
  auto m = cw::MeasuredState::zeros(robot.model, robot, scene);
  cl::measure(world, robot, m);
  c.reset(m);
  CarryRun out;
  cl::RunResult& r = out.r;
  const bool debug = std::getenv("CL_DEBUG") != nullptr;
  // Fig. 5: L̇z of the whole-body model (finite difference) against the preview's a-posteriori
  // value, one row per whole-body cycle, when CORNICHE_LZ_CSV names the file.
  std::FILE* lz = nullptr;
  if (const char* f = std::getenv("CORNICHE_LZ_CSV")) {
    lz = std::fopen(f, "w");
    if (lz != nullptr) std::fprintf(lz, "t,lz_dot_wholebody,lz_dot_preview,stance,held\n");
  }
  int lh = -1, rh = -1;
  for (std::size_t i = 0; i < robot.contacts.size(); ++i) {
    if (robot.contacts[i].name == "left_hand") lh = robot.contacts[i].frame_id;
    if (robot.contacts[i].name == "right_hand") rh = robot.contacts[i].frame_id;
  }
  int lhi = -1, rhi = -1;  // contact-surface indices of the palms (world.contacts() order)
  for (std::size_t i = 0; i < robot.contacts.size(); ++i) {
    if (robot.contacts[i].name == "left_hand") lhi = static_cast<int>(i);
    if (robot.contacts[i].name == "right_hand") rhi = static_cast<int>(i);
  }
  cm::Data d(robot.model);
  while (world.time() < max_time) {
    cl::measure(world, robot, m);
    cl::control_step(world, c, m);
    const auto& s = c.snapshot();
    const Eigen::Vector3d box = world.objects()[0].pose.translation();
    if (s.holding_object >= 0 && world.steps() % 20 == 0) {
      cm::forwardKinematics(robot.model, d, world.q());
      cm::updateFramePlacements(robot.model, d);
      const Eigen::Isometry3d& Xb = world.objects()[0].pose;
      for (int side : {1, -1}) {
        const GraspGap g =
            grasp_gap(d.X_world_frame[static_cast<std::size_t>(side > 0 ? lh : rh)], Xb,
                      robot.contacts[static_cast<std::size_t>(side > 0 ? lhi : rhi)], side,
                      0.5 * scene.objects[0].size.y());
        out.box_turn_max = std::max(out.box_turn_max, std::abs(g.tilt.z()));
        if (debug && world.steps() % 100 == 0) {
          const auto& w =
              world.contacts()[static_cast<std::size_t>(side > 0 ? lhi : rhi)].object_wrench;
          std::printf(
              "   %s fn %.1f ft %.1f ratio/mu %.2f pts %d tilt %.3f %.3f %.3f gaps mm %.1f %.1f "
              "%.1f %.1f\n",
              side > 0 ? "lh" : "rh", w(2), w.head<2>().norm(),
              w(2) > 1e-6
                  ? w.head<2>().norm() / w(2) / robot.contacts[side > 0 ? lhi : rhi].friction
                  : 0.0,
              world.contacts()[static_cast<std::size_t>(side > 0 ? lhi : rhi)].points, g.tilt.x(),
              g.tilt.y(), g.tilt.z(), 1e3 * g.gap[0], 1e3 * g.gap[1], 1e3 * g.gap[2],
              1e3 * g.gap[3]);
        }
      }
    }
    if (lz != nullptr && s.plan != nullptr)
      std::fprintf(lz, "%.3f,%.6g,%.6g,%d,%d\n", world.time(), s.lz_dot_wholebody, s.lz_dot_preview,
                   s.stance_index, s.holding_object);
    if (debug && world.steps() % 100 == 0)
      std::printf(
          "t %.2f %s/%s st %d->%d com %.3f %.3f %.3f plan %.3f %.3f %.3f box %.3f %.3f "
          "%.3f held %d %s\n",
          world.time(), cw::to_string(s.status), cw::to_string(s.phase), s.stance_index,
          s.target_stance, s.com_measured.x(), s.com_measured.y(), s.com_measured.z(),
          s.com_plan.x(), s.com_plan.y(), s.com_plan.z(), box.x(), box.y(), box.z(),
          s.holding_object, s.failure.c_str());
    cl::check_fall(world, robot, s, r);
    cl::check_link_touches(world, robot, r);
    cl::account_step(world, robot, s, r);
    if (s.holding_object >= 0) {
      if (out.picked_at_stance < 0) out.picked_at_stance = s.stance_index;
      out.held_time += world.options().dt;
      if (world.steps() % 20 == 0) {
        cm::forwardKinematics(robot.model, d, world.q());
        cm::updateFramePlacements(robot.model, d);
        const Eigen::Vector3d mid = 0.5 * (d.X_world_frame[static_cast<std::size_t>(lh)].p +
                                           d.X_world_frame[static_cast<std::size_t>(rh)].p);
        out.hands_box_max = std::max(out.hands_box_max, (box - mid).norm());
        out.box_z_min_held = std::min(out.box_z_min_held, box.z() - s.com_plan.z());
      }
    }
    if (s.status == cw::Status::Completed) {
      r.completed = true;
      break;
    }
    if (s.status == cw::Status::Failed || r.fell) {
      r.failed = true;
      r.failure = r.fell ? r.fall_reason : s.failure;
      break;
    }
  }
  if (lz != nullptr) std::fclose(lz);
  r.sim_time = world.time();
  r.com_rms = cl::com_rms(r);
  r.final_stance = c.snapshot().stance_index;
  out.box_final_z = world.objects()[0].pose.translation().z();
  return out;
}

}  // namespace

// The paper's Fig. 4 in closed loop (45.8 s simulated, ~30-45 s wall). It needs the windowed
// CoM reference of the preview schedule: with one constant speed over the whole sequence the
// reference runs ahead of the slow carried side steps and Mistral falls at ~15 s.
// CL_DEBUG=1 prints the run.
TEST(ClosedLoopCarry, PicksUpTheBoxAndCarriesItOverStepAndSlope) {
  const auto s = cs::load_scene(CORNICHE_SOURCE_DIR "/assets/scenes/carry.yaml");
  cw::ControllerConfig config;
  if (const char* n = std::getenv("CL_WBC_PERIOD")) config.wbc_period_steps = std::atoi(n);
  if (const char* e = std::getenv("CL_ELIMINATE_TORQUES")) config.eliminate_torques = *e == '1';
  const CarryRun c = run_carry(s, config, 120.0);
  const auto& r = c.r;
  std::printf(
      "completed %d t %.2f s stance %d com rms %.4f max %.4f friction %ld/%ld held %.1f s "
      "box final z %.3f hands-box max %.3f box turn in the palms max %.3f rad\n",
      r.completed, r.sim_time, r.final_stance, r.com_rms, r.com_max, r.friction_violations,
      r.contact_samples, c.held_time, c.box_final_z, c.hands_box_max, c.box_turn_max);
  EXPECT_TRUE(r.completed) << r.failure;
  EXPECT_FALSE(r.fell);
  // The CoM of robot + box against the plan of robot + box (1.6 mm measured; 12.7 mm when the
  // snapshot's CoM was the robot's alone, a constant offset towards the carried box).
  EXPECT_LE(r.com_rms, 0.005);
  EXPECT_LE(r.friction_ratio(), 0.01);
  // Held to the end without slipping, measured in the simulator against the scene's geometry:
  // the palms grasp 0.045 m from the box's back face, so its centre is 0.15 - 0.045 = 0.105 m
  // from their midpoint (at most 2.5 cm more); it ends lifted by lift_height over its pedestal
  // height on the landing (0.1 m step + 1 m of 12° slope); it turns less than 0.15 rad in the
  // palms. Before the grasp was re-anchored at every transition (stance_machine.cpp) it slid
  // 0.09 m down the palms and turned 0.8 rad (1 kHz, eq. (18)), or fell out of them (200 Hz).
  EXPECT_LT(c.hands_box_max, 0.105 + 0.025);
  const double landing = 0.1 + std::sin(12.0 * M_PI / 180.0);
  EXPECT_NEAR(c.box_final_z, 0.825 + cw::ControllerConfig{}.machine.lift_height + landing, 0.03);
  EXPECT_LT(c.box_turn_max, 0.15);
}

namespace {

// Mistral facing +x on the floor, a 2 kg box on a pedestal in front of it, another box far
// away; no contact on the boxes in the stances: the pickup only happens on command.
cs::Scene pickup_scene() {
  const std::string text =
      "name: pickup\n"
      "terrain:\n"
      "  - {type: plane, name: floor, friction: 0.8}\n"
      "  - {type: box, name: pedestal, position: [0.34, 0, 0.35], size: [0.2, 0.28, 0.7], "
      "friction: 0.8}\n"
      "objects:\n"
      "  - {name: box, size: [0.3, 0.3, 0.25], mass: 2.0, friction: 0.8, position: [0.34, 0, "
      "0.825]}\n"
      "  - {name: far_box, size: [0.2, 0.2, 0.2], mass: 1.0, friction: 0.8, position: [2.0, 1.0, "
      "0.1]}\n"
      "robot:\n  description: " CORNICHE_SOURCE_DIR
      "/assets/robots/mistral.yaml\n  base: {position: [0, 0]}\n"
      "stances:\n"
      "  - contacts:\n"
      "      - {robot: left_foot, surface: floor, position: [0.02, 0.09, 0], quaternion: [1, 0, 0, "
      "0]}\n"
      "      - {robot: right_foot, surface: floor, position: [0.02, -0.09, 0], quaternion: [1, 0, "
      "0, 0]}\n";
  return cs::parse_scene(text, "pickup", CORNICHE_SOURCE_DIR "/assets/scenes");
}

}  // namespace

TEST(ClosedLoopCarry, PickupOnCommandLiftsTheBoxAndReleasePutsItBack) {
  const auto& robot = mistral();
  const cs::Scene scene = pickup_scene();
  corniche::sim::WorldOptions wo;
  if (std::getenv("CL_PLAIN") != nullptr)
    wo.shared_contact_basis = false, wo.skip_far_plane_pairs = false;
  corniche::sim::World world(robot, scene, wo);
  cw::Controller c(robot.model, robot, scene, cw::ControllerConfig{});
  auto m = cw::MeasuredState::zeros(robot.model, robot, scene);
  cl::measure(world, robot, m);
  c.reset(m);
  const double z0 = world.objects()[0].pose.translation().z();
  double z_held_max = -1.0, t_picked = -1.0, mass_held = 0.0, mass_after = 0.0;
  cl::RunResult fall;  // the fall check (base height, only planned contacts)
  bool released = false;
  const bool debug = std::getenv("CL_DEBUG") != nullptr;
  while (world.time() < 40.0) {
    cl::measure(world, robot, m);
    if (world.steps() == 300) {
      const cw::CommandReply far = c.pickup("far_box");
      EXPECT_FALSE(far.accepted);
      EXPECT_NE(far.reason.find("out of reach"), std::string::npos) << far.reason;
      EXPECT_FALSE(c.pickup("unicorn").accepted);
      EXPECT_FALSE(c.release("box").accepted);  // nothing held yet
      const std::size_t before = c.stances().size();
      const cw::CommandReply r = c.pickup("box");
      ASSERT_TRUE(r.accepted) << r.reason;
      // the sequence in force (what DDS and the viewer show) holds the added stances, the last
      // ones with both hands on the box
      ASSERT_GT(c.stances().size(), before);
      int on_box = 0;
      for (const auto& ct : c.stances().back().contacts) on_box += ct.environment_surface == "box";
      EXPECT_EQ(on_box, 2);
      EXPECT_FALSE(c.release("box").accepted);  // not held yet: the pickup is under way
    }
    const auto& cmd = cl::control_step(world, c, m);
    const auto& s = c.snapshot();
    const double z = world.objects()[0].pose.translation().z();
    if (debug && world.steps() % 100 == 0) {
      const auto& w2 = world.contacts()[2].wrench;
      const auto& w3 = world.contacts()[3].wrench;
      std::printf(
          "t %.2f %s/%s st %d->%d box %.3f %.3f %.3f held %d lh f %.1f %.1f %.1f (%d) rh f "
          "%.1f %.1f %.1f (%d) %s\n",
          world.time(), cw::to_string(s.status), cw::to_string(s.phase), s.stance_index,
          s.target_stance, world.objects()[0].pose.translation().x(),
          world.objects()[0].pose.translation().y(), z, s.holding_object, w2(0), w2(1), w2(2),
          world.contacts()[2].points, w3(0), w3(1), w3(2), world.contacts()[3].points,
          s.failure.c_str());
      {
        cm::Data dd(robot.model);
        Eigen::VectorXd qc = world.q();
        qc.tail(robot.model.nj) = cmd.q_target;
        cm::forwardKinematics(robot.model, dd, qc);
        cm::updateFramePlacements(robot.model, dd);
        const int id = robot.model.frameId("l_palm");
        const double zc = dd.X_world_frame[static_cast<std::size_t>(id)].p.z();
        cm::forwardKinematics(robot.model, dd, world.q());
        cm::updateFramePlacements(robot.model, dd);
        std::printf("   palm z measured %.3f commanded %.3f\n",
                    dd.X_world_frame[static_cast<std::size_t>(id)].p.z(), zc);
      }
      if (std::getenv("CL_BODIES") != nullptr) {
        cm::Data dd(robot.model);
        cm::forwardKinematics(robot.model, dd, world.q());
        cm::updateFramePlacements(robot.model, dd);
        for (const char* f : {"l_palm", "l_hand", "l_wrist_link", "l_forearm", "l_finger", "r_palm",
                              "r_hand", "r_forearm"}) {
          const int id = robot.model.frameId(f);
          if (id < 0) continue;
          const auto& X = dd.X_world_frame[static_cast<std::size_t>(id)];
          std::printf("   %s %.3f %.3f %.3f x %.2f %.2f %.2f y %.2f %.2f %.2f z %.2f %.2f %.2f\n",
                      f, X.p.x(), X.p.y(), X.p.z(), X.R(0, 0), X.R(1, 0), X.R(2, 0), X.R(0, 1),
                      X.R(1, 1), X.R(2, 1), X.R(0, 2), X.R(1, 2), X.R(2, 2));
        }
      }
    }
    ASSERT_NE(s.status, cw::Status::Failed) << s.failure;
    cl::check_fall(world, robot, s, fall);
    cl::check_link_touches(world, robot, fall);
    ASSERT_FALSE(fall.fell) << fall.fall_reason;
    if (s.holding_object == 0 && t_picked < 0.0) t_picked = world.time();
    // The preview's model mass (Section IV): robot + box while held, the robot alone once the
    // box is put down (against the simulator's robot mass and the scene's box mass).
    if (s.plan != nullptr && s.plan->valid) {
      const double mp = s.plan->sample(world.time()).mass;
      if (s.holding_object == 0 && !released) mass_held = mp;
      if (released && s.holding_object < 0) mass_after = mp;
    }
    if (s.holding_object == 0) z_held_max = std::max(z_held_max, z);
    if (!released && t_picked > 0.0 && s.status == cw::Status::Completed) {
      // Lifted and held: put it back.
      const cw::CommandReply r = c.release("");
      ASSERT_TRUE(r.accepted) << r.reason;
      released = true;
    }
    if (released && s.status == cw::Status::Completed) break;
  }
  const double z_end = world.objects()[0].pose.translation().z();
  std::printf("picked at %.2f s, box z: start %.3f, highest held %.3f, end %.3f (t %.2f s)\n",
              t_picked, z0, z_held_max, z_end, world.time());
  EXPECT_GT(t_picked, 0.0);
  EXPECT_TRUE(released);
  EXPECT_EQ(c.snapshot().status, cw::Status::Completed) << c.snapshot().failure;
  EXPECT_EQ(c.snapshot().holding_object, -1);
  // Lifted off the pedestal by about the lift height, then back on it (not dropped).
  EXPECT_GT(z_held_max, z0 + 0.5 * cw::ControllerConfig{}.machine.lift_height);
  EXPECT_NEAR(z_end, z0, 0.02);
  const double m_robot = world.robot_mass(), m_box = scene.objects[0].mass;
  EXPECT_NEAR(mass_held, m_robot + m_box, 1e-6);
  EXPECT_NEAR(mass_after, m_robot, 1e-6);
}
