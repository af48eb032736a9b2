// No heap allocation inside a time step (issue 17): once the first steps have sized the work
// buffers, the stages of a step allocate nothing. Counted by replacing the global operator new
// of this test binary; the count runs only inside the measured window (other tests are
// unaffected). The output (snapshots, history) is the driver's, outside the stages, and is not
// counted.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <ostream>
#include <string>

#include "support/scene_fixture.hpp"

// Under AddressSanitizer the replacement cannot be used: the sanitizer's own operator new
// serves allocations made inside the runtime libraries, which the replaced delete would then free
// (alloc-dealloc mismatch). The sanitizer build skips these tests; the ordinary build runs them.
#if defined(__SANITIZE_ADDRESS__)
#define INCHM_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer)
#define INCHM_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef INCHM_COUNT_ALLOCATIONS
#define INCHM_COUNT_ALLOCATIONS 1
#endif

namespace {

std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

#if INCHM_COUNT_ALLOCATIONS
void* counted(std::size_t size, std::size_t align) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (size + align - 1) / align * align)
                                              : std::malloc(size);
  if (!p) throw std::bad_alloc();
  return p;
}
#endif

}  // namespace

#if INCHM_COUNT_ALLOCATIONS
void* operator new(std::size_t size) { return counted(size, 0); }
void* operator new[](std::size_t size) { return counted(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) { return counted(size, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return counted(size, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#endif

namespace inchm {
namespace {

struct Case {
  std::string name, scene;
  std::vector<std::string> overrides;
  int threads;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class NoAllocation : public ::testing::TestWithParam<Case> {};

/// Allocations in `steps` steps after `warm` steps (which size the buffers).
long allocations_in_steps(Simulation& sim, int warm, int steps) {
  testing::advance(sim, warm);
  allocations = 0;
  long seen = 0;
  for (int k = 0; k < steps; ++k) {
    sim.dt = sim.dt_stable;
    for (const auto& stage : sim.plan) {
      counting = true;
      stage.run(sim);
      counting = false;
      const long now = allocations.load();
      if (now != seen)
        ADD_FAILURE() << "stage " << stage.name << " allocated " << now - seen << " times at step " << sim.step;
      seen = now;
    }
    sim.time += sim.dt;
    ++sim.step;
  }
  return seen;
}

TEST_P(NoAllocation, StagesAllocateNothingOnceWarm) {
  if (!INCHM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocations are not counted under a sanitizer";
  const auto& c = GetParam();
  const int before = omp_get_max_threads();
  omp_set_num_threads(c.threads);
  const auto scene = scene::load_scene(std::string(INCHM_SOURCE_DIR) + "/" + c.scene, c.overrides);
  Simulation sim(scene);
  seed_particles(sim);
  EXPECT_EQ(allocations_in_steps(sim, 5, 20), 0);
  omp_set_num_threads(before);
}

// The counter itself: an allocation inside the window is seen (the test can fail).
TEST(NoAllocationCounter, SeesAnAllocation) {
  if (!INCHM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocations are not counted under a sanitizer";
  allocations = 0;
  counting = true;
  auto* v = new std::vector<double>(100);
  counting = false;
  delete v;
  EXPECT_GE(allocations.load(), 1);
}

const std::vector<std::string> kTaylor = {"grid.cell=0.08", "bodies.0.velocity=[\"-0.12 km/s\", \"0 km/s\"]"};
const std::vector<std::string> kEfp = {"grid.cell=0.2"};

INSTANTIATE_TEST_SUITE_P(Scenes, NoAllocation,
                         ::testing::Values(Case{"sod", "verification/sod/sod_x.toml", {}, 1},
                                           Case{"sod_2threads", "verification/sod/sod_x.toml", {}, 2},
                                           Case{"noh", "verification/noh/noh_cylindrical.toml", {"grid.cell=0.04"}, 2},
                                           Case{"taylor", "validation/taylor_bar/taylor_steel.toml", kTaylor, 1},
                                           Case{"taylor_2threads", "validation/taylor_bar/taylor_steel.toml", kTaylor,
                                                2},
                                           Case{"efp", "validation/efp/efp_4.2.toml", kEfp, 1},
                                           Case{"efp_2threads", "validation/efp/efp_4.2.toml", kEfp, 2}),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

}  // namespace
}  // namespace inchm
