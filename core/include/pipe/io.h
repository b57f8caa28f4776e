// File helpers shared by the core codecs and plugins' own codecs. Use these rather than
// writing another .npy or CSV reader.
#pragma once

#include <pipe/types.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace pipeline {
inline namespace v0 {
namespace io {

// NumPy .npy, version 1.0: little-endian float64, C order. 1-D arrays read as one column.
void write_npy(const std::filesystem::path& path, const Eigen::MatrixXd& m);
void write_npy_vector(const std::filesystem::path& path, const Eigen::VectorXd& v);
// Reads float64/float32/int64/int32 arrays of one or two dimensions, C or Fortran order.
Eigen::MatrixXd read_npy(const std::filesystem::path& path);

// CSV with a header row; numbers written so they read back bit-identical, and text cells that
// would read as numbers (a bottle named "1") in quotes.
void write_csv(const std::filesystem::path& path, const Table& table);
// A column is numeric when every cell parses as a number. Errors name the file and line.
Table read_csv(const std::filesystem::path& path);
// As read_csv, but a quoted cell is text, so its column is: what write_csv wrote reads back with
// its columns' kinds (the Table codec). Files of other tools, which may quote every cell, are
// read with read_csv.
Table read_csv_keeping_quoted_text(const std::filesystem::path& path);

// Writes a file atomically: a temporary beside it, then rename.
void write_file_atomic(const std::filesystem::path& path, const std::string& bytes);
std::string read_file(const std::filesystem::path& path);

void write_json(const std::filesystem::path& path, const nlohmann::json& j);
// Errors name the file and the parse position.
nlohmann::json read_json(const std::filesystem::path& path);

}  // namespace io
}  // namespace v0
}  // namespace pipeline
