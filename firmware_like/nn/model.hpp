// One network behind a run-time interface. Network<Arch> is a template over a compile-time
// architecture, which is what lets it size everything up front; the controller chooses the
// architecture from its command line, so it holds a Model and make_model() maps the choice
// onto the nine built-in instantiations. Every call forwards to Network<A> and allocates
// nothing (copy_weights_from checks the other model's type with a dynamic_cast).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "nn/arch.hpp"
#include "nn/network.hpp"

namespace bcnav::fw::nn {

// The layer shapes of the built-in configurations (arch.hpp).
enum class Shape : std::uint8_t { kPaper, kAuthors, kSmall };
const char* to_string(Shape shape);
std::optional<Shape> parse_shape(std::string_view text);

class Model {
 public:
  virtual ~Model() = default;

  virtual const Arch& arch() const = 0;
  virtual void forward(std::span<const std::uint8_t> rgb, std::span<float> out) = 0;
  virtual void forward_int8(std::span<const std::uint8_t> rgb, std::span<float> out) = 0;
  virtual float train(std::span<const std::uint8_t> rgb, std::span<const float> target) = 0;
  virtual void refresh_int8() = 0;
  // Same architecture only (checked; false and nothing copied otherwise).
  virtual bool copy_weights_from(const Model& other) = 0;
  virtual std::optional<WeightsError> save(const std::string& path) const = 0;
  virtual std::optional<WeightsError> load(const std::string& path) = 0;
  virtual std::uint64_t train_steps() const = 0;
  virtual Isa isa() const = 0;
  virtual int threads() const = 0;
};

// The built-in network of `shape` with `outputs` cells (8, 12 or 24). Throws
// std::invalid_argument for any other count.
std::unique_ptr<Model> make_model(Shape shape, int outputs, const NetworkOptions& options);

// "paper_arch(8)" etc.
std::string describe(const Arch& arch);

}  // namespace bcnav::fw::nn
