#include "tools/record/write_queue.hpp"

#include <algorithm>
#include <exception>

namespace bcnav::tools::record {

WriteQueue::WriteQueue(mcap::Writer& writer, std::uint64_t max_bytes)
    : writer_(writer), max_bytes_(max_bytes), thread_([this] { run(); }) {}

WriteQueue::~WriteQueue() {
  stop();
}

bool WriteQueue::push(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time_ns,
                      std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> copy(data.begin(), data.end());  // outside the lock
  std::lock_guard lock(mutex_);
  if (stopping_ || queued_bytes_ + copy.size() > max_bytes_ || !stats_.error.empty()) {
    ++stats_.dropped;
    return false;
  }
  queued_bytes_ += copy.size();
  stats_.peak_bytes = std::max(stats_.peak_bytes, queued_bytes_);
  items_.push_back(Item{channel, sequence, log_time_ns, publish_time_ns, std::move(copy)});
  wake_.notify_one();
  return true;
}

void WriteQueue::run() {
  std::deque<Item> batch;
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || !items_.empty(); });
    if (items_.empty() && stopping_) break;
    batch.swap(items_);
    busy_ = true;
    lock.unlock();
    std::uint64_t bytes = 0;
    std::uint64_t written = 0;
    std::string error;
    for (const Item& item : batch) {
      bytes += item.data.size();
      if (!error.empty()) continue;
      try {
        writer_.write(item.channel, item.sequence, item.log_time_ns, item.publish_time_ns,
                      item.data);
        ++written;
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    const std::uint64_t lost = batch.size() - written;
    batch.clear();
    lock.lock();
    busy_ = false;
    queued_bytes_ -= bytes;
    stats_.written += written;
    stats_.dropped += lost;
    if (!error.empty() && stats_.error.empty()) stats_.error = error;
    drained_.notify_all();
  }
}

void WriteQueue::drain() {
  std::unique_lock lock(mutex_);
  drained_.wait(lock, [&] { return items_.empty() && !busy_; });
  if (!stats_.error.empty()) return;
  try {
    writer_.flush();
  } catch (const std::exception& e) {
    stats_.error = e.what();
  }
}

void WriteQueue::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && !thread_.joinable()) return;
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

QueueStats WriteQueue::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace bcnav::tools::record
