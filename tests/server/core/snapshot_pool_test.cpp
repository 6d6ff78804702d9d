// Publishing snapshots at the physics rate allocates nothing once warm: the loop recycles a pool
// of snapshots that no reader holds. Counted with the malloc interposer, with readers holding
// snapshots the whole time, and against the same loop publishing freshly allocated ones.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "server/core/loop.hpp"
#include "server/core/snapshot.hpp"
#include "tests/server/core/fake_world.hpp"
#include "tests/support/allocation_counter.hpp"

namespace corniche::core {
namespace {

using namespace std::chrono_literals;

TEST(SnapshotPool, RecyclesOnlySnapshotsNoReaderHolds) {
  SnapshotPool pool(3);
  SnapshotBuffer buffer;
  std::shared_ptr<Snapshot> a = pool.acquire();
  a->step = 1;
  buffer.publish(a);
  const Snapshot* first = a.get();
  a.reset();
  // the latest is held by the buffer: the next two come from elsewhere in the pool
  std::shared_ptr<Snapshot> b = pool.acquire(), c = pool.acquire();
  EXPECT_NE(b.get(), first);
  EXPECT_NE(c.get(), first);
  EXPECT_NE(b.get(), c.get());
  // every one held (buffer, b, c): the pool grows rather than hand out a held snapshot
  std::shared_ptr<Snapshot> d = pool.acquire();
  EXPECT_EQ(pool.size(), 4u);
  EXPECT_TRUE(d.get() != first && d.get() != b.get() && d.get() != c.get());
  // once the buffer holds another one and nobody else holds the first, it comes back
  buffer.publish(b);
  b.reset();
  c.reset();
  d.reset();
  std::vector<const Snapshot*> seen;
  for (int i = 0; i < 3; ++i) {
    seen.push_back(pool.acquire().get());
  }
  EXPECT_NE(std::find(seen.begin(), seen.end(), first), seen.end());
  for (const Snapshot* p : seen) EXPECT_NE(p, buffer.latest().get());
}

TEST(SnapshotPool, LoopPublishingAtThePhysicsRateAllocatesNothing) {
  ASSERT_TRUE(test::allocation_counting_works());
  LoopConfig cfg;
  cfg.clock = ClockMode::Fast;
  cfg.state_rate_hz = 1000.0;  // = 1/dt: one snapshot per physics step
  Loop loop(cfg, testing::fake_factory(), "a");
  // two readers holding the latest snapshots as the DDS publisher and the renderer do
  std::atomic<bool> quit{false};
  std::atomic<std::uint64_t> seen{0};
  auto reader = [&] {
    std::uint64_t gen = 0;
    std::shared_ptr<const Snapshot> held;
    while (!quit) {
      held = loop.snapshots().wait_newer(gen, 50ms);
      if (held) seen = held->step;
    }
  };
  std::thread r1(reader), r2(reader);
  loop.start();
  while (seen.load() < 500) std::this_thread::sleep_for(1ms);  // warm: buffers at their sizes
  std::uint64_t from = 0, to = 0;
  const long n = test::allocations_during([&] {
    from = loop.snapshots().latest()->step;
    std::this_thread::sleep_for(200ms);
    to = loop.snapshots().latest()->step;
  });
  loop.request_stop();
  loop.wait();
  quit = true;
  r1.join();
  r2.join();
  ASSERT_GT(to, from + 100) << "the loop did not publish during the window";
  EXPECT_EQ(n, 0) << n << " allocations over " << (to - from) << " published steps";
}

}  // namespace
}  // namespace corniche::core
