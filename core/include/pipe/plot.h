// Small SVG charts for the plots stages leave in their artifact directory (ctx.artifacts()).
// They are plain files that open in any browser and that the run report embeds; a stage that
// needs a richer figure writes its own.
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {
namespace plot {

struct Series {
  std::string name;
  std::vector<double> x, y;
  std::string colour;  // empty: the next colour of the palette
  double width = 1.5;
  // How the points are joined: a polyline; steps (a value holds until the next point, for
  // categories such as a force type over time); markers alone (no order between points); or a
  // band, the region between `y` (its lower edge) and `upper`, filled faint and drawn behind
  // every other series (a range a measured curve should lie in). A non-finite point breaks a
  // band into pieces, so one series can hold a band per segment.
  enum class Style { line, steps, markers, band } style = Style::line;
  // A noisy series (a reward per episode, say) is drawn faint, with its running mean over this
  // many points on top (centred; 0 or 1: the series alone).
  size_t running_mean = 0;
  std::vector<double> upper = {};  // a band's upper edge, one value per x
};

// One chart with axes, five ticks per axis, one series each and a legend. Non-finite points are
// skipped. `x_ticks`, when given, names the integer x positions 0, 1, ... instead of numbering
// them. Axis labels should carry their unit, "time (s)". The axes and their labels carry the
// classes `axis` and `axis-label` (with `data-axis` x or y), which the report's browser test
// checks.
void line_chart(const std::filesystem::path& file, const std::string& title, const std::string& x_label,
                const std::string& y_label, const std::vector<Series>& series,
                const std::vector<std::string>& x_ticks = {});

// A matrix as a heatmap, low values dark blue, high values yellow, with a colour bar labelled
// `value_label` (what a colour means, with its unit). A NaN cell is drawn as "no value" (grey,
// crossed; a Q-table's unvisited state-action pairs), and the legend says what it means
// (`missing_label`). Row and column names default to their indices.
struct Heatmap {
  std::string title, row_label, column_label;
  Eigen::MatrixXd values;
  std::vector<std::string> row_names, column_names;
  std::string value_label = "value";
  std::string missing_label = "no value";
};
void heatmap(const std::filesystem::path& file, const Heatmap& map);

// Values on the vertices of a surface (a force magnitude per vertex, say), drawn as dots seen
// from above (x right, y up) and from the side (x right, z up): one pair of panels per field,
// side by side on the same scale of lengths, each field coloured from dark blue (zero) to yellow
// (its own peak), strong values drawn over weak ones, with a colour bar from 0 to the peak in
// `unit`. `vertices` is n x 3; every field has n values, none negative or non-finite (an Error
// otherwise).
struct VertexField {
  std::string name;
  Eigen::VectorXd values;
};
void vertex_fields(const std::filesystem::path& file, const std::string& title, const Eigen::MatrixX3d& vertices,
                   const std::vector<VertexField>& fields, const std::string& unit = "");

// The i-th colour of a ten-colour qualitative palette (wraps around).
const std::string& palette(size_t i);

// Text made safe for SVG/HTML content and attribute values.
std::string xml_escape(const std::string& text);

}  // namespace plot
}  // namespace v0
}  // namespace pipeline
