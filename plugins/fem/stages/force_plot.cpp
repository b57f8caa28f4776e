#include "force_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace pipeline::fem {

namespace {

// A perceptually ordered dark-blue -> yellow ramp (after viridis), t in [0, 1].
std::string colour(double t) {
  static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  auto c = [&](int k) { return static_cast<int>(stops[i][k] + f * (stops[i + 1][k] - stops[i][k])); };
  return fmt::format("rgb({},{},{})", c(0), c(1), c(2));
}

}  // namespace

std::string force_plot_svg(const Eigen::MatrixX3d& vertices, const PrimitiveForce& p) {
  const double panel = 300, margin = 30;
  const double peak = p.magnitude.size() ? p.magnitude.maxCoeff() : 0;
  const Eigen::Vector3d lo = vertices.colwise().minCoeff(), hi = vertices.colwise().maxCoeff();
  const double extent = std::max((hi - lo).maxCoeff(), 1e-12);
  std::string svg = fmt::format(
      "<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{}' font-family='sans-serif' font-size='12'>\n"
      "<rect width='100%' height='100%' fill='white'/>\n"
      "<text x='{}' y='18'>{} ({}): total force ({:.3g}, {:.3g}, {:.3g}) N, peak {:.3g} N per vertex</text>\n",
      2 * panel + 3 * margin, panel + 3 * margin, margin, p.primitive, p.description, p.total_force.x(),
      p.total_force.y(), p.total_force.z(), peak);
  // Draw weak forces first so that strong ones stay visible on top.
  std::vector<Eigen::Index> order(static_cast<size_t>(vertices.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return p.magnitude(a) < p.magnitude(b); });
  for (int view = 0; view < 2; ++view) {
    const double x0 = margin + view * (panel + margin), y0 = 2 * margin;
    svg += fmt::format("<rect x='{}' y='{}' width='{}' height='{}' fill='none' stroke='#999'/>\n", x0, y0, panel, panel);
    svg += fmt::format("<text x='{}' y='{}'>{}</text>\n", x0, y0 + panel + 16, view == 0 ? "top view (x right, y up)" : "side view (x right, z up)");
    const int vertical = view == 0 ? 1 : 2;
    for (Eigen::Index v : order) {
      const double px = x0 + 10 + (panel - 20) * (vertices(v, 0) - lo.x()) / extent;
      const double py = y0 + panel - 10 - (panel - 20) * (vertices(v, vertical) - lo(vertical)) / extent;
      const double t = peak > 0 ? p.magnitude(v) / peak : 0;
      svg += fmt::format("<circle cx='{:.1f}' cy='{:.1f}' r='{:.1f}' fill='{}'/>\n", px, py, 1.5 + 2.5 * t, colour(t));
    }
  }
  return svg + "</svg>\n";
}

}  // namespace pipeline::fem
