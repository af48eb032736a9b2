#include "core/fpe.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace {

double divide(double a, double b) {
  volatile double x = a, y = b;  // volatile: computed at run time, not folded or dropped
  volatile double r = x / y;
  return r;
}

TEST(FpeTraps, OffUnlessAsked) {
  ::unsetenv(inchm::kTrapFpeVariable);
  EXPECT_FALSE(inchm::enable_fpe_traps_if_requested());
  ::setenv(inchm::kTrapFpeVariable, "0", 1);
  EXPECT_FALSE(inchm::enable_fpe_traps_if_requested());
  ::unsetenv(inchm::kTrapFpeVariable);
  EXPECT_TRUE(std::isinf(divide(1.0, 0.0)));  // untrapped: Inf, as IEEE says
}

TEST(FpeTrapsDeathTest, DivisionByZeroEndsWithExitCode3) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        ::setenv(inchm::kTrapFpeVariable, "1", 1);
        if (inchm::enable_fpe_traps_if_requested()) divide(1.0, 0.0);
        std::exit(0);
      },
      ::testing::ExitedWithCode(3), "floating-point exception trapped.*division by zero");
}

TEST(FpeTrapsDeathTest, InvalidAndOverflowAreTrapped) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        inchm::enable_fpe_traps();
        divide(0.0, 0.0);
        std::exit(0);
      },
      ::testing::ExitedWithCode(3), "invalid operation");
  EXPECT_EXIT(
      {
        inchm::enable_fpe_traps();
        divide(1e300, 1e-300);
        std::exit(0);
      },
      ::testing::ExitedWithCode(3), "overflow");
}

}  // namespace
