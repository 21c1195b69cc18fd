// bcnav-bench-peer-opencv: the paper's network in OpenCV dnn (DNN_BACKEND_OPENCV,
// DNN_TARGET_CPU, one thread), built layer by layer with random weights; times the forward
// pass. Built only with -DBCNAV_PEERS=ON; bcnav-bench nn runs it as a child process.
//
//   bcnav-bench-peer-opencv [--reps N] [--warmup N] [--out D]
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>
#include <string>

#include "tools/bench/nn/peer_common.hpp"

namespace {

using bcnav::tools::bench::peer::Shape;

cv::Mat random_blob(const std::vector<int>& dims, float scale, cv::RNG& rng) {
  cv::Mat m(static_cast<int>(dims.size()), dims.data(), CV_32F);
  rng.fill(m, cv::RNG::UNIFORM, -scale, scale);
  return m;
}

void add_conv(cv::dnn::Net& net, const std::string& name, int in_c, int out_c, cv::RNG& rng) {
  cv::dnn::LayerParams p;
  p.name = name;
  p.type = "Convolution";
  p.set("kernel_size", 3);
  p.set("num_output", out_c);
  p.set("stride", 1);
  p.set("pad", 0);
  p.set("bias_term", true);
  const float glorot = std::sqrt(6.0f / float(9 * (in_c + out_c)));
  p.blobs.push_back(random_blob({out_c, in_c, 3, 3}, glorot, rng));  // OIHW
  p.blobs.push_back(random_blob({1, out_c}, 0.01f, rng));
  net.addLayerToPrev(p.name, p.type, p);
}

void add_simple(cv::dnn::Net& net, const std::string& name, const std::string& type) {
  cv::dnn::LayerParams p;
  p.name = name;
  p.type = type;
  net.addLayerToPrev(p.name, p.type, p);
}

void add_pool(cv::dnn::Net& net, const std::string& name) {
  cv::dnn::LayerParams p;
  p.name = name;
  p.type = "Pooling";
  p.set("pool", "max");
  p.set("kernel_size", 2);
  p.set("stride", 2);
  p.set("ceil_mode", false);  // floor, as the network: 125 -> 62
  net.addLayerToPrev(p.name, p.type, p);
}

void add_dense(cv::dnn::Net& net, const std::string& name, int in, int out, cv::RNG& rng) {
  cv::dnn::LayerParams p;
  p.name = name;
  p.type = "InnerProduct";
  p.set("num_output", out);
  p.set("bias_term", true);
  p.set("axis", 1);
  const float glorot = std::sqrt(6.0f / float(in + out));
  p.blobs.push_back(random_blob({out, in}, glorot, rng));
  p.blobs.push_back(random_blob({1, out}, 0.01f, rng));
  net.addLayerToPrev(p.name, p.type, p);
}

}  // namespace

int main(int argc, char** argv) {
  namespace pr = bcnav::tools::bench::peer;
  const int reps = pr::arg_int(argc, argv, "--reps", 20);
  const int warmup = pr::arg_int(argc, argv, "--warmup", 3);
  Shape s;
  s.out = pr::arg_int(argc, argv, "--out", 8);

  cv::setNumThreads(1);
  cv::RNG rng(1);
  cv::dnn::Net net;
  add_conv(net, "conv1", s.in_c, s.conv1, rng);
  add_simple(net, "relu1", "ReLU");
  add_pool(net, "pool1");
  add_conv(net, "conv2", s.conv1, s.conv2, rng);
  add_simple(net, "relu2", "ReLU");
  add_pool(net, "pool2");
  add_simple(net, "flatten", "Flatten");
  add_dense(net, "dense1", s.flat(), s.dense, rng);
  add_simple(net, "relu3", "ReLU");
  add_dense(net, "dense2", s.dense, s.out, rng);
  add_simple(net, "sigmoid", "Sigmoid");
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);

  cv::Mat input = random_blob({1, s.in_c, s.in_h, s.in_w}, 1.0f, rng);  // NCHW
  cv::Mat out;
  auto forward = [&] {
    net.setInput(input);
    out = net.forward();
  };
  forward();
  if (out.total() != std::size_t(s.out)) {
    std::fprintf(stderr, "peer-opencv: output has %zu values, expected %d\n", out.total(), s.out);
    return 1;
  }
  pr::emit("framework", std::string("opencv-dnn ") + CV_VERSION);
  pr::emit("threads", std::to_string(cv::getNumThreads()));
  pr::emit("forward_ms", pr::time_ms(warmup, reps, forward));
  pr::emit_environment();
  return 0;
}
