// The loop on a fake plant: commands between steps with their ticks, clock modes, reset and
// scene load, events, and a journal replay that reproduces the run bit for bit.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "server/core/journal.hpp"
#include "server/core/loop.hpp"
#include "tests/server/core/fake_world.hpp"

namespace corniche::core {
namespace {

using namespace std::chrono_literals;

Command cmd(CommandKind k) {
  Command c;
  c.kind = k;
  return c;
}

Command step_cmd(std::uint32_t n) {
  Command c = cmd(CommandKind::Step);
  c.steps = n;
  return c;
}

Reply send(Loop& loop, Command c) {
  auto f = loop.commands().submit(std::move(c));
  EXPECT_EQ(f.wait_for(5s), std::future_status::ready);
  return f.get();
}

// Waits until the latest snapshot satisfies `pred` (the loop publishes at every change).
template <typename Pred>
std::shared_ptr<const Snapshot> wait_for(Loop& loop, Pred pred) {
  std::uint64_t gen = 0;
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < until) {
    auto s = loop.snapshots().wait_newer(gen, 100ms);
    if (s && pred(*s)) return s;
  }
  ADD_FAILURE() << "snapshot condition not reached";
  return loop.snapshots().latest();
}

TEST(Loop, AnUnplannedLinkTouchIsAFall) {
  // issue 6: only planned links touch the environment; a link without a contact surface pressed
  // with >= touch_force (20 N) from t = 0.05 s is a fall there, a lighter touch is not
  LoopConfig cfg;
  cfg.clock = ClockMode::Fast;
  cfg.duration_s = 0.1;
  cfg.until_done = true;
  Loop hit(cfg, testing::fake_factory(0.05, 35.0), "a");
  const RunResult r = hit.run();
  EXPECT_TRUE(r.fell);
  EXPECT_EQ(r.fall_reason.rfind("unplanned contact: l1 pressed by floor with 35 N at t 0.05", 0),
            0u)
      << r.fall_reason;
  EXPECT_LT(r.ticks, 60u);  // until_done stops at the fall
  Loop light(cfg, testing::fake_factory(0.05, 15.0), "a");
  const RunResult l = light.run();
  EXPECT_FALSE(l.fell) << l.fall_reason;
  EXPECT_EQ(l.fall_reason, "");
}

// The report's friction_violation_ratio (issue 6: the share of loaded contact samples whose
// measured wrench leaves its friction cone or CoP polygon): the right sole is always inside
// (300 N at its origin), so the ratio is 0.5 when the left sole's wrench is outside, else 0.
double friction_ratio(testing::FakeSoleLoad left) {
  LoopConfig cfg;
  cfg.clock = ClockMode::Fast;
  cfg.duration_s = 0.05;
  cfg.until_done = true;
  Loop loop(cfg, testing::fake_factory(-1.0, 0.0, left), "a");
  return loop.run().friction_violation_ratio;
}

TEST(Loop, FrictionViolationsCountTheConeAndTheCentreOfPressure) {
  testing::FakeSoleLoad in;  // CoP 5 cm forward, 3 cm left: inside the 0.2 x 0.1 m sole
  in.offset = Eigen::Vector3d(0.05, 0.03, 0.0);
  EXPECT_EQ(friction_ratio(in), 0.0);
  testing::FakeSoleLoad ahead = in;  // 3 cm past the toe edge (slack 1 cm)
  ahead.offset.x() = 0.13;
  EXPECT_EQ(friction_ratio(ahead), 0.5);
  testing::FakeSoleLoad yawed = in;  // sole turned 90°: world x 0.08 is its -y, past 0.05
  yawed.offset = Eigen::Vector3d(0.08, 0.0, 0.0);
  yawed.yaw = M_PI / 2;
  EXPECT_EQ(friction_ratio(yawed), 0.5);
  yawed.yaw = 0.0;  // the same offset along the sole's length is inside
  EXPECT_EQ(friction_ratio(yawed), 0.0);
  // the cone's mu is min(sole 0.7, floor 1.0): |f_t| = 0.75 f_n is outside, 0.65 f_n inside
  testing::FakeSoleLoad slip = in;
  slip.force = Eigen::Vector3d(225.0, 0.0, 300.0);
  EXPECT_EQ(friction_ratio(slip), 0.5);
  slip.force = Eigen::Vector3d(0.0, -195.0, 300.0);
  EXPECT_EQ(friction_ratio(slip), 0.0);
}

TEST(Loop, SteppedClockAdvancesExactlyTheRequestedSteps) {
  LoopConfig cfg;
  cfg.clock = ClockMode::Stepped;
  Loop loop(cfg, testing::fake_factory(), "a");
  loop.start();
  auto s0 = wait_for(loop, [](const Snapshot& s) { return s.paused; });
  EXPECT_EQ(s0->step, 0u);
  const Reply r = send(loop, step_cmd(25));
  ASSERT_TRUE(r.accepted());
  EXPECT_EQ(r.step, 0u);
  auto s1 = wait_for(loop, [](const Snapshot& s) { return s.step == 25 && s.paused; });
  EXPECT_EQ(s1->step, 25u);
  std::this_thread::sleep_for(50ms);  // nothing moves without another request
  EXPECT_EQ(loop.snapshots().latest()->step, 25u);
  EXPECT_EQ(send(loop, step_cmd(5)).step, 25u);  // took effect where the last one ended
  wait_for(loop, [](const Snapshot& s) { return s.step == 30; });
  loop.request_stop();
  EXPECT_EQ(loop.wait().ticks, 30u);
}

TEST(Loop, PauseResumeResetAndLoad) {
  LoopConfig cfg;
  cfg.clock = ClockMode::Fast;
  Loop loop(cfg, testing::fake_factory(), "a");
  loop.start();
  ASSERT_TRUE(send(loop, cmd(CommandKind::Pause)).accepted());
  const auto p = wait_for(loop, [](const Snapshot& s) { return s.paused; });
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(loop.snapshots().latest()->step, p->step);  // paused: no step
  ASSERT_TRUE(send(loop, cmd(CommandKind::Resume)).accepted());
  wait_for(loop, [&](const Snapshot& s) { return s.step > p->step + 100; });
  const Reply reset = send(loop, cmd(CommandKind::Reset));
  ASSERT_TRUE(reset.accepted());
  EXPECT_GT(reset.step, p->step);
  Command bad = cmd(CommandKind::LoadScene);
  bad.scene = "missing";
  const Reply lf = send(loop, bad);
  EXPECT_EQ(lf.code, ReplyCode::LoadFailed);
  EXPECT_NE(lf.message.find("missing"), std::string::npos);
  Command load = cmd(CommandKind::LoadScene);
  load.scene = "other";
  ASSERT_TRUE(send(loop, load).accepted());
  wait_for(loop, [](const Snapshot& s) { return s.scene->name == "other"; });
  loop.request_stop();
  loop.wait();
  // the events came in order
  std::vector<Event> ev;
  std::uint64_t cursor = 0;
  loop.events().since(cursor, ev);
  std::vector<EventKind> kinds;
  for (const Event& e : ev) {
    if (e.kind != EventKind::ContactMade && e.kind != EventKind::ContactBroken)
      kinds.push_back(e.kind);
  }
  const std::vector<EventKind> expected = {EventKind::Paused, EventKind::Resumed, EventKind::Reset,
                                           EventKind::SceneLoaded};
  EXPECT_EQ(kinds, expected);
}

TEST(Loop, CommandsTakeEffectBetweenStepsAtTheirTick) {
  LoopConfig cfg;
  cfg.clock = ClockMode::Stepped;
  Loop loop(cfg, testing::fake_factory(), "a");
  loop.start();
  send(loop, step_cmd(10));
  wait_for(loop, [](const Snapshot& s) { return s.step == 10; });
  Command m;
  m.kind = CommandKind::MoveContact;
  m.stance_index = 2;
  m.robot_surface = "right_sole";
  m.pose.position = Eigen::Vector3d(0.25, -0.12, 0.0);
  const Reply r = send(loop, m);
  ASSERT_TRUE(r.accepted()) << r.message;
  EXPECT_EQ(r.step, 10u);
  auto s = wait_for(loop, [](const Snapshot& s) { return s.stances->revision > 0; });
  EXPECT_EQ(s->stances->stances[2].contacts[1].pose.position, m.pose.position);
  loop.request_stop();
  loop.wait();
}

// Runs a scripted session, returns (journal, final hash).
std::pair<std::filesystem::path, RunResult> session(const std::string& name) {
  const auto journal = std::filesystem::temp_directory_path() / (name + "-journal.jsonl");
  LoopConfig cfg;
  cfg.clock = ClockMode::Stepped;
  cfg.journal = journal;
  cfg.robot_file = "fake.yaml";
  Loop loop(cfg, testing::fake_factory(), "a");
  loop.start();
  send(loop, step_cmd(137));
  wait_for(loop, [](const Snapshot& s) { return s.step == 137; });
  send(loop, cmd(CommandKind::Reset));  // changes the trajectory: must be replayed at its tick
  send(loop, step_cmd(211));
  wait_for(loop, [](const Snapshot& s) { return s.step == 211; });
  send(loop, cmd(CommandKind::Reset));
  send(loop, step_cmd(50));
  wait_for(loop, [](const Snapshot& s) { return s.step == 50; });
  loop.request_stop();
  return {journal, loop.wait()};
}

TEST(Loop, JournalReplayReproducesTheRunBitForBit) {
  auto [journal, original] = session("replay");
  const Journal j = read_journal(journal);
  ASSERT_TRUE(j.end_tick);
  EXPECT_EQ(*j.end_tick, 137u + 211u + 50u);
  EXPECT_EQ(*j.state_hash, original.state_hash);
  ASSERT_EQ(j.entries.size(), 5u);  // step, reset, step, reset, step
  EXPECT_EQ(j.entries[1].tick, 137u);
  EXPECT_EQ(j.entries[3].tick, 137u + 211u);

  LoopConfig cfg;
  cfg.clock = ClockMode::Fast;
  cfg.end_tick = *j.end_tick;
  Loop replay(cfg, testing::fake_factory(), j.header.scene);
  replay.schedule(j.entries);
  const RunResult r = replay.run();
  EXPECT_EQ(r.ticks, *j.end_tick);
  EXPECT_EQ(r.state_hash, original.state_hash);

  // and a run without the resets ends elsewhere (the hash does see the difference)
  LoopConfig plain = cfg;
  Loop other(plain, testing::fake_factory(), j.header.scene);
  EXPECT_NE(other.run().state_hash, original.state_hash);
  std::filesystem::remove(journal);
}

TEST(Loop, ShutdownAnswersWaitingCommands) {
  LoopConfig cfg;
  cfg.clock = ClockMode::Stepped;
  auto loop = std::make_unique<Loop>(cfg, testing::fake_factory(), "a");
  // never started: a queued command is answered when the loop goes away
  auto f = loop->commands().submit(cmd(CommandKind::Pause));
  loop.reset();
  ASSERT_EQ(f.wait_for(1s), std::future_status::ready);
  EXPECT_EQ(f.get().code, ReplyCode::ShuttingDown);
}

}  // namespace
}  // namespace corniche::core
