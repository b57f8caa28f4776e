// A small SVG line plot: one panel per demonstration, two series on their own y axes.
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::glove {

struct PlotPanel {
  std::string title;
  Eigen::VectorXd time, left;        // drawn in blue against the left axis
  std::string left_label;
  Eigen::VectorXd right_time, right; // drawn in red against the right axis
  std::string right_label;
};

void write_svg_plot(const std::filesystem::path& file, const std::vector<PlotPanel>& panels);

}  // namespace pipeline::glove
