#include "firmware_like/nn/model.hpp"

#include <stdexcept>

namespace bcnav::fw::nn {

namespace {

void check_batch(std::size_t bytes, std::size_t targets, int n, std::size_t input, int out,
                 int capacity) {
  if (n < 1 || n > capacity || bytes != input * static_cast<std::size_t>(n) ||
      targets != static_cast<std::size_t>(out) * static_cast<std::size_t>(n)) {
    throw std::invalid_argument("nn::Model::train_batch: " + std::to_string(n) + " samples with " +
                                std::to_string(bytes) + " image bytes and " +
                                std::to_string(targets) + " targets (the network takes " +
                                std::to_string(input) + " bytes and " + std::to_string(out) +
                                " targets per sample, up to " + std::to_string(capacity) + ")");
  }
}

class ConvModel final : public Model {
 public:
  ConvModel(const ConvNetArch& arch, const ConvNetOptions& options) : net_(arch, options) {}

  std::string describe() const override { return nn::describe(net_.arch()); }
  int input_width() const override { return net_.arch().in; }
  int input_height() const override { return net_.arch().in; }
  int outputs() const override { return net_.arch().out; }
  bool same_shape(const Model& other) const override {
    const auto* c = dynamic_cast<const ConvModel*>(&other);
    return c != nullptr && c->net_.arch() == net_.arch();
  }
  void forward(std::span<const std::uint8_t> rgb, std::span<float> out) override {
    net_.forward(rgb, out);
  }
  void forward_int8(std::span<const std::uint8_t> rgb, std::span<float> out) override {
    net_.forward_int8(rgb, out);
  }
  // One sample: a batch of one (the sample's loss before the update).
  float train(std::span<const std::uint8_t> rgb, std::span<const float> target) override {
    return net_.train_batch(rgb, target, 1);
  }
  int batch_capacity() const override { return net_.options().batch; }
  float train_batch(std::span<const std::uint8_t> rgb, std::span<const float> target,
                    int n) override {
    return net_.train_batch(rgb, target, n);
  }
  void refresh_int8() override { net_.refresh_int8(); }
  bool copy_weights_from(const Model& other) override {
    const auto* c = dynamic_cast<const ConvModel*>(&other);
    return c != nullptr && net_.copy_weights_from(c->net_);
  }
  std::optional<WeightsError> save(const std::string& path) const override {
    return net_.save(path);
  }
  std::optional<WeightsError> load(const std::string& path) override { return net_.load(path); }
  std::uint64_t train_steps() const override { return net_.train_steps(); }
  Isa isa() const override { return net_.isa(); }
  int threads() const override { return 1; }

 private:
  ConvNet net_;
};

template <Arch A>
class ModelOf final : public Model {
 public:
  explicit ModelOf(const NetworkOptions& options) : net_(options) {}

  std::string describe() const override { return nn::describe(kArch); }
  int input_width() const override { return A.in_w; }
  int input_height() const override { return A.in_h; }
  int outputs() const override { return A.out; }
  bool same_shape(const Model& other) const override {
    return dynamic_cast<const ModelOf*>(&other) != nullptr;
  }
  void forward(std::span<const std::uint8_t> rgb, std::span<float> out) override {
    net_.forward(rgb, out);
  }
  void forward_int8(std::span<const std::uint8_t> rgb, std::span<float> out) override {
    net_.forward_int8(rgb, out);
  }
  float train(std::span<const std::uint8_t> rgb, std::span<const float> target) override {
    return net_.train(rgb, target);
  }
  int batch_capacity() const override { return 256; }
  float train_batch(std::span<const std::uint8_t> rgb, std::span<const float> target,
                    int n) override {
    check_batch(rgb.size(), target.size(), n, input_size(), A.out, 256);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      sum += net_.train_step(rgb.subspan(std::size_t(i) * input_size(), input_size()),
                             target.subspan(std::size_t(i) * A.out, A.out));
    }
    return static_cast<float>(sum / n);
  }
  void refresh_int8() override { net_.refresh_int8(); }
  bool copy_weights_from(const Model& other) override {
    const auto* same = dynamic_cast<const ModelOf*>(&other);
    if (same == nullptr) return false;
    net_.copy_weights_from(same->net_);
    return true;
  }
  std::optional<WeightsError> save(const std::string& path) const override {
    return net_.save(path);
  }
  std::optional<WeightsError> load(const std::string& path) override { return net_.load(path); }
  std::uint64_t train_steps() const override { return net_.train_steps(); }
  Isa isa() const override { return net_.isa(); }
  int threads() const override { return net_.threads(); }

 private:
  static constexpr Arch kArch = A;
  Network<A> net_;
};

template <Arch P8, Arch P12, Arch P24>
std::unique_ptr<Model> by_outputs(int outputs, const NetworkOptions& options) {
  switch (outputs) {
    case 8:
      return std::make_unique<ModelOf<P8>>(options);
    case 12:
      return std::make_unique<ModelOf<P12>>(options);
    case 24:
      return std::make_unique<ModelOf<P24>>(options);
    default:
      throw std::invalid_argument("no built-in network has " + std::to_string(outputs) +
                                  " outputs (8, 12 or 24)");
  }
}

}  // namespace

const char* to_string(Shape shape) {
  switch (shape) {
    case Shape::kPaper:
      return "paper";
    case Shape::kAuthors:
      return "authors";
    case Shape::kSmall:
      return "small";
    case Shape::kConv:
      return "conv";
  }
  return "?";
}

std::optional<Shape> parse_shape(std::string_view text) {
  if (text == "paper") return Shape::kPaper;
  if (text == "authors") return Shape::kAuthors;
  if (text == "small") return Shape::kSmall;
  if (text == "conv") return Shape::kConv;
  return std::nullopt;
}

std::unique_ptr<Model> make_model(Shape shape, int outputs, const ModelOptions& all) {
  const NetworkOptions& options = all.network;
  switch (shape) {
    case Shape::kConv: {
      if (outputs != 8 && outputs != 12 && outputs != 24) {
        throw std::invalid_argument("no built-in network has " + std::to_string(outputs) +
                                    " outputs (8, 12 or 24)");
      }
      ConvNetOptions co = all.conv;
      co.seed = options.seed;
      co.isa = options.isa;
      return std::make_unique<ConvModel>(conv_arch(outputs, all.conv_input), co);
    }
    case Shape::kPaper:
      return by_outputs<paper_arch(8), paper_arch(12), paper_arch(24)>(outputs, options);
    case Shape::kAuthors:
      return by_outputs<authors_arch(8), authors_arch(12), authors_arch(24)>(outputs, options);
    case Shape::kSmall:
      return by_outputs<small_arch(8), small_arch(12), small_arch(24)>(outputs, options);
  }
  throw std::invalid_argument("unknown network shape");
}

std::string describe(const Arch& a) {
  for (int d : {8, 12, 24}) {
    if (a == paper_arch(d)) return "paper_arch(" + std::to_string(d) + ")";
    if (a == authors_arch(d)) return "authors_arch(" + std::to_string(d) + ")";
    if (a == small_arch(d)) return "small_arch(" + std::to_string(d) + ")";
  }
  return "arch(" + std::to_string(a.in_h) + "x" + std::to_string(a.in_w) + ", conv " +
         std::to_string(a.conv1) + "/" + std::to_string(a.conv2) + ", dense " +
         std::to_string(a.dense) + ", out " + std::to_string(a.out) + ")";
}

}  // namespace bcnav::fw::nn
