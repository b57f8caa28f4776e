// Minimal SVG charts (a line chart and a heatmap) for the plots stages leave in their artifact
// directory.
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::qlearn {

struct ChartSeries {
  std::string name;
  std::vector<double> x, y;
  std::string colour = "#1f77b4";
};

// Writes one chart with axes, five ticks per axis, one polyline (with markers) per series and a
// legend. Non-finite points are skipped.
void write_line_chart(const std::filesystem::path& file, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<ChartSeries>& series);

// Writes a matrix as a heatmap, low values blue, high values yellow (as the paper's Fig. 7b),
// with the value range in the title.
void write_heatmap(const std::filesystem::path& file, const std::string& title, const std::string& row_label,
                   const std::string& column_label, const Eigen::MatrixXd& values);

}  // namespace pipeline::qlearn
