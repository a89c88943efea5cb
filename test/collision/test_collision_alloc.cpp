// The driver's per-setpoint check must not allocate: every malloc of this process is counted
// (the plugin's, FCL's and libccd's included: they resolve malloc to this definition) while a
// thread-local switch is on.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "CollisionFixture.hpp"
#include "KinematicsFixture.hpp"

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace {
thread_local bool counting = false;
thread_local long allocations = 0;
}  // namespace

extern "C" void* malloc(size_t n) {
  if (counting) ++allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t s) {
  if (counting) ++allocations;
  return __libc_calloc(n, s);
}
extern "C" void* realloc(void* p, size_t n) {
  if (counting) ++allocations;
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }

namespace {

TEST(CollisionAllocation, CheckingASetpointAllocatesNothing) {
  // The switch works: a vector allocates.
  counting = true;
  { std::vector<double> probe(100); }
  counting = false;
  ASSERT_GT(allocations, 0);

  const std::string scene = startest::writeFile(
      "alloc_scene.xml",
      "<scene><halfspace name=\"table\" normal=\"0 0 1\"/>"
      "<box name=\"a\" size=\"0.2 0.2 0.2\" xyz=\"0.4 0.3 0.1\"/>"
      "<cylinder name=\"b\" radius=\"0.05\" length=\"0.5\" xyz=\"0.3 -0.3 0.25\"/>"
      "<sphere name=\"c\" radius=\"0.1\" xyz=\"0 0.5 0.6\"/></scene>");
  auto loaded = startest::loadCollision({{"Scene", scene}});
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  star::CollisionInterface& c = *loaded.c;
  std::mt19937 rng(5);
  std::vector<std::vector<double>> qs;
  for (int i = 0; i < 200; ++i) qs.push_back(startest::vec(prob3ref::randomWithinLimits(rng)));
  int colliding = 0;
  for (auto query : {star::CollisionQuery::Collision, star::CollisionQuery::Clearance}) {
    for (const auto& q : qs) c.checkConfiguration(q, query);  // warm-up
    allocations = 0;
    counting = true;
    for (const auto& q : qs) colliding += c.checkConfiguration(q, query).colliding() ? 1 : 0;
    for (size_t i = 1; i < qs.size(); i += 20) c.checkMotion(qs[i - 1], qs[i]);
    counting = false;
    EXPECT_EQ(allocations, 0) << "query " << static_cast<int>(query);
  }
  EXPECT_GT(colliding, 0);
  EXPECT_LT(colliding, 400);  // both answers were exercised
}

}  // namespace
