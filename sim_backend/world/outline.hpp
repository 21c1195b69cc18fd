// The world's obstacles flattened to 2D outlines: the one geometry that the laser, the camera
// and the contact model all query. Walls and box sides become segments; cylinders stay
// circles. Each primitive keeps its height, so a low box is hit only by rays below its top.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "sim_backend/world/world.hpp"

namespace bcnav::sim {

struct OutlineSegment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
  double height = 0.0;
  std::uint32_t surface_id = 0;  // SurfaceIds numbering
  TextureId texture = 0;
  double u_offset_m = 0.0;  // texture coordinate at `a` (box sides continue around the box)
  bool solid = false;       // side of a box (has a top face) rather than a free-standing wall
};

struct OutlineCircle {
  Eigen::Vector2d center;
  double radius = 0.0;
  double height = 0.0;
  std::uint32_t surface_id = 0;
  TextureId texture = 0;
};

struct Outline {
  std::vector<OutlineSegment> segments;
  std::vector<OutlineCircle> circles;
};

Outline make_outline(const World& world);

struct RayHit {
  double distance = 0.0;  // along the (unit) direction
  Eigen::Vector2d point;
  Eigen::Vector2d normal;  // unit, facing the ray origin
  std::uint32_t surface_id = 0;
  TextureId texture = 0;
  double u_m = 0.0;     // texture coordinate along the surface at the hit
  double height = 0.0;  // height of the primitive hit
};

// First intersection of the ray origin + t * dir (dir unit length), 0 < t <= max_range, with a
// primitive at least `min_height` tall (a laser at height h ignores obstacles lower than h).
std::optional<RayHit> cast_ray(const Outline& outline, const Eigen::Vector2d& origin,
                               const Eigen::Vector2d& dir, double max_range,
                               double min_height = 0.0);

// Every intersection along the ray up to max_range, nearest first, appended to `hits` (which is
// cleared first). The camera uses this to see over low obstacles.
void cast_ray_all(const Outline& outline, const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                  double max_range, std::vector<RayHit>& hits);

struct Proximity {
  double distance = 0.0;   // from the query point to the closest point of the primitive
  Eigen::Vector2d point;   // closest point on the primitive
  Eigen::Vector2d normal;  // unit, from the primitive towards the query point
  std::uint32_t surface_id = 0;
};

// Calls fn(const Proximity&) for every primitive whose closest point lies within `radius` of p.
template <class Fn>
void for_each_within(const Outline& outline, const Eigen::Vector2d& p, double radius, Fn&& fn);

}  // namespace bcnav::sim

#include "sim_backend/world/outline_inl.hpp"
