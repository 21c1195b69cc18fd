// The recorder's hand-over from the DDS listener threads to the one thread that owns the MCAP
// writer: compressing a chunk takes milliseconds, and a listener that waited that long would
// hold back every other topic's samples. The queue is bounded in bytes; a sample that would
// exceed the bound is dropped and counted (never silently), so a slow disk costs samples, not
// the recorder's memory.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "idl/mcap/mcap.hpp"

namespace bcnav::tools::record {

struct QueueStats {
  std::uint64_t written = 0;
  std::uint64_t dropped = 0;     // queue full: the writer could not keep up
  std::uint64_t peak_bytes = 0;  // most bytes waiting at once
  std::string error;             // the writer's failure (disk full, ...); empty if none
};

class WriteQueue {
 public:
  WriteQueue(mcap::Writer& writer, std::uint64_t max_bytes);
  ~WriteQueue();  // drains and joins
  WriteQueue(const WriteQueue&) = delete;
  WriteQueue& operator=(const WriteQueue&) = delete;

  // From any thread. Copies `data`. Returns false if the sample was dropped.
  bool push(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time_ns,
            std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  // Writes everything queued so far and flushes the open chunk to the file.
  void drain();
  // Runs f(writer) on the calling thread while the queue's thread is not using the writer, and
  // returns what f returns: mcap::Writer is single-threaded, so a schema or channel added while
  // the recording runs must not meet a write() of the queue's thread. Blocks push() meanwhile.
  template <class F>
  auto with_writer(F&& f) {
    std::unique_lock lock(mutex_);
    drained_.wait(lock, [&] { return !busy_; });
    return f(writer_);
  }
  // Drains, stops the thread; the writer may then be closed by its owner.
  void stop();
  QueueStats stats() const;

 private:
  struct Item {
    std::uint16_t channel;
    std::uint32_t sequence;
    std::uint64_t log_time_ns;
    std::uint64_t publish_time_ns;
    std::vector<std::uint8_t> data;
  };
  void run();

  mcap::Writer& writer_;
  const std::uint64_t max_bytes_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable drained_;
  std::deque<Item> items_;
  std::uint64_t queued_bytes_ = 0;
  bool busy_ = false;  // the thread holds items it has not written yet
  bool stopping_ = false;
  QueueStats stats_;
  std::thread thread_;
};

}  // namespace bcnav::tools::record
