#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/plot.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pipeline {
inline namespace v0 {
namespace plot {

const std::string& palette(size_t i) {
  static const std::array<std::string, 10> colours = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                                       "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return colours[i % colours.size()];
}

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

std::string svg_header(double width, double height, int font_size) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"{2}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width, height, font_size);
}

// Dark blue (0) through green to yellow (1), after viridis, as the mirroring paper's Fig. 7b.
std::string ramp(double t) {
  static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  auto c = [&](int k) { return static_cast<int>(std::lround(stops[i][k] + f * (stops[i + 1][k] - stops[i][k]))); };
  return fmt::format("rgb({},{},{})", c(0), c(1), c(2));
}

// A colour bar from `low` (dark blue) to `high` (yellow), its label written along it.
std::string colour_bar(double x, double y, double height, double low, double high, const std::string& label) {
  std::string svg = "<defs><linearGradient id=\"ramp\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
  for (int k = 0; k <= 4; ++k) svg += fmt::format("<stop offset=\"{}\" stop-color=\"{}\"/>", k / 4.0, ramp(k / 4.0));
  svg += "</linearGradient></defs>\n";
  svg += fmt::format("<rect class=\"colour-bar\" x=\"{}\" y=\"{}\" width=\"12\" height=\"{}\" fill=\"url(#ramp)\" stroke=\"#999\"/>\n",
                     x, y, height);
  for (int k = 0; k <= 4; ++k)
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">{:.3g}</text>\n", x + 16, y + height - height * k / 4 + 4,
                       low + (high - low) * k / 4);
  svg += fmt::format("<text class=\"axis-label\" data-axis=\"colour\" transform=\"translate({:.1f} {:.1f}) rotate(-90)\" "
                     "text-anchor=\"middle\">{}</text>\n",
                     x - 6, y + height / 2, xml_escape(label));
  return svg;
}

// The centred running mean of `y` over `window` points (non-finite points left out).
std::vector<double> running_mean(const std::vector<double>& y, size_t window) {
  std::vector<double> out(y.size(), std::nan(""));
  const size_t half = window / 2;
  for (size_t i = 0; i < y.size(); ++i) {
    double sum = 0;
    size_t n = 0;
    for (size_t j = i > half ? i - half : 0; j < std::min(y.size(), i + half + 1); ++j)
      if (std::isfinite(y[j])) sum += y[j], ++n;
    if (n) out[i] = sum / static_cast<double>(n);
  }
  return out;
}

}  // namespace

void line_chart(const std::filesystem::path& file, const std::string& title, const std::string& x_label,
                const std::string& y_label, const std::vector<Series>& series, const std::vector<std::string>& x_ticks) {
  // Tick names are drawn at 60 degrees below the axis: the axis label goes below the longest.
  size_t longest_tick = 0;
  for (const std::string& t : x_ticks) longest_tick = std::max(longest_tick, t.size());
  constexpr double top = 40, left = 80;
  const double bottom = std::max(60.0, 32 + 6.0 * 0.87 * static_cast<double>(longest_tick));
  const double H = 340 + bottom;
  const double legend = series.size() > 1 ? 170 : 20;
  const double W = std::max(640.0, left + legend + 14.0 * static_cast<double>(x_ticks.size()));
  const double plot_right = W - legend;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : series) {
    const bool band = s.style == Series::Style::band;
    if (band && (s.y.size() != s.x.size() || s.upper.size() != s.x.size()))
      throw Error(fmt::format("plot '{}': band '{}' has {} x, {} lower and {} upper values; they must be as many", title,
                              s.name, s.x.size(), s.y.size(), s.upper.size()));
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && (!band || std::isfinite(s.upper[i]))) {
        x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
        y0 = std::min(y0, s.y[i]), y1 = std::max(y1, band ? s.upper[i] : s.y[i]);
      }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (!x_ticks.empty()) x0 = std::min(x0, 0.0), x1 = std::max(x1, static_cast<double>(x_ticks.size() - 1));
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) y1 = y0 + 1;
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (plot_right - left); };
  auto py = [&](double y) { return H - bottom - (y - y0) / (y1 - y0) * (H - top - bottom); };

  std::string svg = svg_header(W, H, 12);
  svg += fmt::format("<text x=\"{}\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">{}</text>\n", W / 2,
                     xml_escape(title));
  svg += fmt::format("<line class=\"axis\" data-axis=\"x\" x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"black\"/>\n",
                     left, H - bottom, plot_right);
  svg += fmt::format("<line class=\"axis\" data-axis=\"y\" x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"black\"/>\n",
                     left, top, H - bottom);
  for (int t = 0; t <= 4; ++t) {
    const double yv = y0 + (y1 - y0) * t / 4;
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{:.4g}</text>\n", left - 6, py(yv) + 4, yv);
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#ddd\"/>\n", left,
                       py(yv), plot_right);
    if (x_ticks.empty()) {
      const double xv = x0 + (x1 - x0) * t / 4;
      svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:.4g}</text>\n", px(xv),
                         H - bottom + 18, xv);
    }
  }
  for (size_t i = 0; i < x_ticks.size(); ++i)
    svg += fmt::format("<text transform=\"translate({:.1f} {:.1f}) rotate(-60)\" text-anchor=\"end\" font-size=\"10\">{}</text>\n",
                       px(static_cast<double>(i)) + 3, H - bottom + 12, xml_escape(x_ticks[i]));
  svg += fmt::format("<text class=\"axis-label\" data-axis=\"x\" x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n",
                     left + (plot_right - left) / 2, H - 8, xml_escape(x_label));
  svg += fmt::format("<text class=\"axis-label\" data-axis=\"y\" transform=\"translate(18 {:.1f}) rotate(-90)\" "
                     "text-anchor=\"middle\">{}</text>\n",
                     top + (H - top - bottom) / 2, xml_escape(y_label));
  const auto draw = [&](const std::vector<double>& xs, const std::vector<double>& ys, Series::Style style,
                        const std::string& colour, double width, const char* extra) {
    std::string points, marks;
    bool first = true;
    double last_y = 0;
    for (size_t i = 0; i < std::min(xs.size(), ys.size()); ++i) {
      if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) continue;
      if (style == Series::Style::markers) {
        marks += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"{}\"{}/>\n", px(xs[i]), py(ys[i]),
                             1 + width, colour, extra);
        continue;
      }
      if (style == Series::Style::steps && !first) points += fmt::format("{:.1f},{:.1f} ", px(xs[i]), py(last_y));
      points += fmt::format("{:.1f},{:.1f} ", px(xs[i]), py(ys[i]));
      first = false;
      last_y = ys[i];
    }
    if (style == Series::Style::markers) return marks;
    return fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" points=\"{}\"{}/>\n", colour, width,
                       points, extra);
  };
  // Bands first, so that the curves they frame are drawn over them.
  const auto band = [&](const Series& s, const std::string& colour) {
    std::string svg_band, lower, upper;
    const auto close = [&] {
      if (!lower.empty())
        svg_band += fmt::format("<polygon class=\"band\" fill=\"{}\" fill-opacity=\"0.25\" stroke=\"none\" points=\"{}{}\"/>\n",
                                colour, lower, upper);
      lower.clear(), upper.clear();
    };
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !std::isfinite(s.upper[i])) {
        close();
        continue;
      }
      lower += fmt::format("{:.1f},{:.1f} ", px(s.x[i]), py(s.y[i]));
      upper.insert(0, fmt::format("{:.1f},{:.1f} ", px(s.x[i]), py(s.upper[i])));
    }
    close();
    return svg_band;
  };
  for (size_t k = 0; k < series.size(); ++k)
    if (series[k].style == Series::Style::band)
      svg += band(series[k], series[k].colour.empty() ? palette(k) : series[k].colour);
  for (size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const std::string& colour = s.colour.empty() ? palette(k) : s.colour;
    if (s.style != Series::Style::band && s.running_mean > 1) {
      svg += draw(s.x, s.y, s.style, colour, s.width, " opacity=\"0.3\"");
      svg += draw(s.x, running_mean(s.y, s.running_mean), Series::Style::line, colour, s.width + 0.5, "");
    } else if (s.style != Series::Style::band) {
      svg += draw(s.x, s.y, s.style, colour, s.width, "");
    }
    if (series.size() > 1)
      svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"{}\">{}</text>\n", plot_right + 10, top + 16 + 16.0 * k,
                         colour, xml_escape(s.name));
  }
  for (size_t k = 0; k < series.size(); ++k)
    if (series[k].running_mean > 1) {
      svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#555\">faint: each point; bold: running mean of {}</text>\n",
                         left + 8, top + 14, series[k].running_mean);
      break;
    }
  svg += "</svg>\n";
  io::write_file_atomic(file, svg);
}

void heatmap(const std::filesystem::path& file, const Heatmap& map) {
  const Eigen::MatrixXd& values = map.values;
  constexpr double cell = 18, left = 70, top = 60, bar = 130;
  const double H = std::max(240.0, top + cell * static_cast<double>(values.rows()) + 40);
  const double W = std::max(320.0, left + cell * static_cast<double>(values.cols()) + 20) + bar;
  double low = std::numeric_limits<double>::infinity(), high = -low;
  bool missing = false;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double v = values.data()[i];
    if (std::isnan(v)) missing = true;
    else low = std::min(low, v), high = std::max(high, v);
  }
  if (!std::isfinite(low)) low = 0, high = 1;
  auto name = [](const std::vector<std::string>& names, Eigen::Index i) {
    return static_cast<size_t>(i) < names.size() ? xml_escape(names[static_cast<size_t>(i)]) : std::to_string(i);
  };
  std::string svg = svg_header(W, H, 11);
  svg += fmt::format("<text x=\"{}\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n", (W - bar) / 2,
                     xml_escape(map.title));
  for (Eigen::Index r = 0; r < values.rows(); ++r) {
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", left - 4,
                       top + cell * (static_cast<double>(r) + 0.7), name(map.row_names, r));
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      const double x = left + cell * static_cast<double>(c), y = top + cell * static_cast<double>(r), v = values(r, c);
      if (std::isnan(v)) {
        svg += fmt::format("<rect x=\"{0:.1f}\" y=\"{1:.1f}\" width=\"{2}\" height=\"{2}\" fill=\"#e6e6e6\"><title>{3}</title></rect>"
                           "<path d=\"M{0:.1f} {1:.1f}l{2} {2}\" stroke=\"#aaa\"/>\n",
                           x, y, cell, xml_escape(map.missing_label));
        continue;
      }
      const double t = high > low ? (v - low) / (high - low) : 0.5;
      svg += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{}\" height=\"{}\" fill=\"{}\"><title>{:.4g}</title></rect>\n",
                         x, y, cell, cell, ramp(t), v);
    }
  }
  for (Eigen::Index c = 0; c < values.cols(); ++c)
    svg += fmt::format("<text transform=\"translate({:.1f} {:.1f}) rotate(-60)\" font-size=\"10\">{}</text>\n",
                       left + cell * (static_cast<double>(c) + 0.5), top - 4, name(map.column_names, c));
  svg += fmt::format("<text class=\"axis-label\" data-axis=\"x\" x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n",
                     (W - bar) / 2, H - 12, xml_escape(map.column_label));
  svg += fmt::format("<text class=\"axis-label\" data-axis=\"y\" transform=\"translate(14 {:.1f}) rotate(-90)\" "
                     "text-anchor=\"middle\">{}</text>\n",
                     H / 2, xml_escape(map.row_label));
  svg += colour_bar(W - bar + 40, top, std::min(160.0, H - top - 70), low, high, map.value_label);
  if (missing)
    svg += fmt::format("<rect x=\"{0}\" y=\"{1}\" width=\"12\" height=\"12\" fill=\"#e6e6e6\"/><path d=\"M{0} {1}l12 12\" "
                       "stroke=\"#aaa\"/><text x=\"{2}\" y=\"{3}\">{4}</text>\n",
                       W - bar + 10, H - 40, W - bar + 26, H - 30, xml_escape(map.missing_label));
  svg += "</svg>\n";
  io::write_file_atomic(file, svg);
}

void vertex_fields(const std::filesystem::path& file, const std::string& title, const Eigen::MatrixX3d& vertices,
                   const std::vector<VertexField>& fields, const std::string& unit) {
  for (const VertexField& f : fields) {
    if (f.values.size() != vertices.rows())
      throw Error(fmt::format("vertex field '{}' has {} values for {} vertices", f.name, f.values.size(), vertices.rows()));
    if (!f.values.allFinite() || (f.values.array() < 0).any())
      throw Error(fmt::format("vertex field '{}' has negative or non-finite values", f.name));
  }
  // Two fields (four panels) a row, so that the figure fits a page at its own size.
  constexpr double panel = 200, gap = 20, top = 50, caption = 36, bar = 100;
  constexpr size_t per_row = 2;
  const size_t rows = std::max<size_t>(1, (fields.size() + per_row - 1) / per_row);
  const double columns = 2.0 * static_cast<double>(std::clamp<size_t>(fields.size(), 1, per_row));
  const double row_height = panel + caption + 10;
  const double W = gap + columns * (panel + gap) + bar, H = top + row_height * static_cast<double>(rows);
  const std::string with_unit = unit.empty() ? "" : " " + unit;
  const Eigen::Vector3d lo = vertices.rows() ? Eigen::Vector3d(vertices.colwise().minCoeff()) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d hi = vertices.rows() ? Eigen::Vector3d(vertices.colwise().maxCoeff()) : Eigen::Vector3d::Zero();
  const double extent = std::max((hi - lo).maxCoeff(), 1e-12);
  std::string svg = svg_header(W, H, 11);
  svg += fmt::format("<text x=\"{}\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n", W / 2,
                     xml_escape(title));
  for (size_t k = 0; k < fields.size(); ++k) {
    const Eigen::VectorXd& v = fields[k].values;
    const double peak = v.size() ? v.maxCoeff() : 0;
    std::vector<Eigen::Index> order(static_cast<size_t>(v.size()));
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return v(a) < v(b); });
    const double y0 = top + row_height * static_cast<double>(k / per_row);
    for (int view = 0; view < 2; ++view) {
      const double x0 = gap + (2.0 * static_cast<double>(k % per_row) + view) * (panel + gap);
      const int vertical = view == 0 ? 1 : 2;
      svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>\n", x0,
                         y0, panel, panel);
      svg += fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", x0, y0 + panel + 14,
                         view == 0 ? xml_escape(fields[k].name) + ", from above" : std::string("from the side"));
      if (view == 0)
        svg += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#555\">peak {:.3g}{}, sum {:.3g}{}</text>\n", x0,
                           y0 + panel + 28, peak, with_unit, v.sum(), with_unit);
      // Unloaded vertices only outline the surface: one grey path of dots keeps the file small.
      std::string unloaded, loaded;
      for (Eigen::Index i : order) {
        const double px = x0 + 10 + (panel - 20) * (vertices(i, 0) - lo.x()) / extent;
        const double py = y0 + panel - 10 - (panel - 20) * (vertices(i, vertical) - lo(vertical)) / extent;
        const double t = peak > 0 ? v(i) / peak : 0;
        if (t < 0.01)
          unloaded += fmt::format("M{:.0f} {:.0f}h0", px, py);
        else
          loaded += fmt::format("<circle cx=\"{:.0f}\" cy=\"{:.0f}\" r=\"{:.1f}\" fill=\"{}\"/>\n", px, py,
                                1.2 + 2.3 * t, ramp(t));
      }
      if (!unloaded.empty())
        svg += fmt::format("<path d=\"{}\" stroke=\"#ccc\" stroke-width=\"2\" stroke-linecap=\"round\"/>\n", unloaded);
      svg += loaded;
    }
  }
  svg += colour_bar(W - bar + 40, top, panel, 0, 1, "share of the field's peak");
  svg += "</svg>\n";
  io::write_file_atomic(file, svg);
}

}  // namespace plot
}  // namespace v0
}  // namespace pipeline
