// Closed loop in Bullet: the paper's corniche scenario (Fig. 3, Section V-B) on Mistral. The
// robot walks up, puts its left hand on the plank, crosses the 0.15 m ridge with the feet in
// line, and walks off the other end. Besides the controller's own status, the simulator is the
// independent reference: the left palm's measured contact with the plank carries load while
// both feet stand on the ridge, the base stays up, and the final sole positions are those of
// the scene's last stance.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "control/model/data.hpp"
#include "control/model/kinematics.hpp"
#include "control/scene/parse.hpp"
#include "tests/closed_loop/run_scene.hpp"

namespace cm = corniche::model;
namespace cs = corniche::scene;
namespace cw = corniche::wholebody;
namespace cl = corniche::closed_loop;

namespace {

struct CornicheRun {
  cl::RunResult r;
  double hand_load_on_ridge_s = 0.0;  ///< s with the palm loaded (> 20 N) and no foot off the ridge
  double hand_max_force = 0.0;        ///< N, largest measured normal force at the palm
  Eigen::Vector3d final_left = Eigen::Vector3d::Zero(), final_right = Eigen::Vector3d::Zero();
};

CornicheRun run_corniche(const cm::RobotDescription& robot, const cs::Scene& scene,
                         double max_time) {
  corniche::sim::World world(robot, scene);
  cw::Controller c(robot.model, robot, scene, {});
  auto m = cw::MeasuredState::zeros(robot.model, robot, scene);
  cl::measure(world, robot, m);
  c.reset(m);
  CornicheRun out;
  cl::RunResult& r = out.r;
  const bool debug = std::getenv("CL_DEBUG") != nullptr;
  int lf = -1, rf = -1, lh = -1;
  for (std::size_t i = 0; i < robot.contacts.size(); ++i) {
    if (robot.contacts[i].name == "left_foot") lf = static_cast<int>(i);
    if (robot.contacts[i].name == "right_foot") rf = static_cast<int>(i);
    if (robot.contacts[i].name == "left_hand") lh = static_cast<int>(i);
  }
  const cs::Terrain* ridge = nullptr;
  for (const auto& t : scene.terrain)
    if (t.name == "ridge") ridge = &t;
  cm::Data d(robot.model);
  const char* from_env = std::getenv("CL_DEBUG_FROM");
  const double debug_from = from_env != nullptr ? std::atof(from_env) : 1e9;
  if (from_env != nullptr && c.snapshot().sequence != nullptr)
    for (std::size_t i = 0; i < c.snapshot().sequence->stances.size(); ++i)
      std::printf("stance %zu t %.3f com %.3f %.3f %.3f\n", i, c.snapshot().sequence->times[i],
                  c.snapshot().sequence->stances[i].com.x(),
                  c.snapshot().sequence->stances[i].com.y(),
                  c.snapshot().sequence->stances[i].com.z());
  while (world.time() < max_time) {
    cl::measure(world, robot, m);
    cl::control_step(world, c, m);
    const auto& s = c.snapshot();
    if (debug && world.steps() % 100 == 0) {
      cm::forwardKinematics(robot.model, d, world.q());
      cm::updateFramePlacements(robot.model, d);
      const Eigen::Vector3d palm =
          d.X_world_frame[static_cast<std::size_t>(
                              robot.contacts[static_cast<std::size_t>(lh)].frame_id)]
              .p;
      std::printf(
          "t %.2f %s/%s st %d->%d com %.3f %.3f %.3f plan %.3f %.3f %.3f base z %.3f palm %.3f "
          "%.3f "
          "%.3f %s\n",
          world.time(), cw::to_string(s.status), cw::to_string(s.phase), s.stance_index,
          s.target_stance, s.com_measured.x(), s.com_measured.y(), s.com_measured.z(),
          s.com_plan.x(), s.com_plan.y(), s.com_plan.z(), world.q()(2), palm.x(), palm.y(),
          palm.z(), s.failure.c_str());
      if (std::getenv("CL_DEBUG_LINKS") != nullptr) {
        // The left arm's links and both soles (a forearm on the plank, a sole sliding).
        for (std::size_t f = 0; f < robot.model.frames.size(); ++f) {
          const std::string& fn = robot.model.frames[f].name;
          const bool arm = fn.rfind("l_", 0) == 0 && fn.find("hip") == std::string::npos &&
                           fn.find("thigh") == std::string::npos &&
                           fn.find("shin") == std::string::npos &&
                           fn.find("knee") == std::string::npos &&
                           fn.find("ankle") == std::string::npos && fn != "l_foot";
          if (!arm && fn != "l_sole" && fn != "r_sole") continue;
          const Eigen::Vector3d p = d.X_world_frame[f].p;
          std::printf("   %s %.3f %.3f %.3f\n", fn.c_str(), p.x(), p.y(), p.z());
        }
      }
    }
    if (world.time() >= debug_from && world.steps() % 10 == 0) {
      cm::forwardKinematics(robot.model, d, world.q());
      cm::updateFramePlacements(robot.model, d);
      std::printf("T %.3f %s st %d->%d com %.3f %.3f plan %.3f %.3f", world.time(),
                  cw::to_string(s.phase), s.stance_index, s.target_stance, s.com_measured.x(),
                  s.com_measured.y(), s.com_plan.x(), s.com_plan.y());
      for (int f : {lf, rf, lh}) {
        const auto& k = world.contacts()[static_cast<std::size_t>(f)];
        const Eigen::Vector3d p =
            d.X_world_frame[static_cast<std::size_t>(robot.contacts[f].frame_id)].p;
        std::printf(" | %s %d p %.3f %.3f %.3f f %.0f %.0f %.0f cop %.3f %.3f",
                    robot.contacts[f].name.c_str(), k.in_contact, p.x(), p.y(), p.z(), k.wrench(0),
                    k.wrench(1), k.wrench(2), k.cop.x(), k.cop.y());
      }
      std::printf("\n");
    }
    cl::check_fall(world, robot, s, r);
    cl::check_link_touches(world, robot, r);
    cl::account_step(world, robot, s, r);
    const auto& contacts = world.contacts();
    // The palm on the plank while the soles in contact are all over the ridge (by FK of the
    // simulated configuration, against the ridge box's extent).
    const auto& hand = contacts[static_cast<std::size_t>(lh)];
    out.hand_max_force = std::max(out.hand_max_force, hand.in_contact ? hand.wrench(2) : 0.0);
    if (ridge != nullptr && hand.in_contact && hand.wrench(2) > 20.0 && world.steps() % 10 == 0) {
      cm::forwardKinematics(robot.model, d, world.q());
      cm::updateFramePlacements(robot.model, d);
      bool on_ridge = true;
      int feet_down = 0;
      for (int f : {lf, rf}) {
        if (!contacts[static_cast<std::size_t>(f)].in_contact) continue;
        ++feet_down;
        const Eigen::Vector3d p =
            d.X_world_frame[static_cast<std::size_t>(robot.contacts[f].frame_id)].p;
        const Eigen::Vector3d lo = ridge->pose.position - 0.5 * ridge->size;
        const Eigen::Vector3d hi = ridge->pose.position + 0.5 * ridge->size;
        on_ridge = on_ridge && p.x() > lo.x() && p.x() < hi.x() && p.y() > lo.y() && p.y() < hi.y();
      }
      if (on_ridge && feet_down > 0) out.hand_load_on_ridge_s += 10 * world.options().dt;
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
  r.sim_time = world.time();
  r.com_rms = cl::com_rms(r);
  r.final_stance = c.snapshot().stance_index;
  cm::forwardKinematics(robot.model, d, world.q());
  cm::updateFramePlacements(robot.model, d);
  out.final_left = d.X_world_frame[static_cast<std::size_t>(robot.contacts[lf].frame_id)].p;
  out.final_right = d.X_world_frame[static_cast<std::size_t>(robot.contacts[rf].frame_id)].p;
  return out;
}

}  // namespace

// The soles used to end 5-6 cm from the last stance: after "hand off the plank" the released
// palm had no task but the posture, which pulled it down into the plank (measured 100-170 N
// normal, up to 150 N tangential on the palm while the QP planned no hand force), and both soles
// slid under that unplanned load. A released contact that is not made again now withdraws along
// its normal (StanceMachine, kRetreatHeight). CL_DEBUG=1 prints the palm every
// 0.1 s (CL_DEBUG_LINKS=1 also the arm links and soles); CL_DEBUG_FROM=T prints the stance times
// and, from T s on, every 10 ms the soles' and the palm's positions and measured wrenches.
TEST(ClosedLoopCorniche, MistralCrossesTheRidgeWithTheHandOnThePlank) {
  const auto robot = cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  const char* file = std::getenv("CORNICHE_SCENE");  // a variant (e.g. for JVRC-1) if set
  const auto scene =
      cs::load_scene(file != nullptr ? file : CORNICHE_SOURCE_DIR "/assets/scenes/corniche.yaml");
  const CornicheRun run = run_corniche(robot, scene, 400.0);
  const cl::RunResult& r = run.r;
  std::printf(
      "corniche: completed %d t %.2f s, com rms %.4f max %.4f, friction %.4f (%ld), "
      "hand on plank with feet on the ridge %.1f s (max %.0f N)\n",
      r.completed, r.sim_time, r.com_rms, r.com_max, r.friction_ratio(), r.contact_samples,
      run.hand_load_on_ridge_s, run.hand_max_force);
  EXPECT_TRUE(r.completed) << r.failure << " (stance " << r.final_stance << ")";
  EXPECT_FALSE(r.fell);
  EXPECT_LE(r.com_rms, 0.02);
  EXPECT_LE(r.friction_ratio(), 0.01);
  // The hand support is really used on the ridge (the paper's point), several seconds in all.
  EXPECT_GT(run.hand_load_on_ridge_s, 2.0);
  // The soles end where the scene's last stance puts them (its contacts, read from the scene).
  const auto& last = scene.stances.back();
  for (const auto& c : last.contacts) {
    const Eigen::Vector3d& p = c.robot_surface == "left_foot" ? run.final_left : run.final_right;
    EXPECT_LT((p.head<2>() - c.pose.position.head<2>()).norm(), 0.03)
        << c.robot_surface << " at " << p.transpose();
  }
}
