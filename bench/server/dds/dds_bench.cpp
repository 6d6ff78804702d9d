// DDS figures on loopback, server and client in two processes (the server side is forked
// before any DDS call, so samples really cross the loopback interface):
// - BM_CommandRoundTrip: a client's command -> the server's bridge -> the command queue -> the
//   simulation thread (stepped clock, idle) -> the reply -> the client;
// - BM_PublishState: converting a 32-joint snapshot to the IDL sample and writing it, with a
//   matched reader in the other process (the cost the server pays per state at 1 kHz).
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>
#include <vector>

#include "client/command_spec.hpp"
#include "client/session.hpp"
#include "server/core/loop.hpp"
#include "server/dds/bridge.hpp"
#include "server/dds/convert.hpp"
#include "tests/server/core/fake_world.hpp"

namespace {

using namespace corniche;
constexpr dds_domainid_t kDomain = 91;
pid_t g_child = 0;

// The server process: a loop on the fake world behind the bridge, plus a reader of the state
// topic of instance "pubbench"; runs until killed.
[[noreturn]] void serve() {
  core::LoopConfig cfg;
  cfg.clock = core::ClockMode::Stepped;
  core::Loop loop(cfg, core::testing::fake_factory(), "bench");
  dds::BridgeOptions o;
  o.instance = "bench";
  o.domain = kDomain;
  dds::Bridge bridge(o, loop.snapshots(), loop.commands(), loop.events());
  proto::Participant pp(kDomain);
  const auto scope = proto::make_instance_scope(pp.get(), "pubbench");
  const dds_entity_t reader = proto::make_reader(
      scope.subscriber, proto::make_topic(pp.get(), proto::Topic::State), proto::Topic::State);
  loop.start();
  void* samples[64];
  dds_sample_info_t infos[64];
  for (;;) {  // keep the reader drained
    std::fill(std::begin(samples), std::end(samples), nullptr);
    const dds_return_t n = dds_take(reader, samples, infos, 64, 64);
    if (n > 0) dds_return_loan(reader, samples, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void start_server() {
  setenv("CYCLONEDDS_URI",
         "<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces>"
         "</General>",
         1);
  g_child = fork();
  if (g_child == 0) serve();
}

void stop_server() {
  if (g_child > 0) {
    kill(g_child, SIGKILL);
    waitpid(g_child, nullptr, 0);
  }
}

void BM_CommandRoundTrip(benchmark::State& state) {
  client::Session s(kDomain, "bench");
  s.connect(std::chrono::seconds(20));
  client::CommandSpec spec;
  spec.kind = corniche_msg_CMD_PAUSE;
  client::CommandSample sample(spec);
  for (int i = 0; i < 50; ++i) s.send(sample.get(), std::chrono::seconds(5));  // warm-up
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const client::ReplyView r = s.send(sample.get(), std::chrono::seconds(5));
    const auto t1 = std::chrono::steady_clock::now();
    if (!r.accepted()) state.SkipWithError("rejected");
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
}
BENCHMARK(BM_CommandRoundTrip)->Unit(benchmark::kMicrosecond)->UseRealTime();

std::shared_ptr<core::Snapshot> robot_snapshot() {
  auto layout = std::make_shared<core::RobotLayout>();
  for (int i = 0; i < 32; ++i) layout->joint_names.push_back("joint_" + std::to_string(i));
  auto s = std::make_shared<core::Snapshot>();
  s->layout = layout;
  s->scene = core::testing::make_scene();
  s->q = Eigen::VectorXd::LinSpaced(32, -1.0, 1.0);
  s->dq = s->q;
  s->tau = s->q;
  for (const char* n : {"left_foot", "right_foot"}) {
    s->contacts.push_back(core::ContactWrench{n, "ground", Eigen::Vector3d(1, 2, 300),
                                              Eigen::Vector3d::Zero(), scene::Pose{}});
  }
  s->phase = "support";
  return s;
}

void BM_PublishState(benchmark::State& state) {
  proto::Participant pp(kDomain);
  const auto scope = proto::make_instance_scope(pp.get(), "pubbench");
  const dds_entity_t writer = proto::make_writer(
      scope.publisher, proto::make_topic(pp.get(), proto::Topic::State), proto::Topic::State);
  for (int i = 0; i < 2000; ++i) {  // wait for the other process's reader
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(writer, &st);
    if (st.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  auto snap = robot_snapshot();
  dds::StateBuffers buf;
  const std::string instance = "pubbench";
  for (auto _ : state) {
    ++snap->step;
    corniche_msg_RobotState sample;
    dds::to_idl(*snap, instance, buf, sample);
    benchmark::DoNotOptimize(dds_write(writer, &sample));
  }
  // at 1 kHz the server spends (time per publish) x 1000 per second on it
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PublishState)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  start_server();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  stop_server();
  return 0;
}
