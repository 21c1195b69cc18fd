// One block of memory reserved at start-up and carved into a network's buffers.
//
// The block is zeroed when it is made, so every page is touched (and, where the OS offers
// transparent huge pages, backed by them) before the first forward pass: a later first touch
// costs a page fault per 4 KiB, which on a virtual machine is ~10 us. take() only hands out
// pieces; nothing is ever freed before the arena goes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>

namespace bcnav::fw::nn {

class Arena {
 public:
  static constexpr std::size_t kAlign = 64;

  explicit Arena(std::size_t bytes);
  ~Arena();
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  // The next n elements of T, 64-byte aligned. Throws std::length_error if the arena was sized
  // too small (a programming error, caught the first time the network is constructed).
  template <class T>
  T* take(std::size_t n) {
    return reinterpret_cast<T*>(take_bytes(n * sizeof(T)));
  }
  std::span<std::byte> take_span(std::size_t bytes) { return {take_bytes(bytes), bytes}; }

  std::size_t capacity() const { return capacity_; }
  std::size_t used() const { return used_; }

  // Bytes take() needs for n elements of T, alignment padding included: for sizing.
  template <class T>
  static constexpr std::size_t bytes_for(std::size_t n) {
    return (n * sizeof(T) + kAlign - 1) / kAlign * kAlign;
  }

 private:
  std::byte* take_bytes(std::size_t bytes);

  std::byte* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t used_ = 0;
};

}  // namespace bcnav::fw::nn
