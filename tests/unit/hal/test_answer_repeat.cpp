// The lockstep answer-repeat rule (hal/dds/answer_repeat.hpp) on its own: an answer is written
// again on the second SimTick repeating its tick since it was written, never on the first
// (that one can belong to the resend that completed the tick), and never once the simulation
// moved on or restarted.
#include <gtest/gtest.h>

#include "hal/dds/answer_repeat.hpp"

namespace bcnav::hal::dds {
namespace {

constexpr std::uint32_t kSession = 5;

TEST(AnswerRepeat, TheSecondRepeatSinceTheAnswerMakesItDue) {
  AnswerRepeat r;
  EXPECT_FALSE(r.on_sim_tick(kSession, 0));
  r.on_answer_written(0);
  EXPECT_FALSE(r.on_sim_tick(kSession, 0)) << "the first repeat can be the completing resend's";
  EXPECT_FALSE(r.take_due());
  EXPECT_TRUE(r.on_sim_tick(kSession, 0));
  EXPECT_TRUE(r.on_sim_tick(kSession, 0)) << "due until taken";
  EXPECT_TRUE(r.take_due());
  EXPECT_FALSE(r.take_due()) << "taken once";
  // The repeat written counts as the answer: two more repeats before the next one.
  EXPECT_FALSE(r.on_sim_tick(kSession, 0));
  EXPECT_TRUE(r.on_sim_tick(kSession, 0));
  EXPECT_TRUE(r.take_due());
}

TEST(AnswerRepeat, RepeatsBeforeTheAnswerDoNotCount) {
  AnswerRepeat r;
  EXPECT_FALSE(r.on_sim_tick(kSession, 3));
  // Resends while the controller was still waiting for the tick's samples, or thinking.
  EXPECT_FALSE(r.on_sim_tick(kSession, 3));
  EXPECT_FALSE(r.on_sim_tick(kSession, 3));
  r.on_answer_written(3);
  EXPECT_FALSE(r.take_due());
  EXPECT_FALSE(r.on_sim_tick(kSession, 3));
  EXPECT_TRUE(r.on_sim_tick(kSession, 3));
}

TEST(AnswerRepeat, ANewerTickMeansTheSimulationHasTheAnswer) {
  AnswerRepeat r;
  r.on_sim_tick(kSession, 7);
  r.on_answer_written(7);
  r.on_sim_tick(kSession, 7);
  ASSERT_TRUE(r.on_sim_tick(kSession, 7));
  EXPECT_FALSE(r.on_sim_tick(kSession, 8)) << "moved on: nothing due";
  EXPECT_FALSE(r.take_due());
  // A late SimTick of the old tick says nothing; neither do repeats of the unanswered new one.
  EXPECT_FALSE(r.on_sim_tick(kSession, 7));
  EXPECT_FALSE(r.on_sim_tick(kSession, 8));
  EXPECT_FALSE(r.on_sim_tick(kSession, 8));
  EXPECT_FALSE(r.take_due());
}

TEST(AnswerRepeat, AnAnswerWrittenAgainOrNewerCancelsADueRepeat) {
  AnswerRepeat r;
  r.on_sim_tick(kSession, 2);
  r.on_answer_written(2);
  r.on_sim_tick(kSession, 2);
  ASSERT_TRUE(r.on_sim_tick(kSession, 2));
  r.on_answer_written(2);  // the controller answered the tick again by itself
  EXPECT_FALSE(r.take_due());
}

TEST(AnswerRepeat, ARestartedSimulationForgetsTheAnswer) {
  AnswerRepeat r;
  r.on_sim_tick(kSession, 4);
  r.on_answer_written(4);
  r.on_sim_tick(kSession, 4);
  ASSERT_TRUE(r.on_sim_tick(kSession, 4));
  // The new session's tick 4 is another tick: the old answer is not the new simulation's.
  EXPECT_FALSE(r.on_sim_tick(kSession + 1, 4));
  EXPECT_FALSE(r.take_due());
  EXPECT_FALSE(r.on_sim_tick(kSession + 1, 4));
  EXPECT_FALSE(r.on_sim_tick(kSession + 1, 4));
  EXPECT_FALSE(r.take_due());
}

}  // namespace
}  // namespace bcnav::hal::dds
