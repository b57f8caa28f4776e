// The SDK's SVG plots: what a stage's figure must show and refuse.
#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/plot.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace pipeline {
namespace {

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Plot, VertexFieldsDrawLoadedVerticesInBothViewsAndOutlineTheRest) {
  Eigen::MatrixX3d vertices(4, 3);
  vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Eigen::VectorXd press(4), none = Eigen::VectorXd::Zero(4);
  press << 0, 2, 0.001, 4;  // 0.001 is under 1 % of the peak: drawn as surface, not as load
  const auto file = std::filesystem::temp_directory_path() / "pipe_plot_vertex_fields.svg";
  plot::vertex_fields(file, "two <fields>", vertices, {{"press", press}, {"none", none}});
  const std::string svg = io::read_file(file);
  EXPECT_EQ(count(svg, "<circle"), 4u) << "two loaded vertices, each from above and from the side";
  EXPECT_EQ(count(svg, "<path"), 4u) << "each of the four panels outlines its unloaded vertices";
  EXPECT_NE(svg.find("two &lt;fields&gt;"), std::string::npos) << "titles are escaped";
  EXPECT_NE(svg.find("peak 4, sum 6"), std::string::npos);
  EXPECT_NE(svg.find("rgb(253,231,37)"), std::string::npos) << "the peak is yellow";
  std::filesystem::remove(file);
}

TEST(Plot, VertexFieldsRefuseFieldsThatDoNotFitTheVertices) {
  const Eigen::MatrixX3d vertices = Eigen::MatrixX3d::Zero(3, 3);
  const auto file = std::filesystem::temp_directory_path() / "pipe_plot_refused.svg";
  EXPECT_THROW(plot::vertex_fields(file, "t", vertices, {{"short", Eigen::VectorXd::Ones(2)}}), Error);
  EXPECT_THROW(plot::vertex_fields(file, "t", vertices, {{"negative", -Eigen::VectorXd::Ones(3)}}), Error);
  EXPECT_FALSE(std::filesystem::exists(file)) << "nothing is written for a refused field";
}

TEST(Plot, BandsAreDrawnBehindTheCurvesOnePiecePerSegment) {
  plot::Series curve{"measured", {0, 1, 2, 3, 4}, {0.5, 0.6, 5, 0.4, 0.3}, ""};
  plot::Series range{"recorded range", {0, 1, NAN, 3, 4}, {0, 0, NAN, 0, 0}, ""};
  range.style = plot::Series::Style::band;
  range.upper = {1, 1, NAN, 1, 9};
  const auto file = std::filesystem::temp_directory_path() / "pipe_plot_band.svg";
  plot::line_chart(file, "bands", "time (s)", "force (N)", {curve, range});
  const std::string svg = io::read_file(file);
  EXPECT_EQ(count(svg, "class=\"band\""), 2u) << "the non-finite point splits the band in two";
  EXPECT_LT(svg.find("class=\"band\""), svg.find("<polyline")) << "bands lie behind the curves";
  EXPECT_NE(svg.find(">9</text>"), std::string::npos) << "the y axis reaches the band's upper edge";
  range.upper.pop_back();
  EXPECT_THROW(plot::line_chart(file, "bands", "time (s)", "force (N)", {curve, range}), Error);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace pipeline
