// Floor plans for the world generator (world_layouts.hpp). All sizes are integer centimetres
// on a 10 cm grid; distances are computed in centimetres from those integers.
#include "sim_backend/world/world_layouts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace bcnav::sim::worldgen {

namespace {

constexpr int kMinSideCm = 600;
constexpr int kMaxSideCm = 1600;
// What a placed partition or obstacle must leave to everything it does not touch: the rule's
// 2 m and a margin, so that the check on the loaded world is never a close call.
constexpr double kPlaceGapCm = 205.0;
// The narrowest arm, notch or corridor a plan draws: more than the 2 m rule.
constexpr int kMinNotchCm = 220;
constexpr int kMinArmCm = 300;
constexpr int kTries = 60;

struct V {
  double x = 0.0;
  double y = 0.0;
};

// sqrt, not std::hypot: IEEE requires sqrt to be exact, hypot may differ by a bit between
// libraries, and the plan's decisions must not.
double length(double x, double y) {
  return std::sqrt(x * x + y * y);
}

V v(Point p) {
  return {static_cast<double>(p.x), static_cast<double>(p.y)};
}

// A multiple of 10 cm from lo to hi (both multiples of 10).
int draw_cm(GeneratorRng& rng, int lo, int hi) {
  return rng.range(lo / 10, hi / 10) * 10;
}

double point_segment(V p, V a, V b) {
  const double ex = b.x - a.x;
  const double ey = b.y - a.y;
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0.0 ? ((p.x - a.x) * ex + (p.y - a.y) * ey) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = p.x - (a.x + t * ex);
  const double dy = p.y - (a.y + t * ey);
  return length(dx, dy);
}

double cross(V o, V a, V b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// 0 when the segments cross, else the closest distance between them.
double segment_segment(V a, V b, V c, V d) {
  const double d1 = cross(a, b, c);
  const double d2 = cross(a, b, d);
  const double d3 = cross(c, d, a);
  const double d4 = cross(c, d, b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return 0.0;
  }
  return std::min({point_segment(a, c, d), point_segment(b, c, d), point_segment(c, a, b),
                   point_segment(d, a, b)});
}

double crate_radius_cm(const Crate& c) {
  const double sx = c.size_x_cm;
  const double sy = c.size_y_cm;
  return 0.5 * std::sqrt(sx * sx + sy * sy);
}

// Closest distance from the segment a-b to anything in the plan but wall `skip` (-1: none).
double segment_distance_cm(const Layout& l, V a, V b, int skip) {
  double d = 1e12;
  for (std::size_t i = 0; i < l.walls.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    d = std::min(d, segment_segment(a, b, v(l.walls[i].a), v(l.walls[i].b)));
  }
  for (const Pillar& p : l.pillars) d = std::min(d, point_segment(v(p.center), a, b) - p.radius_cm);
  for (const Crate& c : l.crates) {
    d = std::min(d, point_segment(v(c.center), a, b) - crate_radius_cm(c));
  }
  return d;
}

// Closest distance from the point p to anything in the plan.
double point_distance_cm(const Layout& l, V p) {
  double d = 1e12;
  for (const WallPiece& w : l.walls) d = std::min(d, point_segment(p, v(w.a), v(w.b)));
  for (const Pillar& q : l.pillars) {
    d = std::min(d, length(p.x - q.center.x, p.y - q.center.y) - q.radius_cm);
  }
  for (const Crate& c : l.crates) {
    d = std::min(d, length(p.x - c.center.x, p.y - c.center.y) - crate_radius_cm(c));
  }
  return d;
}

bool inside(const std::vector<Point>& poly, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const double xi = poly[i].x, yi = poly[i].y, xj = poly[j].x, yj = poly[j].y;
    if ((yi > y) != (yj > y)) {
      const double xc = xj + (y - yj) * (xi - xj) / (yi - yj);
      if (x < xc) in = !in;
    }
  }
  return in;
}

bool on_floor_cm(const Layout& l, double x, double y) {
  if (!inside(l.room, x, y)) return false;
  for (const auto& h : l.holes) {
    if (inside(h, x, y)) return false;
  }
  return true;
}

void add_chain(Layout& l, const std::vector<Point>& pts, bool closed, int group) {
  const std::size_t edges = closed ? pts.size() : pts.size() - 1;
  for (std::size_t i = 0; i < edges; ++i) {
    l.walls.push_back({pts[i], pts[(i + 1) % pts.size()], group});
  }
}

void bounds(const Layout& l, int& x0, int& y0, int& x1, int& y1) {
  x0 = y0 = 1 << 30;
  x1 = y1 = -(1 << 30);
  for (const Point& p : l.room) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
}

// One of the eight rotations and mirror images of an outline (k in 0..7), moved back so that
// its bounds start at the origin.
std::vector<Point> orient(std::vector<Point> pts, int k) {
  for (Point& p : pts) {
    for (int r = 0; r < k % 4; ++r) p = {-p.y, p.x};
    if (k >= 4) p.x = -p.x;
  }
  int mx = 1 << 30, my = 1 << 30;
  for (const Point& p : pts) {
    mx = std::min(mx, p.x);
    my = std::min(my, p.y);
  }
  for (Point& p : pts) p = {p.x - mx, p.y - my};
  return pts;
}

// A w x h rectangle, counter-clockwise from the origin; each corner is cut at 45 degrees with
// a chance of `cut_percent`. A cut of c leaves its neighbours' far ends c * sqrt(2) apart, so
// at least 1.5 m; the cut walls on one side stay at least 2.2 m apart.
std::vector<Point> rectangle(int w, int h, GeneratorRng& rng, int cut_percent) {
  const Point corner[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  const Point in_dir[4] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};
  const Point out_dir[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  int cut[4];
  for (int& c : cut) c = rng.chance(cut_percent) ? draw_cm(rng, 150, 250) : 0;
  if (w - cut[0] - cut[1] < kMinNotchCm || w - cut[2] - cut[3] < kMinNotchCm ||
      h - cut[1] - cut[2] < kMinNotchCm || h - cut[3] - cut[0] < kMinNotchCm) {
    for (int& c : cut) c = 0;
  }
  std::vector<Point> pts;
  for (int i = 0; i < 4; ++i) {
    if (cut[i] == 0) {
      pts.push_back(corner[i]);
    } else {
      pts.push_back({corner[i].x - in_dir[i].x * cut[i], corner[i].y - in_dir[i].y * cut[i]});
      pts.push_back({corner[i].x + out_dir[i].x * cut[i], corner[i].y + out_dir[i].y * cut[i]});
    }
  }
  return pts;
}

void set_room(Layout& l, std::vector<Point> outline) {
  l.room = std::move(outline);
  add_chain(l, l.room, true, 0);
}

// A random point of the room's bounds on the 10 cm grid.
V random_point(const Layout& l, GeneratorRng& rng) {
  int x0, y0, x1, y1;
  bounds(l, x0, y0, x1, y1);
  return {static_cast<double>(draw_cm(rng, x0, x1)), static_cast<double>(draw_cm(rng, y0, y1))};
}

bool fits_disk(const Layout& l, V c, double radius_cm) {
  return on_floor_cm(l, c.x, c.y) && point_distance_cm(l, c) - radius_cm >= kPlaceGapCm;
}

Point to_point(V p) {
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

Pillar draw_pillar(GeneratorRng& rng) {
  Pillar p;
  p.full_height = !rng.chance(25);
  p.radius_cm = p.full_height ? rng.range(15, 50) : rng.range(20, 45);
  p.height_cm = rng.range(50, 120);
  return p;
}

Crate draw_crate(GeneratorRng& rng) {
  Crate c;
  c.size_x_cm = draw_cm(rng, 30, 150);
  c.size_y_cm = draw_cm(rng, 30, 150);
  c.yaw_deg = rng.chance(40) ? 90 * rng.range(0, 1) : rng.range(0, 179);
  // At least 35 cm: the laser's scan plane is 30 cm above the floor.
  c.height_cm = rng.range(35, 150);
  return c;
}

void add_pillar_at(Layout& l, Pillar p, V c) {
  p.center = to_point(c);
  l.pillars.push_back(p);
}

void add_obstacles(Layout& l, GeneratorRng& rng, int pillars, int crates) {
  for (int i = 0; i < pillars; ++i) {
    const Pillar p = draw_pillar(rng);
    for (int t = 0; t < kTries; ++t) {
      const V c = random_point(l, rng);
      if (fits_disk(l, c, p.radius_cm)) {
        add_pillar_at(l, p, c);
        break;
      }
    }
  }
  for (int i = 0; i < crates; ++i) {
    Crate k = draw_crate(rng);
    for (int t = 0; t < kTries; ++t) {
      const V c = random_point(l, rng);
      if (fits_disk(l, c, crate_radius_cm(k))) {
        k.center = to_point(c);
        l.crates.push_back(k);
        break;
      }
    }
  }
}

Layout room(GeneratorRng& rng) {
  Layout l;
  l.kind = LayoutKind::kRoom;
  const int w = draw_cm(rng, kMinSideCm, kMaxSideCm);
  const int h = draw_cm(rng, kMinSideCm, kMaxSideCm);
  set_room(l, rectangle(w, h, rng, 30));
  if (std::min(w, h) >= 800) add_obstacles(l, rng, rng.range(0, 1), rng.range(0, 2));
  return l;
}

Layout l_shape(GeneratorRng& rng) {
  Layout l;
  l.kind = LayoutKind::kLShape;
  const int w = draw_cm(rng, 800, kMaxSideCm);
  const int h = draw_cm(rng, 800, kMaxSideCm);
  const int a = draw_cm(rng, kMinArmCm, w - kMinNotchCm);
  const int b = draw_cm(rng, kMinArmCm, h - kMinNotchCm);
  set_room(l, orient({{0, 0}, {w, 0}, {w, b}, {a, b}, {a, h}, {0, h}}, rng.range(0, 7)));
  add_obstacles(l, rng, rng.range(0, 2), rng.range(0, 2));
  return l;
}

Layout t_shape(GeneratorRng& rng) {
  Layout l;
  l.kind = LayoutKind::kTShape;
  const int w = draw_cm(rng, 1000, kMaxSideCm);
  const int h = draw_cm(rng, 800, kMaxSideCm);
  const int bar = draw_cm(rng, kMinArmCm, h - kMinNotchCm);
  const int stem = draw_cm(rng, kMinArmCm, w - 2 * kMinNotchCm);
  const int x0 = draw_cm(rng, kMinNotchCm, w - stem - kMinNotchCm);
  const int y = h - bar;
  set_room(
      l, orient({{x0, 0}, {x0 + stem, 0}, {x0 + stem, y}, {w, y}, {w, h}, {0, h}, {0, y}, {x0, y}},
                rng.range(0, 7)));
  add_obstacles(l, rng, rng.range(0, 2), rng.range(0, 2));
  return l;
}

Layout u_shape(GeneratorRng& rng) {
  Layout l;
  l.kind = LayoutKind::kUShape;
  const int w = draw_cm(rng, 1000, kMaxSideCm);
  const int h = draw_cm(rng, 800, kMaxSideCm);
  const int a1 = draw_cm(rng, kMinArmCm, w - kMinArmCm - kMinNotchCm);
  const int a2 = draw_cm(rng, kMinArmCm, w - a1 - kMinNotchCm);
  const int base = draw_cm(rng, kMinArmCm, h - kMinNotchCm);
  set_room(
      l, orient({{0, 0}, {w, 0}, {w, h}, {w - a2, h}, {w - a2, base}, {a1, base}, {a1, h}, {0, h}},
                rng.range(0, 7)));
  add_obstacles(l, rng, rng.range(0, 2), rng.range(0, 2));
  return l;
}

// Corridor widths and block sizes along one axis: corridor, block, corridor, ..., corridor.
void draw_axis(GeneratorRng& rng, std::vector<int>& corridors, std::vector<int>& blocks) {
  for (int t = 0; t < 50; ++t) {
    const int n = rng.chance(20) ? 1 : rng.range(2, 3);
    corridors.clear();
    blocks.clear();
    int total = 0;
    for (int i = 0; i <= n; ++i) {
      corridors.push_back(draw_cm(rng, kMinNotchCm, 340));
      total += corridors.back();
    }
    for (int i = 0; i < n; ++i) {
      blocks.push_back(draw_cm(rng, kMinNotchCm, 450));  // its opposite sides are 2 m apart too
      total += blocks.back();
    }
    if (total >= kMinSideCm && total <= kMaxSideCm) return;
  }
  corridors = {250, 250};
  blocks = {300};
}

Layout corridors(GeneratorRng& rng) {
  Layout l;
  l.kind = LayoutKind::kCorridors;
  std::vector<int> cx, bx, cy, by;
  draw_axis(rng, cx, bx);
  draw_axis(rng, cy, by);
  const int nx = static_cast<int>(bx.size());
  const int ny = static_cast<int>(by.size());
  std::vector<int> x0(bx.size()), y0(by.size());
  int w = cx[0], h = cy[0];
  for (int i = 0; i < nx; ++i) {
    x0[i] = w;
    w += bx[i] + cx[i + 1];
  }
  for (int j = 0; j < ny; ++j) {
    y0[j] = h;
    h += by[j] + cy[j + 1];
  }
  set_room(l, rectangle(w, h, rng, 0));

  struct Block {
    int x0, y0, x1, y1;
    bool present = true;
    bool merged = false;
    int open_side = -1;  // 0 South, 1 East, 2 North, 3 West: extended to that outer wall
  };
  std::vector<Block> blocks;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) blocks.push_back({x0[i], y0[j], x0[i] + bx[i], y0[j] + by[j]});
  }
  const auto at = [&](int i, int j) -> Block& {
    return blocks[static_cast<std::size_t>(j * nx + i)];
  };
  // Some blocks left out (small plazas, wider junctions); at least one stays.
  int present = 0;
  for (Block& b : blocks) {
    b.present = !rng.chance(15);
    present += b.present ? 1 : 0;
  }
  if (present == 0) blocks[0].present = true;
  // Two neighbours merged across the corridor between them (a T-junction instead of a cross).
  if (rng.chance(35) && blocks.size() > 1) {
    const int i = rng.range(0, nx - 1), j = rng.range(0, ny - 1);
    const bool east = rng.chance(50);
    const int i2 = east ? i + 1 : i, j2 = east ? j : j + 1;
    if (i2 < nx && j2 < ny && at(i, j).present && at(i2, j2).present) {
      Block& a = at(i, j);
      const Block& b = at(i2, j2);
      a = {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
      a.merged = true;
      at(i2, j2).present = false;
    }
  }
  // Blocks on the edge of the grid may reach an outer wall: the corridor there is a dead end.
  // Each touches at most one wall and no other block, so the floor stays one piece.
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      Block& b = at(i, j);
      if (!b.present || b.merged || !rng.chance(25)) continue;
      std::vector<int> sides;
      if (j == 0) sides.push_back(0);
      if (i == nx - 1) sides.push_back(1);
      if (j == ny - 1) sides.push_back(2);
      if (i == 0) sides.push_back(3);
      b.open_side = rng.pick(sides);
      if (b.open_side == 0) b.y0 = 0;
      if (b.open_side == 1) b.x1 = w;
      if (b.open_side == 2) b.y1 = h;
      if (b.open_side == 3) b.x0 = 0;
    }
  }
  for (const Block& b : blocks) {
    if (!b.present) continue;
    const std::vector<Point> corners = {{b.x0, b.y0}, {b.x1, b.y0}, {b.x1, b.y1}, {b.x0, b.y1}};
    l.holes.push_back(corners);
    const int group = l.groups++;
    if (b.open_side < 0) {
      add_chain(l, corners, true, group);
    } else {
      std::vector<Point> chain;
      for (int k = 1; k <= 4; ++k)
        chain.push_back(corners[static_cast<std::size_t>((b.open_side + k) % 4)]);
      add_chain(l, chain, false, group);
    }
  }
  add_obstacles(l, rng, rng.range(0, 1), rng.range(0, 1));
  return l;
}

// One partition: a straight wall (along an axis or at 45 degrees), one attached to an outer
// wall, or an L. False when the drawn one does not fit.
bool try_partition(Layout& l, GeneratorRng& rng) {
  std::vector<Point> chain;
  int touching = -1;
  const int type = rng.range(0, 9);
  if (type < 4) {
    const Point a = to_point(random_point(l, rng));
    const int len = draw_cm(rng, 150, 500);
    const int diag = len * 7 / 100 * 10;
    const Point dirs[4] = {{len, 0}, {0, len}, {diag, diag}, {diag, -diag}};
    const Point d = dirs[rng.range(0, 3)];
    chain = {a, {a.x + d.x, a.y + d.y}};
  } else if (type < 7) {
    const std::size_t outline = l.room.size();  // the room's walls come first
    const WallPiece& w =
        l.walls[static_cast<std::size_t>(rng.range(0, static_cast<int>(outline) - 1))];
    const int dx = w.b.x - w.a.x, dy = w.b.y - w.a.y;
    const int len = std::abs(dx) + std::abs(dy);
    if ((dx != 0 && dy != 0) || len < 2 * kMinNotchCm + 10) return false;
    const int along = draw_cm(rng, kMinNotchCm, len - kMinNotchCm);
    const int ux = dx / len, uy = dy / len;
    const Point a{w.a.x + ux * along, w.a.y + uy * along};
    const int depth = draw_cm(rng, 150, 500);
    chain = {a,
             {a.x - uy * depth, a.y + ux * depth}};  // inwards: the outline runs counter-clockwise
    touching = static_cast<int>(&w - l.walls.data());
  } else {
    const Point c = to_point(random_point(l, rng));
    const int sx = (rng.chance(50) ? 1 : -1) * draw_cm(rng, 150, 400);
    const int sy = (rng.chance(50) ? 1 : -1) * draw_cm(rng, 150, 400);
    chain = {{c.x + sx, c.y}, c, {c.x, c.y + sy}};
  }
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (touching >= 0 && i == 0) continue;  // the attached end lies on the wall
    if (!on_floor_cm(l, chain[i].x, chain[i].y)) return false;
  }
  for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
    if (segment_distance_cm(l, v(chain[i]), v(chain[i + 1]), touching) < kPlaceGapCm) return false;
  }
  add_chain(l, chain, false, l.groups++);
  ++l.partitions;
  return true;
}

Layout partitions(GeneratorRng& rng) {
  Layout l;
  l.kind = LayoutKind::kPartitions;
  const int w = draw_cm(rng, 800, kMaxSideCm);
  const int h = draw_cm(rng, 800, kMaxSideCm);
  set_room(l, rectangle(w, h, rng, 0));
  const int wanted = rng.range(1, 4);
  for (int p = 0; p < wanted; ++p) {
    for (int t = 0; t < kTries; ++t) {
      if (try_partition(l, rng)) break;
    }
  }
  add_obstacles(l, rng, rng.range(0, 1), rng.range(0, 2));
  return l;
}

Layout hall(GeneratorRng& rng) {
  Layout l;
  l.kind = LayoutKind::kHall;
  const int w = draw_cm(rng, 800, kMaxSideCm);
  const int h = draw_cm(rng, 800, kMaxSideCm);
  set_room(l, rectangle(w, h, rng, 30));
  const int pillars = rng.range(2, 8);
  if (rng.chance(40)) {
    // Pillars on a grid, where they fit.
    const int step = draw_cm(rng, 300, 450);
    const int ox = draw_cm(rng, 240, 340), oy = draw_cm(rng, 240, 340);
    const Pillar p = draw_pillar(rng);
    int placed = 0;
    for (int y = oy; y < h && placed < pillars; y += step) {
      for (int x = ox; x < w && placed < pillars; x += step) {
        const V c{static_cast<double>(x), static_cast<double>(y)};
        if (fits_disk(l, c, p.radius_cm)) {
          add_pillar_at(l, p, c);
          ++placed;
        }
      }
    }
    add_obstacles(l, rng, 0, rng.range(1, 6));
  } else {
    add_obstacles(l, rng, pillars, rng.range(1, 6));
  }
  return l;
}

}  // namespace

Layout make_layout(LayoutKind kind, GeneratorRng& rng) {
  switch (kind) {
    case LayoutKind::kRoom:
      return room(rng);
    case LayoutKind::kLShape:
      return l_shape(rng);
    case LayoutKind::kTShape:
      return t_shape(rng);
    case LayoutKind::kUShape:
      return u_shape(rng);
    case LayoutKind::kCorridors:
      return corridors(rng);
    case LayoutKind::kPartitions:
      return partitions(rng);
    case LayoutKind::kHall:
      return hall(rng);
  }
  return room(rng);
}

bool on_floor(const Layout& layout, double x_m, double y_m) {
  return on_floor_cm(layout, x_m * 100.0, y_m * 100.0);
}

double clearance_m(const Layout& layout, double x_m, double y_m) {
  return point_distance_cm(layout, {x_m * 100.0, y_m * 100.0}) / 100.0;
}

}  // namespace bcnav::sim::worldgen
