// A minimal SVG line chart for the plots stages leave in their artifact directory.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::cluster {

struct ChartSeries {
  std::string name;
  std::vector<double> x, y;
  std::string colour = "#1f77b4";
};

// Writes one chart with axes, five ticks per axis, one polyline (with markers) per series and a
// legend. Non-finite points are skipped.
void write_line_chart(const std::filesystem::path& file, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<ChartSeries>& series);

}  // namespace pipeline::cluster
