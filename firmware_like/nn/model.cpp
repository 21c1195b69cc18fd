#include "nn/model.hpp"

#include <stdexcept>

namespace bcnav::fw::nn {

namespace {

template <Arch A>
class ModelOf final : public Model {
 public:
  explicit ModelOf(const NetworkOptions& options) : net_(options) {}

  const Arch& arch() const override { return kArch; }
  void forward(std::span<const std::uint8_t> rgb, std::span<float> out) override {
    net_.forward(rgb, out);
  }
  void forward_int8(std::span<const std::uint8_t> rgb, std::span<float> out) override {
    net_.forward_int8(rgb, out);
  }
  float train(std::span<const std::uint8_t> rgb, std::span<const float> target) override {
    return net_.train(rgb, target);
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
  }
  return "?";
}

std::optional<Shape> parse_shape(std::string_view text) {
  if (text == "paper") return Shape::kPaper;
  if (text == "authors") return Shape::kAuthors;
  if (text == "small") return Shape::kSmall;
  return std::nullopt;
}

std::unique_ptr<Model> make_model(Shape shape, int outputs, const NetworkOptions& options) {
  switch (shape) {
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
