// Inline part of outline.hpp: the proximity query runs inside the physics force element, once
// per integrator stage, so it is a template the compiler can inline into it.
#pragma once

#include <algorithm>
#include <cmath>

namespace bcnav::sim {

template <class Fn>
void for_each_within(const Outline& outline, const Eigen::Vector2d& p, double radius, Fn&& fn) {
  for (const OutlineSegment& s : outline.segments) {
    const Eigen::Vector2d ab = s.b - s.a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - s.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = s.a + t * ab;
    const Eigen::Vector2d d = p - q;
    const double dist = d.norm();
    if (dist >= radius) continue;
    Proximity prox;
    prox.distance = dist;
    prox.point = q;
    // At the exact segment the side is ambiguous; use the segment's left normal.
    prox.normal = dist > 1e-12 ? Eigen::Vector2d(d / dist)
                               : Eigen::Vector2d(Eigen::Vector2d(-ab.y(), ab.x()).normalized());
    prox.surface_id = s.surface_id;
    fn(prox);
  }
  for (const OutlineCircle& c : outline.circles) {
    const Eigen::Vector2d d = p - c.center;
    const double center_dist = d.norm();
    const double dist = std::max(0.0, center_dist - c.radius);
    if (dist >= radius) continue;
    Proximity prox;
    prox.distance = dist;
    prox.normal = center_dist > 1e-12 ? Eigen::Vector2d(d / center_dist) : Eigen::Vector2d(1, 0);
    prox.point = c.center + c.radius * prox.normal;
    prox.surface_id = c.surface_id;
    fn(prox);
  }
}

}  // namespace bcnav::sim
