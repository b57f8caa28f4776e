// The value types the core ships. Domain types that plugins exchange (meshes, force frames,
// grammars, ...) live in the shared vocabulary, <pipe/vocab/...>.
#pragma once

#include <pipe/value.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace pipeline {
inline namespace v0 {

// A dense double matrix; stored as NumPy .npy (np.load reads it).
struct PIPE_API Matrix : Value {
  PIPE_VALUE_TYPE("Matrix");
  Matrix() = default;
  explicit Matrix(Eigen::MatrixXd m) : data(std::move(m)) {}
  Eigen::MatrixXd data;
};

// A dense double vector; stored as a one-dimensional .npy.
struct PIPE_API Vector : Value {
  PIPE_VALUE_TYPE("Vector");
  Vector() = default;
  explicit Vector(Eigen::VectorXd v) : data(std::move(v)) {}
  Eigen::VectorXd data;
};

// Named columns of equal length, each numeric or text; stored as CSV with a header row.
struct PIPE_API Table : Value {
  PIPE_VALUE_TYPE("Table");
  using Column = std::variant<std::vector<double>, std::vector<std::string>>;
  std::vector<std::string> names;
  std::vector<Column> columns;

  Table& add(std::string name, std::vector<double> values);
  Table& add(std::string name, std::vector<std::string> values);
  size_t rows() const;
  // Throws pipeline::Error naming the column when it is missing or of the other kind.
  const std::vector<double>& numbers(const std::string& name) const;
  const std::vector<std::string>& strings(const std::string& name) const;
  bool has(const std::string& name) const;
};

struct PIPE_API Text : Value {
  PIPE_VALUE_TYPE("Text");
  Text() = default;
  explicit Text(std::string s) : text(std::move(s)) {}
  std::string text;
};

struct PIPE_API Json : Value {
  PIPE_VALUE_TYPE("Json");
  Json() = default;
  explicit Json(nlohmann::json j) : json(std::move(j)) {}
  nlohmann::json json;
};

// A path to a file or directory on disk; its cache identity is the file's content.
struct PIPE_API Path : Value {
  PIPE_VALUE_TYPE("Path");
  Path() = default;
  explicit Path(std::filesystem::path p) : path(std::move(p)) {}
  std::filesystem::path path;
};

// A discrete distribution, symbol -> probability; its JSON form is {"symbol": probability}.
struct PIPE_API Distribution : Value {
  PIPE_VALUE_TYPE("Distribution");
  Distribution() = default;
  explicit Distribution(std::map<std::string, double> p) : probabilities(std::move(p)) {}
  std::map<std::string, double> probabilities;
  // The most probable symbol (the first in name order on a tie); throws when empty.
  const std::string& argmax() const;
};

}  // namespace v0
}  // namespace pipeline
