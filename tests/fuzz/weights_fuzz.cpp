// libFuzzer entry point for the weights-file loaders of firmware_like/nn: the first byte picks
// the paper's network's file (weights_file.hpp) or the ConvNet's (convnet/convnet_weights.hpp),
// the rest is the file. It is written to a memory file and read as the controller reads
// --weights: the architecture it holds, then a load into a network of the fuzzed architecture
// (weights_fuzz.hpp). Every outcome must be a load with finite values or a WeightsError that
// names the file and leaves the destination untouched; a crash, a sanitizer report, an
// exception or a broken invariant is a bug.
//
// Built with clang into weights_libfuzzer (tests/fuzz/CMakeLists.txt), the loaders' sources
// compiled in.
#include "tests/fuzz/weights_fuzz.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "firmware_like/nn/convnet/convnet_weights.hpp"
#include "firmware_like/nn/weights_file.hpp"

namespace {

using namespace bcnav;
using namespace bcnav::fw::nn;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "broken invariant: %s\n", what);
    std::abort();
  }
}

// One memory file for the process, rewritten for every input; its path opens like any file.
const std::string& file_with(const std::uint8_t* data, std::size_t size) {
  static const int fd = memfd_create("bcnav-weights-fuzz", 0);
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  check(fd >= 0, "memfd_create");
  check(ftruncate(fd, 0) == 0, "ftruncate");
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = pwrite(fd, data + done, size - done, static_cast<off_t>(done));
    check(n > 0, "pwrite");
    done += static_cast<std::size_t>(n);
  }
  return path;
}

constexpr float kUntouched = 1234.5f;

bool untouched(const std::vector<float>& v) {
  for (const float x : v) {
    if (x != kUntouched) return false;
  }
  return true;
}

bool finite(const std::vector<float>& v) {
  for (const float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

void paper_file(const std::string& path) {
  Arch in_file;
  if (const auto e = read_weights_arch(path, in_file)) {
    check(e->message.find(path) != std::string::npos, "a refusal names the file");
  }
  const Arch arch = test::kFuzzPaperArch;
  std::vector<float> params(ParamLayout::of(arch).total, kUntouched);
  if (const auto e = load_weights(path, arch, params)) {
    check(e->message.find(path) != std::string::npos, "a refusal names the file");
    check(untouched(params), "a refused file leaves the network untouched");
  } else {
    check(finite(params), "a loaded network is finite");
  }
}

void convnet_file(const std::string& path) {
  (void)is_convnet_file(path);
  ConvNetArch in_file;
  if (const auto e = read_convnet_arch(path, in_file)) {
    check(e->message.find(path) != std::string::npos, "a refusal names the file");
  } else {
    (void)check(in_file);  // an architecture from a file: its own check says what is wrong
  }
  const ConvNetArch arch = test::fuzz_conv_arch();
  const std::size_t block = ConvNetLayout::of(arch).total;
  const std::size_t channels = test::norm_channels(arch);
  std::vector<float> params(block, kUntouched), averaged(block, kUntouched),
      moment1(block, kUntouched), moment2(block, kUntouched);
  std::vector<float> run_mean(channels, kUntouched), run_var(channels, kUntouched),
      avg_mean(channels, kUntouched), avg_var(channels, kUntouched);
  std::uint64_t steps = 77;
  const ConvNetState state{params.data(),   averaged.data(), moment1.data(),  moment2.data(),
                           run_mean.data(), run_var.data(),  avg_mean.data(), avg_var.data(),
                           block,           channels,        &steps};
  const std::vector<const std::vector<float>*> all{&params,   &averaged, &moment1,  &moment2,
                                                   &run_mean, &run_var,  &avg_mean, &avg_var};
  if (const auto e = load_convnet(path, arch, state)) {
    check(e->message.find(path) != std::string::npos, "a refusal names the file");
    for (const auto* v : all) check(untouched(*v), "a refused file leaves the network untouched");
    check(steps == 77, "a refused file leaves the step count");
  } else {
    for (const auto* v : all) check(finite(*v), "a loaded network is finite");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool convnet = (data[0] & 1) != 0;
  const std::string& path = file_with(data + 1, size - 1);
  if (convnet) {
    convnet_file(path);
  } else {
    paper_file(path);
  }
  return 0;
}
