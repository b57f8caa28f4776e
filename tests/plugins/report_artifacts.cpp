// A plugin whose stages leave every kind of artifact the run report shows — an SVG plot, a PNG,
// a Markdown table, a CSV table, a file it only lists — plus hostile ones: markup in file names
// and table cells, a script inside an SVG, a failure message full of HTML. The report tests run
// it through `pipe run` and open the report in a browser.
#include <pipe/io.h>
#include <pipe/sdk.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <string>

namespace {

// A PNG written by hand (stored, uncompressed deflate blocks), so the plugin needs no image library.
std::string be32(uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

uint32_t crc32(const std::string& bytes) {
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = crc & 1 ? 0xEDB88320u ^ (crc >> 1) : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}

std::string png_chunk(const std::string& type, const std::string& data) {
  return be32(static_cast<uint32_t>(data.size())) + type + data + be32(crc32(type + data));
}

// A width x height RGB gradient.
std::string gradient_png(int width, int height) {
  std::string raw;
  for (int y = 0; y < height; ++y) {
    raw += '\0';  // filter: none
    for (int x = 0; x < width; ++x)
      raw += {static_cast<char>(255 * x / width), static_cast<char>(255 * y / height), static_cast<char>(160)};
  }
  uint32_t a = 1, b = 0;
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  std::string zlib = "\x78\x01";
  for (size_t at = 0; at < raw.size() || at == 0; at += 65535) {
    const size_t n = std::min<size_t>(65535, raw.size() - at);
    const bool last = at + n >= raw.size();
    zlib += {static_cast<char>(last ? 1 : 0), static_cast<char>(n & 0xFF), static_cast<char>(n >> 8),
             static_cast<char>(~n & 0xFF), static_cast<char>((~n >> 8) & 0xFF)};
    zlib += raw.substr(at, n);
    if (last) break;
  }
  zlib += be32(b << 16 | a);
  const std::string header = be32(width) + be32(height) + std::string("\x08\x02\x00\x00\x00", 5);
  return "\x89PNG\r\n\x1a\n" + png_chunk("IHDR", header) + png_chunk("IDAT", zlib) + png_chunk("IEND", "");
}

// A heatmap of the matrix. The <script> and onload would throw if a page ever ran them.
std::string heatmap_svg(const Eigen::MatrixXd& m) {
  const double lo = m.minCoeff(), hi = m.maxCoeff();
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" onload=\"throw new Error('onload ran')\">\n"
      "<script>throw new Error('a script inside an artifact SVG ran');</script>\n",
      m.cols() * 20, m.rows() * 20);
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      const int level = hi > lo ? static_cast<int>(255 * (m(r, c) - lo) / (hi - lo)) : 128;
      out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"20\" height=\"20\" fill=\"rgb({},{},{})\"/>\n", c * 20, r * 20, level,
                         80, 255 - level);
    }
  return out + "</svg>\n";
}

struct Plot : pipeline::Stage {
  Plot() : Stage("artifacts.plot", "Writes a plot, an image, tables and a data file about a matrix into its artifact directory.") {}
  pipeline::Input<pipeline::Matrix> m = input<pipeline::Matrix>("m", "The matrix to show.");
  pipeline::Output<pipeline::Text> summary = output<pipeline::Text>("summary", "One line about the matrix.");

  void run(pipeline::Context& ctx) const override {
    const Eigen::MatrixXd& data = ctx.get(m)->data;
    const auto& dir = ctx.artifacts();
    pipeline::io::write_file_atomic(dir / "heatmap.svg", heatmap_svg(data));
    pipeline::io::write_file_atomic(dir / "a <b>&\"odd\"</b> name.svg", heatmap_svg(data.transpose()));
    pipeline::io::write_file_atomic(dir / "gradient.png", gradient_png(64, 24));

    std::string md = "## Row statistics\n\nOne line per row of the matrix.\n\n| row | mean | max |\n|:---|---:|---:|\n";
    for (Eigen::Index r = 0; r < data.rows(); ++r)
      md += fmt::format("| {} | {:.3f} | {:.3f} |\n", r, data.row(r).mean(), data.row(r).maxCoeff());
    md += "| <script>alert('md')</script> | <img src=x onerror=alert(1)> | a \\| b |\n";
    pipeline::io::write_file_atomic(dir / "rows.md", md);

    pipeline::Table table;
    std::vector<double> first(data.rows());
    std::vector<std::string> names(data.rows());
    for (Eigen::Index r = 0; r < data.rows(); ++r) first[r] = data(r, 0), names[r] = fmt::format("<i>row {}</i>", r);
    table.add("name", names).add("first", first);
    pipeline::io::write_csv(dir / "first_column.csv", table);

    pipeline::io::write_json(dir / "nested" / "shape.json", {{"rows", data.rows()}, {"cols", data.cols()}});
    pipeline::io::write_file_atomic(ctx.results() / "headline.md",
                                    fmt::format("### Headline\n\n| rows | cols |\n|---|---|\n| {} | {} |\n", data.rows(), data.cols()));
    ctx.set(summary, pipeline::Text(fmt::format("{}x{} matrix", data.rows(), data.cols())));
  }
};

struct Fail : pipeline::Stage {
  Fail() : Stage("artifacts.fail", "Writes a plot, then fails with a message full of markup.") {}
  pipeline::Input<pipeline::Matrix> m = input<pipeline::Matrix>("m", "Any matrix.");
  pipeline::Output<pipeline::Matrix> out = output<pipeline::Matrix>("out", "Never set.");

  void run(pipeline::Context& ctx) const override {
    pipeline::io::write_file_atomic(ctx.artifacts() / "before_failing.svg", heatmap_svg(ctx.get(m)->data));
    throw pipeline::Error("<script>alert('error')</script> solver diverged at step 3 & gave up");
  }
};

}  // namespace

PIPE_PLUGIN("artifacts", "0.3.0", [](pipeline::Registry& r) {
  r.stage<Plot>();
  r.stage<Fail>();
})
