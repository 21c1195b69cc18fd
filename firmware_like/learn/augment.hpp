// Data augmentation for the online learner: each replayed sample is shown to the CNN as a
// random variant of itself (mirrored, re-lit, re-coloured, noisy), so a few thousand stored
// frames act like many more and the network cannot key on one world's exact colours.
//
// One augmentation of a w x h RGB8 image (HWC, rows packed) is, in this order:
//   1. geometry: a horizontal flip, with the cells mirrored to match (boundary cell t looks
//      along t * 2*pi/d counter-clockwise from ahead, so a mirror maps it to cell (d - t) mod d
//      exactly). Pose-derived cells (grid, head direction) cannot be mirrored: the caller
//      passes mirror_ok = false and no flip happens;
//   2. colour, per pixel x (R, G, B as 0..255 floats): y = f M x + 255 ((1 - f) m + b), where
//      M = Gray * Hue * Saturation * Permutation is the 3x3 colour matrix (the channel
//      permutation acts first), f the contrast factor, m the mean luminance (0..1) of M x over
//      the image, b the brightness offset - contrast and brightness folded into one affine map;
//   3. gamma: y is rounded and clamped to a level 0..255 and replaced by 255 (level/255)^g, from
//      a 256-entry table made per image;
//   4. additive noise, independent per channel value; then rounding and clamping to 0..255.
// Luminance is Rec. 601: Y = 0.299 R + 0.587 G + 0.114 B.
//
// The random draws, each made only when its field is non-zero, in this order:
//   flip            uniform01() < flip (only drawn when mirror_ok)
//   channel_shuffle uniform01() < p, then one of the 5 permutations other than the identity
//   saturation      factor 1 + uniform(s): blends with the gray image (0 = gray, 1 = unchanged)
//   hue             angle uniform(hue) * pi, rotation about the gray axis (1,1,1); a positive
//                   angle turns red towards green (R -> G -> B -> R)
//   grayscale       uniform01() < p: every channel becomes Y
//   contrast        factor f = 1 + uniform(c) around the mean luminance m
//   brightness      offset b = uniform(b) (fraction of 255)
//   gamma           g = exp(uniform(gamma)); g > 1 darkens mid-tones, g < 1 brightens them
//   noise           per channel value, sigma * 255 * z, where z is a sum of four uniform 4-bit
//                   numbers (Irwin-Hall, n = 4) centred and scaled to unit variance: four values
//                   per 64-bit draw, bell-shaped (68 % within one sigma), in steps of
//                   sigma / 9.2, tails cut at +-3.25 sigma. Not Box-Muller: a logarithm, square
//                   root and cosine per value would cost more than all the rest together.
// The generator is consumed in exactly this order (then the noise, row by row), so a seed gives
// the same bytes run after run; across machines too, up to last-bit differences of the maths
// library's exp, log, sin and cos (the loops have no floating-point reductions, and
// augment.cpp is compiled with -ffp-contract=off, so no FMA changes a rounding).
//
// Cost, 64x64 on the shared 2-core development machine under load: about 25 us with the
// "default" preset (16 us without its noise), so 32 samples take about 0.8 ms; a flip alone
// 4 us. Nothing here allocates.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "firmware_like/nn/rng.hpp"

namespace bcnav::fw::learn {

// Fractions are of full scale (255); probabilities and ranges are per image.
struct AugmentConfig {
  float flip = 0.5f;        // probability of a horizontal flip (cells mirrored; none if !mirror_ok)
  float brightness = 0.0f;  // add a uniform offset in [-b, b]
  float contrast = 0.0f;    // scale around the mean luminance by a factor uniform in [1-c, 1+c]
  float gamma = 0.0f;       // pixel^g with log(g) uniform in [-gamma, gamma] (on [0,1] values)
  float saturation = 0.0f;  // blend with gray: factor uniform in [1-s, 1+s] (0 gray, 1 unchanged)
  float hue = 0.0f;         // rotate about the gray axis by an angle uniform in [-hue, hue] * pi
  float channel_shuffle = 0.0f;  // probability of a random permutation of R, G, B
  float grayscale = 0.0f;        // probability of replacing the image by its luminance
  float noise = 0.0f;            // standard deviation of additive near-Gaussian pixel noise
  bool any() const;              // true when any augmentation can change an image
};

// The "default" preset of parse_augment: mild, photometric mostly, no channel shuffle (the
// worlds' colours carry meaning): flip 0.5, brightness 0.2, contrast 0.2, gamma 0.2,
// saturation 0.3, hue 0.05 (+-9 degrees), grayscale 0.05, noise 0.02 (about 5 levels).
AugmentConfig default_augment();

// The valid range of every field, checked by parse_augment and augment: the probabilities
// (flip, channel_shuffle, grayscale) and brightness, contrast, saturation, hue in [0, 1];
// gamma in [0, 3]; noise in [0, 0.25]. nullopt when all fields are valid, else "augment:
// <key>=<value> is out of range [lo, hi]".
std::optional<std::string> validate(const AugmentConfig& c);

// Parses "flip=0.5,brightness=0.2,contrast=0.3,..." (keys as the fields). Starts from
// AugmentConfig{} (flip 0.5, the rest off) and applies the items left to right: "none" sets
// every field to zero, "default" sets default_augment(), "key=value" sets one field (so
// "default,noise=0" is the preset without noise). Spaces around items are ignored. Returns an
// error naming the bad item - an unknown key (listing the known ones), a missing or
// non-numeric value, a value out of range, a key given twice, an empty text or item - and
// then leaves `out` unchanged; nullopt on success.
std::optional<std::string> parse_augment(std::string_view text, AugmentConfig& out);

// One line for the start-up print, in parse_augment's syntax: "none" when nothing is on, else
// flip (always, as parsing starts from flip 0.5) and the other non-zero fields, shortest
// round-trip decimals ("flip=0.5,brightness=0.2"). parse_augment(describe(c)) gives c back.
std::string describe(const AugmentConfig& c);

// One augmentation's drawn parameters (what draw_augment picked for one image).
struct AugmentParams {
  bool flip = false;
  std::array<std::uint8_t, 3> permutation{0, 1, 2};  // output channel k is input permutation[k]
  float saturation = 1.0f;                           // 0 = gray, 1 = unchanged
  float hue = 0.0f;                                  // radians about the gray axis
  bool grayscale = false;
  float contrast = 1.0f;    // factor around the mean luminance
  float brightness = 0.0f;  // offset, fraction of 255
  float gamma = 1.0f;       // exponent on [0, 1] values
  float noise = 0.0f;       // standard deviation, fraction of 255
};

// Draws one image's parameters from rng (the order is in the comment at the top).
AugmentParams draw_augment(const AugmentConfig& c, nn::Rng& rng, bool mirror_ok);

// Applies `p` to `in` (w x h x 3 packed RGB8) into `out` (same size; may be the same buffer but
// not partly overlap it), drawing the noise from rng. Throws std::invalid_argument when w or
// h < 1, w*h > 2^24, in.size() != w*h*3, out.size() != in.size() or the buffers partly overlap.
void apply_augment(const AugmentParams& p, nn::Rng& rng, int w, int h,
                   std::span<const std::uint8_t> in, std::span<std::uint8_t> out);

// Writes into out (same size as in) one random augmentation of `in` (w x h x 3 packed RGB8)
// drawn from rng, and into out_cells the cells (mirrored when flipped, else copied). in and out
// may be the same buffer, in_cells and out_cells too. No allocation. Throws
// std::invalid_argument on size mismatches (caller bugs) and on an invalid config (validate()).
void augment(const AugmentConfig& c, nn::Rng& rng, int w, int h, std::span<const std::uint8_t> in,
             std::span<std::uint8_t> out, std::span<const float> in_cells,
             std::span<float> out_cells, bool mirror_ok);

// Cell t -> (d - t) mod d, d = in.size() (cell 0, straight ahead, and for even d cell d/2,
// straight behind, stay). out may be in. Throws std::invalid_argument when the sizes differ or
// the buffers partly overlap.
void mirror_cells(std::span<const float> in, std::span<float> out);

}  // namespace bcnav::fw::learn
