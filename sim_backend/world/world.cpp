#include "sim_backend/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bcnav::sim {

Eigen::Vector4d World::bounds() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double min_x = kInf;
  double min_y = kInf;
  double max_x = -kInf;
  double max_y = -kInf;
  const auto grow = [&](double x, double y) {
    min_x = std::min(min_x, x);
    min_y = std::min(min_y, y);
    max_x = std::max(max_x, x);
    max_y = std::max(max_y, y);
  };
  for (const Wall& w : walls) {
    grow(w.a.x(), w.a.y());
    grow(w.b.x(), w.b.y());
  }
  for (const Box& b : boxes) {
    const double c = std::cos(b.yaw);
    const double s = std::sin(b.yaw);
    const double hx = 0.5 * b.size.x();
    const double hy = 0.5 * b.size.y();
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0}) {
        grow(b.center.x() + c * sx * hx - s * sy * hy, b.center.y() + s * sx * hx + c * sy * hy);
      }
    }
  }
  for (const Cylinder& cy : cylinders) {
    grow(cy.center.x() - cy.radius, cy.center.y() - cy.radius);
    grow(cy.center.x() + cy.radius, cy.center.y() + cy.radius);
  }
  if (min_x > max_x) {  // no geometry: the spawns, or the origin
    for (const Pose2& p : spawns) {
      grow(p.x, p.y);
    }
    if (min_x > max_x) {
      return Eigen::Vector4d::Zero();
    }
  }
  return {min_x, min_y, max_x, max_y};
}

}  // namespace bcnav::sim
