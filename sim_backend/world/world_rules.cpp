// The 2 m gap and the spawn clearance rules (world_rules.hpp), over the world's outline: the
// same geometry the laser, the camera and the contact model read.
#include "sim_backend/world/world_rules.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim_backend/world/outline.hpp"

namespace bcnav::sim {

namespace {

constexpr double kTouching = 1e-6;  // metres: closer than this, two surfaces are joined

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

double point_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  if (e.squaredNorm() == 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * e)).norm();
}

// 0 when the segments cross, else their closest distance.
double segment_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double d1 = cross(b - a, c - a);
  const double d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c);
  const double d4 = cross(d - c, b - c);
  if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0) return 0.0;
  return std::min({point_segment(a, c, d), point_segment(b, c, d), point_segment(c, a, b),
                   point_segment(d, a, b)});
}

std::string describe(const World& w, std::uint32_t id) {
  if (id < w.walls.size()) return "wall " + std::to_string(id);
  id -= static_cast<std::uint32_t>(w.walls.size());
  if (id < w.boxes.size()) return "box " + std::to_string(id);
  id -= static_cast<std::uint32_t>(w.boxes.size());
  return "cylinder " + std::to_string(id);
}

}  // namespace

std::string check_world_rules(const World& world, double min_gap_m, double spawn_clearance_m) {
  const Outline o = make_outline(world);
  std::ostringstream why;
  const auto gap = [&](double d, std::uint32_t a, std::uint32_t b) {
    if (a == b || d < kTouching || d >= min_gap_m - 1e-9) return false;
    why << world.name << ": " << describe(world, a) << " and " << describe(world, b)
        << " leave a gap of " << d << " m (they must touch or leave " << min_gap_m << " m)";
    return true;
  };
  for (std::size_t i = 0; i < o.segments.size(); ++i) {
    const OutlineSegment& s = o.segments[i];
    for (std::size_t j = i + 1; j < o.segments.size(); ++j) {
      const OutlineSegment& t = o.segments[j];
      if (gap(segment_segment(s.a, s.b, t.a, t.b), s.surface_id, t.surface_id)) return why.str();
    }
    for (const OutlineCircle& c : o.circles) {
      if (gap(point_segment(c.center, s.a, s.b) - c.radius, s.surface_id, c.surface_id)) {
        return why.str();
      }
    }
  }
  for (std::size_t i = 0; i < o.circles.size(); ++i) {
    for (std::size_t j = i + 1; j < o.circles.size(); ++j) {
      const OutlineCircle& a = o.circles[i];
      const OutlineCircle& b = o.circles[j];
      if (gap((a.center - b.center).norm() - a.radius - b.radius, a.surface_id, b.surface_id)) {
        return why.str();
      }
    }
  }
  for (std::size_t s = 0; s < world.spawns.size(); ++s) {
    const Eigen::Vector2d p(world.spawns[s].x, world.spawns[s].y);
    double nearest = spawn_clearance_m;
    std::uint32_t id = 0;
    for_each_within(o, p, spawn_clearance_m, [&](const Proximity& q) {
      if (q.distance < nearest) {
        nearest = q.distance;
        id = q.surface_id;
      }
    });
    if (nearest < spawn_clearance_m) {
      why << world.name << ": spawn " << s << " at (" << p.x() << ", " << p.y() << ") is "
          << nearest << " m from " << describe(world, id) << " (at least " << spawn_clearance_m
          << " m needed)";
      return why.str();
    }
  }
  return "";
}

}  // namespace bcnav::sim
