#include "hoi_diagram.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/plot.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

namespace pipeline::qlearn {

void write_hoi_diagram(const std::filesystem::path& file, const HoiSequences& hoi, const std::function<bool(int)>& is_goal) {
  std::map<std::tuple<int, int, int>, int> units;  // (pre, force type, post) -> count
  std::set<int> states;
  for (const auto& sequence : hoi.sequences)
    for (const HoiUnit& u : sequence) {
      for (int s : {u.pre_state, u.post_state})
        if (s < 0 || s >= hoi.state_values.rows())
          throw Error(fmt::format("hoi unit {}: state {} has no value ({} states)", u.symbol(), s, hoi.state_values.rows()));
      ++units[{u.pre_state, u.force_type, u.post_state}];
      states.insert(u.pre_state);
      states.insert(u.post_state);
    }
  constexpr double W = 720, H = 520, left = 90, right = 40, top = 50, bottom = 70;
  double d0 = 0, d1 = 1e-9, a0 = 0, a1 = 1e-9;
  for (int s : states) {
    d0 = std::min(d0, hoi.state_values(s, 0)), d1 = std::max(d1, hoi.state_values(s, 0));
    a0 = std::min(a0, hoi.state_values(s, 1)), a1 = std::max(a1, hoi.state_values(s, 1));
  }
  const auto px = [&](int s) { return left + 30 + (W - left - right - 60) * (hoi.state_values(s, 1) - a0) / (a1 - a0); };
  const auto py = [&](int s) { return H - bottom - 30 - (H - top - bottom - 60) * (hoi.state_values(s, 0) - d0) / (d1 - d0); };

  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" font-family=\"sans-serif\" "
      "font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<defs><marker id=\"head\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" markerUnits=\"userSpaceOnUse\" markerWidth=\"10\" markerHeight=\"10\" orient=\"auto\">"
      "<path d=\"M0 0L10 5L0 10z\" fill=\"#444\"/></marker></defs>\n"
      "<text x=\"{2}\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">hoi units: force types and the state changes they cause</text>\n",
      W, H, W / 2);
  svg += fmt::format("<line class=\"axis\" data-axis=\"x\" x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"black\"/>\n", left,
                     H - bottom, W - right);
  svg += fmt::format("<line class=\"axis\" data-axis=\"y\" x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"black\"/>\n", left, top,
                     H - bottom);
  svg += fmt::format("<text x=\"{}\" y=\"{}\">{:.3g}</text><text x=\"{}\" y=\"{}\" text-anchor=\"end\">{:.3g}</text>\n", left,
                     H - bottom + 16, a0, W - right, H - bottom + 16, a1);
  svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{:.3g}</text><text x=\"{}\" y=\"{}\" text-anchor=\"end\">{:.3g}</text>\n",
                     left - 6, H - bottom, d0, left - 6, top + 10, d1);
  svg += fmt::format("<text class=\"axis-label\" data-axis=\"x\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">lid angle from the start (rad)</text>\n",
                     (left + W - right) / 2, H - bottom + 40);
  svg += fmt::format("<text class=\"axis-label\" data-axis=\"y\" transform=\"translate(24 {}) rotate(-90)\" text-anchor=\"middle\">"
                     "lid distance from the start (m)</text>\n",
                     (top + H - bottom) / 2);
  // Arrows bend to their left, so a change and its reverse, or two force types causing the same
  // change, stay apart.
  std::map<std::pair<int, int>, int> drawn;
  for (const auto& [unit, count] : units) {
    const auto [pre, type, post] = unit;
    const int k = drawn[{pre, post}]++;
    const std::string colour = plot::palette(static_cast<size_t>(type));
    const std::string label = fmt::format("F{} ×{}", type, count);
    if (pre == post) {
      const double x = px(pre), y = py(pre) - 14, r = 12 + 8 * k;
      svg += fmt::format("<path d=\"M{:.1f} {:.1f}a{:.1f} {:.1f} 0 1 1 0.1 0\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>\n", x - 4, y, r,
                         r, colour);
      svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" fill=\"{}\">{}</text>\n", x, y - 2 * r - 4, colour, label);
      continue;
    }
    const double x0 = px(pre), y0 = py(pre), x1 = px(post), y1 = py(post);
    const double dx = x1 - x0, dy = y1 - y0, length = std::max(1e-9, std::hypot(dx, dy));
    const double bend = 24.0 * (k + 1), cx = (x0 + x1) / 2 - dy / length * bend, cy = (y0 + y1) / 2 + dx / length * bend;
    // From circle edge to circle edge.
    const double sx = x0 + (cx - x0) / std::hypot(cx - x0, cy - y0) * 14, sy = y0 + (cy - y0) / std::hypot(cx - x0, cy - y0) * 14;
    const double ex = x1 + (cx - x1) / std::hypot(cx - x1, cy - y1) * 14, ey = y1 + (cy - y1) / std::hypot(cx - x1, cy - y1) * 14;
    svg += fmt::format("<path d=\"M{:.1f} {:.1f}Q{:.1f} {:.1f} {:.1f} {:.1f}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{:.1f}\" "
                       "marker-end=\"url(#head)\"/>\n",
                       sx, sy, cx, cy, ex, ey, colour, 1.2 + std::min(4.0, 0.5 * count));
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" fill=\"{}\">{}</text>\n", (x0 + x1) / 4 + cx / 2,
                       (y0 + y1) / 4 + cy / 2, colour, label);
  }
  for (int s : states)
    svg += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"14\" fill=\"{}\" stroke=\"#333\"/><text x=\"{:.1f}\" y=\"{:.1f}\" "
                       "text-anchor=\"middle\">s{}</text>\n",
                       px(s), py(s), is_goal(s) ? "#fde725" : "#eef1f4", px(s), py(s) + 4, s);
  svg += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#555\">yellow: the goal; F: force type, ×: units in the demonstrations</text>\n", left,
                     H - 12);
  svg += "</svg>\n";
  io::write_file_atomic(file, svg);
}

}  // namespace pipeline::qlearn
