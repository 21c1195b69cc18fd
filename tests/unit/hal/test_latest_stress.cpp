// Latest<T> (hal/common/latest.hpp) with a real producer thread and a real consumer thread:
// every frame the consumer sees is whole (never half of one frame and half of another), frames
// never go backwards, the newest is never lost, and every published frame is either taken or
// counted as skipped. Label tsan: ThreadSanitizer checks the triple buffer's hand-over too.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>

#include "hal/common/latest.hpp"
#include "hal/common/mailbox_drivers.hpp"

namespace bcnav::hal {
namespace {

using namespace std::chrono_literals;

constexpr std::uint64_t kFrames = 20'000;

// Big enough that a copy is many stores: a torn frame would show mixed payload words.
struct Frame {
  std::uint64_t seq = 0;
  std::array<std::uint64_t, 512> payload{};
};

std::uint64_t word(std::uint64_t seq, std::size_t i) {
  return seq * 0x9E3779B97F4A7C15ull + i;
}

void fill(Frame& f, std::uint64_t seq) {
  f.seq = seq;
  for (std::size_t i = 0; i < f.payload.size(); ++i) f.payload[i] = word(seq, i);
}

// The number of payload words that do not belong to the frame's seq (0: whole).
std::size_t torn_words(const Frame& f) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < f.payload.size(); ++i) bad += f.payload[i] != word(f.seq, i);
  return bad;
}

struct ConsumerResult {
  std::atomic<std::uint64_t> seen{0};  // frames taken so far, for the producer's pause
  std::uint64_t taken = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  std::uint64_t last_seq = 0;
};

// The producer fills back() in place and publishes, as the DDS listeners and the simulation
// thread do; returns how many publishes replaced a frame the consumer had not taken. Halfway it
// waits (up to 10 s) until the consumer has taken a frame, so that a consumer thread the
// scheduler starts late still reads frames while publishes go on, not only the last one.
std::uint64_t produce(Latest<Frame>& latest, std::atomic<bool>& done,
                      const std::atomic<std::uint64_t>& consumer_seen) {
  std::uint64_t skipped = 0;
  for (std::uint64_t seq = 1; seq <= kFrames; ++seq) {
    fill(latest.back(), seq);
    skipped += latest.publish();
    if (seq == kFrames / 2) {
      const auto give_up = std::chrono::steady_clock::now() + 10s;
      while (consumer_seen.load(std::memory_order_acquire) == 0 &&
             std::chrono::steady_clock::now() < give_up) {
        std::this_thread::yield();
      }
    }
  }
  done.store(true, std::memory_order_release);
  return skipped;
}

void check(const ConsumerResult& r, std::uint64_t skipped, const Latest<Frame>& latest) {
  EXPECT_EQ(r.torn, 0u) << "frames read while the producer overwrote them";
  EXPECT_EQ(r.backwards, 0u) << "a frame older than one already taken";
  EXPECT_EQ(r.last_seq, kFrames) << "the newest frame was lost";
  EXPECT_EQ(r.taken + skipped, kFrames) << "every frame is either taken or counted as skipped";
  EXPECT_EQ(latest.published(), kFrames);
  EXPECT_GT(r.taken, 1u) << "the consumer should have seen more than the last frame";
}

TEST(LatestStress, TakeCopiesOnlyWholeFramesInOrder) {
  auto latest = std::make_unique<Latest<Frame>>();
  std::atomic<bool> done{false};
  ConsumerResult r;
  std::thread consumer([&] {
    Frame f;
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      if (latest->take(f)) {
        ++r.taken;
        r.seen.store(r.taken, std::memory_order_release);
        r.torn += torn_words(f) != 0;
        r.backwards += f.seq <= r.last_seq;
        r.last_seq = f.seq;
      } else if (finished) {
        break;  // nothing newer after the producer's last publish
      }
    }
  });
  const std::uint64_t skipped = produce(*latest, done, r.seen);
  consumer.join();
  check(r, skipped, *latest);
}

// The sender thread of the DDS board reads front() in place, without a copy, while the control
// thread keeps publishing: front() must stay the consumer's alone until its next acquire().
TEST(LatestStress, FrontStaysWholeWhileTheProducerPublishes) {
  auto latest = std::make_unique<Latest<Frame>>();
  std::atomic<bool> done{false};
  ConsumerResult r;
  std::thread consumer([&] {
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      if (latest->acquire()) {
        const Frame& f = latest->front();
        ++r.taken;
        r.seen.store(r.taken, std::memory_order_release);
        // Read it twice, a moment apart: the producer must not have written into it meanwhile.
        const std::size_t bad = torn_words(f);
        std::this_thread::yield();
        r.torn += (bad + torn_words(f)) != 0;
        r.backwards += f.seq <= r.last_seq;
        r.last_seq = f.seq;
      } else if (finished) {
        break;
      }
    }
  });
  const std::uint64_t skipped = produce(*latest, done, r.seen);
  consumer.join();
  check(r, skipped, *latest);
}

// The output path: LatestDrive (put + Notifier) on the control thread, a sender thread that
// sleeps on the Notifier and drains - as DdsBoard's sender does. The last command is sent
// without any other wake-up than its own (no lost wake-up), commands never go backwards and
// each is read whole.
TEST(LatestStress, TheSenderWakesForTheLastCommandAndNeverGoesBackwards) {
  constexpr std::int64_t kCommands = 20'000;
  Latest<DriveCommand> commands;
  Notifier wake;
  LatestDrive drive(commands, wake);
  std::atomic<bool> stopping{false};
  std::atomic<std::int64_t> last_sent{0};
  std::uint64_t sent = 0;
  std::uint64_t backwards = 0;
  std::uint64_t inconsistent = 0;
  std::thread sender([&] {
    std::uint64_t seen = 0;
    for (;;) {
      // No timeout to speak of: only notify() wakes the sender, so a lost wake-up shows.
      seen = wake.wait(seen, 1h);
      const bool stop = stopping.load(std::memory_order_acquire);
      if (commands.acquire()) {
        const DriveCommand& c = commands.front();
        ++sent;
        backwards += c.stamp_ns <= last_sent.load(std::memory_order_relaxed);
        inconsistent += c.linear_mps != static_cast<double>(c.stamp_ns) * 1e-3 ||
                        c.angular_rps != -static_cast<double>(c.stamp_ns);
        last_sent.store(c.stamp_ns, std::memory_order_release);
      }
      if (stop) break;
    }
  });
  for (std::int64_t i = 1; i <= kCommands; ++i) {
    drive.write({.stamp_ns = i,
                 .linear_mps = static_cast<double>(i) * 1e-3,
                 .angular_rps = -static_cast<double>(i)});
  }
  // A bound, not a speed requirement: the sender needs one wake-up to send the last command.
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (last_sent.load(std::memory_order_acquire) != kCommands &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(1ms);
  }
  const bool sent_before_stop = last_sent.load(std::memory_order_acquire) == kCommands;
  stopping.store(true, std::memory_order_release);
  wake.notify();
  sender.join();
  EXPECT_TRUE(sent_before_stop) << "the last command waited for the stop: a lost wake-up";
  EXPECT_EQ(last_sent.load(), kCommands);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(inconsistent, 0u) << "a command read while it was being written";
  EXPECT_GE(sent, 1u);
  EXPECT_LE(sent, static_cast<std::uint64_t>(kCommands));
}

}  // namespace
}  // namespace bcnav::hal
