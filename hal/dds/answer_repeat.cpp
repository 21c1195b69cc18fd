#include "hal/dds/answer_repeat.hpp"

namespace bcnav::hal::dds {

bool AnswerRepeat::on_sim_tick(std::uint32_t session, std::uint64_t tick) {
  if (session_ != session) {
    // A restarted simulation: it never saw an answer of ours.
    session_ = session;
    newest_tick_ = tick;
    answered_.reset();
    due_ = false;
    return false;
  }
  if (newest_tick_ && tick < *newest_tick_) return due_;  // out of date: says nothing
  if (!newest_tick_ || tick > *newest_tick_) {
    newest_tick_ = tick;
    if (answered_ && *answered_ < tick) {
      // The simulation moved on: it has the answer.
      answered_.reset();
      due_ = false;
    }
    return due_;
  }
  // The newest tick again: the simulation republished it.
  if (answered_ == tick && ++repeats_since_written_ >= kRepeatsBeforeAnsweringAgain) due_ = true;
  return due_;
}

void AnswerRepeat::on_answer_written(std::uint64_t tick) {
  answered_ = tick;
  repeats_since_written_ = 0;
  due_ = false;
}

bool AnswerRepeat::take_due() {
  if (!due_) return false;
  due_ = false;
  repeats_since_written_ = 0;
  return true;
}

}  // namespace bcnav::hal::dds
