#include "svg_plot.h"

#include <pipe/io.h>
#include <pipe/plot.h>

#include <fmt/format.h>

#include <algorithm>

namespace pipeline::glove {
namespace {

constexpr double kWidth = 760, kHeight = 220, kLeft = 70, kRight = 70, kTop = 30, kBottom = 35;

std::string polyline(const Eigen::VectorXd& x, const Eigen::VectorXd& y, double x0, double x1, double y0, double y1,
                     double top, const char* colour) {
  std::string points;
  const double w = kWidth - kLeft - kRight, h = kHeight - kTop - kBottom;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double px = kLeft + (x1 > x0 ? (x(i) - x0) / (x1 - x0) : 0.0) * w;
    const double py = top + kTop + h - (y1 > y0 ? (y(i) - y0) / (y1 - y0) : 0.0) * h;
    points += fmt::format("{:.1f},{:.1f} ", px, py);
  }
  return fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.2\" points=\"{}\"/>\n", colour, points);
}


}  // namespace

void write_svg_plot(const std::filesystem::path& file, const std::vector<PlotPanel>& panels) {
  std::string svg = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
                                "font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
                                kWidth, kHeight * static_cast<double>(std::max<size_t>(panels.size(), 1)));
  for (size_t i = 0; i < panels.size(); ++i) {
    const PlotPanel& p = panels[i];
    const double top = kHeight * static_cast<double>(i);
    const double t0 = p.time.size() ? std::min(p.time.minCoeff(), p.right_time.size() ? p.right_time.minCoeff() : p.time.minCoeff()) : 0;
    const double t1 = p.time.size() ? std::max(p.time.maxCoeff(), p.right_time.size() ? p.right_time.maxCoeff() : p.time.maxCoeff()) : 1;
    const double l1 = p.left.size() ? std::max(p.left.maxCoeff(), 1e-9) : 1;
    const double r0 = p.right.size() ? std::min(p.right.minCoeff(), 0.0) : 0, r1 = p.right.size() ? std::max(p.right.maxCoeff(), r0 + 1e-9) : 1;
    const double bottom = top + kHeight - kBottom;
    svg += fmt::format("<text x=\"{}\" y=\"{}\" font-weight=\"bold\">{}</text>\n", kLeft, top + 18, plot::xml_escape(p.title));
    // The frame is the time axis and both value axes (classes as pipe/plot.h marks them).
    svg += fmt::format("<rect class=\"axis\" data-axis=\"x y y2\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" "
                       "stroke=\"#888\"/>\n",
                       kLeft, top + kTop,
                       kWidth - kLeft - kRight, kHeight - kTop - kBottom);
    svg += fmt::format("<text x=\"5\" y=\"{}\" fill=\"#1f5fbf\">{:.0f}</text><text x=\"5\" y=\"{}\" fill=\"#1f5fbf\">0</text>\n",
                       top + kTop + 10, l1, bottom);
    svg += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#c0392b\">{:.1f}</text><text x=\"{}\" y=\"{}\" fill=\"#c0392b\">{:.1f}</text>\n",
                       kWidth - kRight + 5, top + kTop + 10, r1, kWidth - kRight + 5, bottom, r0);
    svg += fmt::format("<text x=\"{}\" y=\"{}\">{:.1f} s</text><text x=\"{}\" y=\"{}\" text-anchor=\"end\">{:.1f} s</text>\n", kLeft,
                       bottom + 14, t0, kWidth - kRight, bottom + 14, t1);
    svg += fmt::format("<text class=\"axis-label\" data-axis=\"x\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">time (s)</text>\n",
                       kWidth / 2, bottom + 14);
    svg += fmt::format("<text class=\"axis-label\" data-axis=\"y\" x=\"{}\" y=\"{}\" fill=\"#1f5fbf\">{}</text>"
                       "<text class=\"axis-label\" data-axis=\"y2\" x=\"{}\" y=\"{}\" fill=\"#c0392b\" text-anchor=\"end\">{}</text>\n",
                       kLeft + 150, top + 18, plot::xml_escape(p.left_label), kWidth - kRight, top + 18, plot::xml_escape(p.right_label));
    svg += polyline(p.time, p.left, t0, t1, 0, l1, top, "#1f5fbf");
    svg += polyline(p.right_time, p.right, t0, t1, r0, r1, top, "#c0392b");
  }
  svg += "</svg>\n";
  io::write_file_atomic(file, svg);
}

}  // namespace pipeline::glove
