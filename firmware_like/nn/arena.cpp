#include "firmware_like/nn/arena.hpp"

#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace bcnav::fw::nn {

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;
}

Arena::Arena(std::size_t bytes) : capacity_((bytes + kHugePage - 1) / kHugePage * kHugePage) {
  void* p = std::aligned_alloc(kHugePage, capacity_ == 0 ? kHugePage : capacity_);
  if (p == nullptr) throw std::bad_alloc();
  base_ = static_cast<std::byte*>(p);
#if defined(__linux__)
  // A hint only: the dense layer sweeps 16-64 MB per pass, and 2 MiB pages spare it most TLB
  // misses. Without transparent huge pages this is a no-op.
  (void)madvise(base_, capacity_, MADV_HUGEPAGE);
#endif
  std::memset(base_, 0, capacity_);
}

Arena::~Arena() {
  std::free(base_);
}

std::byte* Arena::take_bytes(std::size_t bytes) {
  const std::size_t padded = (bytes + kAlign - 1) / kAlign * kAlign;
  if (used_ + padded > capacity_) {
    throw std::length_error("nn::Arena: " + std::to_string(used_ + padded) +
                            " bytes needed, capacity " + std::to_string(capacity_));
  }
  std::byte* p = base_ + used_;
  used_ += padded;
  return p;
}

}  // namespace bcnav::fw::nn
