#include "sim_backend/world/outline.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace bcnav::sim {

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Ray/segment intersection: origin + t*dir = a + s*(b-a), 0 < t <= max_range, 0 <= s <= 1.
bool intersect_segment(const OutlineSegment& seg, const Eigen::Vector2d& origin,
                       const Eigen::Vector2d& dir, double max_range, RayHit& hit) {
  const Eigen::Vector2d e = seg.b - seg.a;
  const double denom = cross(dir, e);
  if (std::abs(denom) < 1e-12) return false;  // parallel: grazing rays see no area
  const Eigen::Vector2d w = seg.a - origin;
  const double t = cross(w, e) / denom;
  const double s = cross(w, dir) / denom;
  // The segment's ends get a tolerance of 1e-9 of its length: a ray aimed at a corner where
  // two walls meet must hit one of them, even when rounding puts the crossing a hair outside
  // both (s = -1e-17 on one, 1 + 1e-17 on the other).
  constexpr double kEndTol = 1e-9;
  if (t <= 1e-9 || t > max_range || s < -kEndTol || s > 1.0 + kEndTol) return false;
  const double len = e.norm();
  Eigen::Vector2d n(-e.y() / len, e.x() / len);
  if (n.dot(dir) > 0.0) n = -n;
  hit.distance = t;
  hit.point = origin + t * dir;
  hit.normal = n;
  hit.surface_id = seg.surface_id;
  hit.texture = seg.texture;
  hit.u_m = seg.u_offset_m + std::clamp(s, 0.0, 1.0) * len;
  hit.height = seg.height;
  return true;
}

// Ray/circle intersections (entry and, for the camera, exit), 0 < t <= max_range.
int intersect_circle(const OutlineCircle& c, const Eigen::Vector2d& origin,
                     const Eigen::Vector2d& dir, double max_range, std::array<RayHit, 2>& out) {
  const Eigen::Vector2d oc = origin - c.center;
  const double b = oc.dot(dir);
  const double cc = oc.squaredNorm() - c.radius * c.radius;
  const double disc = b * b - cc;
  if (disc <= 0.0) return 0;
  const double sq = std::sqrt(disc);
  int n = 0;
  for (double t : {-b - sq, -b + sq}) {
    if (t <= 1e-9 || t > max_range) continue;
    RayHit& hit = out[static_cast<std::size_t>(n++)];
    hit.distance = t;
    hit.point = origin + t * dir;
    Eigen::Vector2d normal = (hit.point - c.center) / c.radius;
    if (normal.dot(dir) > 0.0) normal = -normal;  // the exit seen from inside
    hit.normal = normal;
    hit.surface_id = c.surface_id;
    hit.texture = c.texture;
    const Eigen::Vector2d r = hit.point - c.center;
    hit.u_m = (std::atan2(r.y(), r.x()) + M_PI) * c.radius;
    hit.height = c.height;
  }
  return n;
}

}  // namespace

Outline make_outline(const World& world) {
  Outline out;
  for (std::size_t i = 0; i < world.walls.size(); ++i) {
    const Wall& w = world.walls[i];
    out.segments.push_back(
        {w.a, w.b, w.height, SurfaceIds::wall(i), w.texture, 0.0, /*solid=*/false});
  }
  for (std::size_t i = 0; i < world.boxes.size(); ++i) {
    const Box& b = world.boxes[i];
    const Eigen::Vector2d ax(std::cos(b.yaw), std::sin(b.yaw));
    const Eigen::Vector2d ay(-ax.y(), ax.x());
    const Eigen::Vector2d hx = 0.5 * b.size.x() * ax;
    const Eigen::Vector2d hy = 0.5 * b.size.y() * ay;
    // Counter-clockwise corners, so the texture runs continuously around the box.
    const std::array<Eigen::Vector2d, 4> c{b.center - hx - hy, b.center + hx - hy,
                                           b.center + hx + hy, b.center - hx + hy};
    double u = 0.0;
    for (std::size_t k = 0; k < 4; ++k) {
      const Eigen::Vector2d& a = c[k];
      const Eigen::Vector2d& e = c[(k + 1) % 4];
      out.segments.push_back({a, e, b.height, SurfaceIds::box(world, i), b.texture, u, true});
      u += (e - a).norm();
    }
  }
  for (std::size_t i = 0; i < world.cylinders.size(); ++i) {
    const Cylinder& cy = world.cylinders[i];
    out.circles.push_back(
        {cy.center, cy.radius, cy.height, SurfaceIds::cylinder(world, i), cy.texture});
  }
  return out;
}

std::optional<RayHit> cast_ray(const Outline& outline, const Eigen::Vector2d& origin,
                               const Eigen::Vector2d& dir, double max_range, double min_height) {
  std::optional<RayHit> best;
  double limit = max_range;
  RayHit hit;
  for (const OutlineSegment& s : outline.segments) {
    if (s.height < min_height) continue;
    if (intersect_segment(s, origin, dir, limit, hit)) {
      limit = hit.distance;
      best = hit;
    }
  }
  std::array<RayHit, 2> ch;
  for (const OutlineCircle& c : outline.circles) {
    if (c.height < min_height) continue;
    if (intersect_circle(c, origin, dir, limit, ch) > 0) {
      limit = ch[0].distance;
      best = ch[0];
    }
  }
  return best;
}

void cast_ray_all(const Outline& outline, const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                  double max_range, std::vector<RayHit>& hits) {
  hits.clear();
  RayHit hit;
  for (const OutlineSegment& s : outline.segments) {
    if (intersect_segment(s, origin, dir, max_range, hit)) hits.push_back(hit);
  }
  std::array<RayHit, 2> ch;
  for (const OutlineCircle& c : outline.circles) {
    const int n = intersect_circle(c, origin, dir, max_range, ch);
    for (int k = 0; k < n; ++k) hits.push_back(ch[static_cast<std::size_t>(k)]);
  }
  std::sort(hits.begin(), hits.end(),
            [](const RayHit& a, const RayHit& b) { return a.distance < b.distance; });
}

}  // namespace bcnav::sim
