#include "mat_windows.h"

#include <pipe/error.h>

#include <fmt/format.h>
#include <matio.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <memory>

namespace pipeline::glove {
namespace {

constexpr int kColumns = 163;
constexpr int kFirstFeature = 3;
constexpr int kNextActionColumn = 162;

struct MatFileCloser {
  void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct MatVarFree {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using MatFile = std::unique_ptr<mat_t, MatFileCloser>;
using MatVar = std::unique_ptr<matvar_t, MatVarFree>;

template <class T>
void copy_as_double(const matvar_t* var, Eigen::MatrixXd& m) {
  const T* data = static_cast<const T*>(var->data);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<double>(data[i]);
}

// Reads a real numeric matrix variable of any MATLAB class as doubles (the recordings store
// `windows` as double and the widths as integers). matio stores column-major, as Eigen does.
Eigen::MatrixXd read_numeric_matrix(mat_t* mat, const std::string& file, const char* name) {
  MatVar var(Mat_VarRead(mat, name));
  if (!var) throw Error(fmt::format("{}: no variable '{}' (or it cannot be read: truncated file?)", file, name));
  if (var->rank != 2)
    throw Error(fmt::format("{}: variable '{}' has {} dimensions, expected 2", file, name, var->rank));
  if (var->isComplex) throw Error(fmt::format("{}: variable '{}' is complex, expected real numbers", file, name));
  const auto rows = static_cast<Eigen::Index>(var->dims[0]);
  const auto cols = static_cast<Eigen::Index>(var->dims[1]);
  if (!var->data && rows * cols > 0) throw Error(fmt::format("{}: variable '{}' has no data", file, name));
  Eigen::MatrixXd m(rows, cols);
  if (rows * cols == 0) return m;
  switch (var->class_type) {
    case MAT_C_DOUBLE: copy_as_double<double>(var.get(), m); break;
    case MAT_C_SINGLE: copy_as_double<float>(var.get(), m); break;
    case MAT_C_INT8: copy_as_double<int8_t>(var.get(), m); break;
    case MAT_C_UINT8: copy_as_double<uint8_t>(var.get(), m); break;
    case MAT_C_INT16: copy_as_double<int16_t>(var.get(), m); break;
    case MAT_C_UINT16: copy_as_double<uint16_t>(var.get(), m); break;
    case MAT_C_INT32: copy_as_double<int32_t>(var.get(), m); break;
    case MAT_C_UINT32: copy_as_double<uint32_t>(var.get(), m); break;
    case MAT_C_INT64: copy_as_double<int64_t>(var.get(), m); break;
    case MAT_C_UINT64: copy_as_double<uint64_t>(var.get(), m); break;
    default: throw Error(fmt::format("{}: variable '{}' is not a numeric matrix", file, name));
  }
  return m;
}

double read_scalar(mat_t* mat, const std::string& file, const char* name) {
  Eigen::MatrixXd m = read_numeric_matrix(mat, file, name);
  if (m.size() != 1) throw Error(fmt::format("{}: variable '{}' should be a scalar, has {} values", file, name, m.size()));
  return m(0, 0);
}

std::string action_from_file_name(const std::filesystem::path& file) {
  const std::string stem = file.stem().string();
  const std::string suffix = "_windows";
  if (stem.size() <= suffix.size() || stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) != 0)
    throw Error(fmt::format("{}: cannot tell the action from the file name (expected <action>_windows.mat)",
                            file.string()));
  return stem.substr(0, stem.size() - suffix.size());
}

int action_index_or_throw(const std::string& name, const std::string& file) {
  const int index = human_action_index(name);
  if (index <= 0)
    throw Error(fmt::format("{}: '{}' is not an action of the 13-entry vocabulary", file, name));
  return index;
}

}  // namespace

HumanWindows read_window_file(const std::filesystem::path& path, const WindowFileOptions& options) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("{}: no such file", file));
  const int action = action_index_or_throw(options.action.empty() ? action_from_file_name(path) : options.action, file);

  MatFile mat(Mat_Open(file.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw Error(fmt::format("{}: not a readable MATLAB .mat file", file));

  const double pose_width = read_scalar(mat.get(), file, "pose_window_width");
  const double force_width = read_scalar(mat.get(), file, "force_window_width");
  if (pose_width != HumanWindows::kPoseWidth || force_width != HumanWindows::kForceWidth)
    throw Error(fmt::format("{}: pose_window_width {} and force_window_width {}, expected {} and {}", file,
                            pose_width, force_width, HumanWindows::kPoseWidth, HumanWindows::kForceWidth));

  const Eigen::MatrixXd w = read_numeric_matrix(mat.get(), file, "windows");
  if (w.cols() != kColumns)
    throw Error(fmt::format("{}: variable 'windows' has {} columns, expected {}", file, w.cols(), kColumns));
  if (w.rows() % 2 != 0)
    throw Error(fmt::format("{}: variable 'windows' has an odd number of rows ({}); rows come in pre/post pairs",
                            file, w.rows()));
  for (Eigen::Index r = 0; r < w.rows(); ++r)
    for (Eigen::Index c = 0; c < w.cols(); ++c)
      if (!std::isfinite(w(r, c)))
        throw Error(fmt::format("{}: variable 'windows' row {} column {} is {}", file, r, c, w(r, c)));

  const Eigen::Index pairs = w.rows() / 2;
  HumanWindows out;
  out.pre.resize(pairs, HumanWindows::kFeatures);
  out.post.resize(pairs, HumanWindows::kFeatures);
  out.action = Eigen::VectorXi::Constant(pairs, action);
  out.next_action.resize(pairs);
  out.pre_time.resize(pairs);
  out.post_time.resize(pairs);
  out.pre_frame.resize(pairs);
  out.post_frame.resize(pairs);
  out.source.assign(static_cast<size_t>(pairs), path.filename().string());
  for (Eigen::Index i = 0; i < pairs; ++i) {
    const Eigen::Index pre = 2 * i, post = 2 * i + 1;
    out.pre.row(i) = w.row(pre).segment(kFirstFeature, HumanWindows::kFeatures);
    out.post.row(i) = w.row(post).segment(kFirstFeature, HumanWindows::kFeatures);
    out.pre_time(i) = w(pre, 0) + 1e-9 * w(pre, 1);
    out.post_time(i) = w(post, 0) + 1e-9 * w(post, 1);
    out.pre_frame(i) = static_cast<int>(w(pre, 2));
    out.post_frame(i) = static_cast<int>(w(post, 2));
    const double next = w(pre, kNextActionColumn);
    // The recordings mark the last action of a demonstration (pull) with -1: nothing followed,
    // which the 13-entry scheme calls "end" (0).
    if (next != std::floor(next) || next < -1 || next >= static_cast<double>(kHumanActions.size()))
      throw Error(fmt::format("{}: variable 'windows' row {} column {}: next action {} is not an index of the "
                              "13-entry vocabulary",
                              file, pre, kNextActionColumn, next));
    out.next_action(i) = next < 0 ? 0 : static_cast<int>(next);
  }
  return out;
}

HumanWindows read_window_files(const std::vector<std::filesystem::path>& files) {
  std::vector<HumanWindows> parts;
  Eigen::Index total = 0;
  for (const auto& file : files) {
    parts.push_back(read_window_file(file));
    total += parts.back().pairs();
  }
  HumanWindows out;
  out.pre.resize(total, HumanWindows::kFeatures);
  out.post.resize(total, HumanWindows::kFeatures);
  out.action.resize(total);
  out.next_action.resize(total);
  out.pre_time.resize(total);
  out.post_time.resize(total);
  out.pre_frame.resize(total);
  out.post_frame.resize(total);
  Eigen::Index at = 0;
  for (const HumanWindows& p : parts) {
    const Eigen::Index n = p.pairs();
    out.pre.middleRows(at, n) = p.pre;
    out.post.middleRows(at, n) = p.post;
    out.action.segment(at, n) = p.action;
    out.next_action.segment(at, n) = p.next_action;
    out.pre_time.segment(at, n) = p.pre_time;
    out.post_time.segment(at, n) = p.post_time;
    out.pre_frame.segment(at, n) = p.pre_frame;
    out.post_frame.segment(at, n) = p.post_frame;
    out.source.insert(out.source.end(), p.source.begin(), p.source.end());
    at += n;
  }
  return out;
}

std::vector<std::filesystem::path> list_window_files(const std::filesystem::path& directory) {
  if (!std::filesystem::is_directory(directory)) throw Error(fmt::format("{}: no such directory", directory.string()));
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.size() > 12 && name.compare(name.size() - 12, 12, "_windows.mat") == 0)
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(fmt::format("{}: no *_windows.mat files", directory.string()));
  return files;
}

}  // namespace pipeline::glove
