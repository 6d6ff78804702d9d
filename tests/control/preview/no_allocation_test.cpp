// A replan never allocates once the controller and the plan are sized: malloc is interposed in
// this binary and counted while replan runs (receding horizon, pickup, push, failures).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "control/preview/controller.hpp"
#include "tests/control/preview/scenarios.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_count{false};
}  // namespace

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* malloc(size_t n) {
  if (g_count.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t k, size_t n) {
  if (g_count.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_calloc(k, n);
}
extern "C" void* realloc(void* p, size_t n) {
  if (g_count.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_realloc(p, n);
}

namespace corniche::preview {
namespace {

TEST(PreviewNoAllocation, ReplanNeverAllocates) {
  g_allocations = 0;
  g_count = true;
  void* volatile probe = std::malloc(32);  // the interposer must see this one
  g_count = false;
  std::free(probe);
  ASSERT_EQ(g_allocations.load(), 1);

  Schedule s = make_schedule(testing::timed(testing::walking_stances(6)), testing::kMass,
                             {0, 0, -9.81}, {{"box", 1.0, 2.0, {0.4, 0.0, 0.9}}});
  ExternalWrench push;
  push.begin = 0.5, push.end = 2.5, push.point = {0, 0, 1};
  push.profile = {{0.5, {10, 0, 0}, {0, 0, 0}}, {2.5, {-10, 5, 0}, {0, 0, 1}}};
  s.external = {push};
  Settings set;
  set.max_contacts = 2;
  PreviewController c(set);
  PreviewPlan plan = c.make_plan();
  MeasuredState m;
  m.com = s.com_reference.points.front();
  int ok = 0;
  for (double t = 0.0; t < 4.0; t += 0.1) {
    g_allocations = 0;
    g_count = true;
    const ReplanResult r = c.replan(s, t, m, plan);
    g_count = false;
    EXPECT_EQ(g_allocations.load(), 0) << "t = " << t;
    ok += r.ok();
    const PlanPoint q = plan.sample(t + 0.1);
    m = {q.com, q.com_velocity, q.angular_momentum};
  }
  EXPECT_GT(ok, 30);
  // A failing replan does not allocate either.
  MeasuredState bad = m;
  bad.com.x() = std::nan("");
  g_allocations = 0;
  g_count = true;
  const ReplanResult r = c.replan(s, 0.0, bad, plan);
  g_count = false;
  EXPECT_EQ(r.status, Status::InvalidInput);
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace corniche::preview
