// The simulation's half of the lockstep resend rule (idl/wire/lockstep_resend.hpp): when a tick
// is published again, and what a repeat carries.
#include <gtest/gtest.h>

#include "idl/wire/lockstep_resend.hpp"

namespace bcnav::wire {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

TEST(ResendSchedule, FirstRepeatOnePeriodAfterThePublication) {
  ResendSchedule r(1.0, 5 * kSecond);
  EXPECT_FALSE(r.due(5 * kSecond));
  EXPECT_FALSE(r.due(6 * kSecond - 1));
  EXPECT_TRUE(r.due(6 * kSecond));
}

TEST(ResendSchedule, NextRepeatOnePeriodAfterTheLastOneEvenWhenLate) {
  ResendSchedule r(0.5, 0);
  EXPECT_TRUE(r.due(kSecond));  // checked late: due, and the next is counted from now
  EXPECT_FALSE(r.due(kSecond + kSecond / 2 - 1));
  EXPECT_TRUE(r.due(kSecond + kSecond / 2));
  EXPECT_FALSE(r.due(kSecond + kSecond / 2));  // one repeat per period, however often asked
}

TEST(ResendSchedule, ContactsOnlyWithTheFirstPublication) {
  EXPECT_TRUE(publishes_contacts(/*repeat=*/false));
  EXPECT_FALSE(publishes_contacts(/*repeat=*/true));
}

}  // namespace
}  // namespace bcnav::wire
