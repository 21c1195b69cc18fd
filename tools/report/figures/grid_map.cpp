#include <opencv2/imgproc.hpp>

#include "firmware_like/cells/place.hpp"
#include "tools/report/figures/figures.hpp"
#include "tools/report/figures/map_panel.hpp"
#include "tools/report/plot/canvas.hpp"
#include "tools/report/plot/colormap.hpp"

namespace bcnav::tools::report::figures {

cv::Mat3b grid_cells(const sim::World& world, const analysis::Track& track,
                     const std::vector<int>& cells, const std::string& title) {
  const MapCanvas canvas(world, 300);
  const auto b = world.bounds();
  std::vector<cv::Mat3b> rows;
  for (int cell : cells) {
    // The true map: the controller's own grid-cell function at every pixel over the floor,
    // blended with the map so the walls stay visible.
    cv::Mat3b truth = canvas.base().clone();
    std::array<float, 24> g{};
    for (int v = 0; v < truth.rows; ++v) {
      for (int u = 0; u < truth.cols; ++u) {
        const cv::Point2d p = canvas.to_world(u, v);
        if (p.x < b[0] || p.x > b[2] || p.y < b[1] || p.y > b[3]) continue;
        fw::cells::grid_cells(p.x, p.y, g);
        const cv::Vec3b c = plot::viridis(g[static_cast<std::size_t>(cell)]);
        cv::Vec3b& px = truth(v, u);
        for (int k = 0; k < 3; ++k) px[k] = static_cast<uchar>((3 * c[k] + px[k]) / 4);
      }
    }
    const std::string name = "cell " + std::to_string(cell);
    std::vector<MapPoint> target, predicted;
    for (const auto& f : track.frames) {
      if (cell >= f.count) continue;
      target.push_back({f.x_m, f.y_m, f.target[static_cast<std::size_t>(cell)]});
      predicted.push_back({f.x_m, f.y_m, f.predicted[static_cast<std::size_t>(cell)]});
    }
    rows.push_back(plot::hstack({canvas.panel({}, 0, 1, name + ": true map", "", &truth),
                                 canvas.panel(target, 0, 1, name + ": label at visited points", ""),
                                 canvas.panel(predicted, 0, 1, name + ": predicted", "activation")},
                                8));
  }
  return plot::with_title(plot::vstack(rows, 12), title,
                          "G_t = 0.5 sin(P_t + 2 pi x/F_t) sin(P_t + 2 pi y/F_t) + 0.5, "
                          "F_t = 0.3 + 0.7 t/24 m, P_t = t pi/4");
}

}  // namespace bcnav::tools::report::figures
