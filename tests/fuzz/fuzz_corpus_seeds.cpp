// Writes the seed corpora of weights_libfuzzer and dds_samples_libfuzzer that are committed in
// tests/fuzz/corpus/ (small valid inputs: a weights file of each kind, a sample of each wire
// type), so they can be made again when a format changes:
//   build/bin/bcnav_fuzz_corpus_seeds tests/fuzz/corpus
// Each file is the fuzzer's input: a selector byte (weights: 0 the paper's network, 1 the
// ConvNet; samples: the type, as dds_samples_fuzz.cpp numbers them), then the bytes.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/ContactPubSubTypes.h"
#include "bcnav_msgs/ControllerStatusPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "firmware_like/nn/convnet/convnet_weights.hpp"
#include "firmware_like/nn/weights_file.hpp"
#include "tests/fuzz/weights_fuzz.hpp"

namespace {

namespace fs = std::filesystem;
using namespace bcnav;

void write(const fs::path& p, std::uint8_t selector, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.put(static_cast<char>(selector));
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + p.string());
  std::printf("%s (%zu bytes)\n", p.string().c_str(), bytes.size() + 1);
}

std::vector<std::uint8_t> read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void weights(const fs::path& dir) {
  using namespace fw::nn;
  fs::create_directories(dir);
  const fs::path tmp = dir / "tmp.bcnw";
  {
    const Arch a = test::kFuzzPaperArch;
    std::vector<float> p(ParamLayout::of(a).total, 0.0f);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = 0.01f * static_cast<float>(i % 13);
    if (auto e = save_weights(tmp.string(), a, p)) throw std::runtime_error(e->message);
    write(dir / "paper_valid", 0, read(tmp));
  }
  {
    const ConvNetArch a = test::fuzz_conv_arch();
    const std::size_t block = ConvNetLayout::of(a).total;
    const std::size_t channels = test::norm_channels(a);
    std::vector<float> b1(block, 0.1f), b2(block, 0.2f), b3(block, 0.3f), b4(block, 0.4f);
    std::vector<float> c1(channels, 0.0f), c2(channels, 1.0f), c3(channels, 0.0f),
        c4(channels, 1.0f);
    std::uint64_t steps = 5;
    const ConvNetState s{b1.data(), b2.data(), b3.data(), b4.data(), c1.data(), c2.data(),
                         c3.data(), c4.data(), block,     channels,  &steps};
    if (auto e = save_convnet(tmp.string(), a, s)) throw std::runtime_error(e->message);
    write(dir / "convnet_valid", 1, read(tmp));
  }
  fs::remove(tmp);
}

template <class PubSub, class T>
void sample(const fs::path& p, std::uint8_t selector, T& m) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  if (!type.serialize(&m, &payload)) throw std::runtime_error("cannot serialize " + p.string());
  write(p, selector, std::vector<std::uint8_t>(payload.data, payload.data + payload.length));
}

void samples(const fs::path& dir) {
  fs::create_directories(dir);
  {
    msg::LaserScan m;
    m.header().stamp_ns(50'000'000);
    m.header().seq(1);
    m.angle_increment_rad(0.2618f);
    m.range_min_m(0.05f);
    m.range_max_m(10.0f);
    m.count(24);
    for (int i = 0; i < 24; ++i)
      m.ranges_m()[static_cast<std::size_t>(i)] = 1.0f + 0.1f * static_cast<float>(i);
    sample<msg::LaserScanPubSubType>(dir / "laser_scan", 0, m);
  }
  {
    static msg::CameraFrame m;  // the pixel array is fixed: 192 KiB, mostly zeros
    m.header().seq(1);
    m.width(4);
    m.height(2);
    m.step_bytes(12);
    m.encoding(msg::ENCODING_RGB8);
    m.hfov_rad(0.977f);
    sample<msg::CameraFramePubSubType>(dir / "camera_frame", 1, m);
  }
  {
    msg::Pose2D m;
    m.header().seq(3);
    m.x_m(1.5);
    m.y_m(-2.0);
    m.yaw_rad(0.5);
    sample<msg::Pose2DPubSubType>(dir / "pose", 2, m);
  }
  {
    msg::Contact m;
    m.header().seq(4);
    m.normal_x(1.0);
    m.surface_id(2);
    m.contacts_total(1);
    m.phase(msg::CONTACT_BEGIN);
    sample<msg::ContactPubSubType>(dir / "contact", 3, m);
  }
  {
    msg::SimTick m;
    m.tick(7);
    m.period_ns(50'000'000);
    m.clock_mode(msg::CLOCK_MODE_LOCKSTEP);
    sample<msg::SimTickPubSubType>(dir / "sim_tick", 4, m);
  }
  {
    msg::DriveCommand m;
    m.header().seq(9);
    m.answers_tick(7);
    m.session(42);
    m.linear_mps(0.3);
    m.angular_rps(-0.2);
    sample<msg::DriveCommandPubSubType>(dir / "drive_command", 5, m);
  }
  {
    msg::Activations m;
    m.count(8);
    m.loss(0.25f);
    sample<msg::ActivationsPubSubType>(dir / "activations", 6, m);
  }
  {
    msg::ControllerStatus m;
    m.mode("train-laser");
    m.failsafe_reason("scanner: stale");
    m.ticks(100);
    sample<msg::ControllerStatusPubSubType>(dir / "controller_status", 7, m);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR (tests/fuzz/corpus)\n", argv[0]);
    return 2;
  }
  try {
    weights(fs::path(argv[1]) / "weights");
    samples(fs::path(argv[1]) / "dds_samples");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav_fuzz_corpus_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
