#include "core_types.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/types.h>

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {
namespace {

template <class T>
const T& as(const Value& v) {
  return static_cast<const T&>(v);
}

}  // namespace

void register_core_types(Registry& r) {
  r.value_type<Value>("Any value type (used by ports that accept every type).");
  r.value_type<Matrix>("Dense double matrix, stored as NumPy .npy.",
                       Codec{1, 1, "npy", [](const Value& v, const std::filesystem::path& p) { io::write_npy(p, as<Matrix>(v).data); },
                             [](const std::filesystem::path& p, int) -> ValuePtr {
                               return std::make_shared<const Matrix>(io::read_npy(p));
                             }});
  r.value_type<Vector>("Dense double vector, stored as a one-dimensional .npy.",
                       Codec{1, 1, "npy",
                             [](const Value& v, const std::filesystem::path& p) { io::write_npy_vector(p, as<Vector>(v).data); },
                             [](const std::filesystem::path& p, int) -> ValuePtr {
                               Eigen::MatrixXd m = io::read_npy(p);
                               if (m.cols() != 1) throw Error(fmt::format("{}: expected a vector, found {} columns", p.string(), m.cols()));
                               return std::make_shared<const Vector>(Eigen::VectorXd(m.col(0)));
                             }});
  r.value_type<Table>("Named numeric or text columns, stored as CSV with a header row.",
                      // Version 2 quotes text cells that read as numbers, and reads a quoted column as text
                      // (version 1 wrote a text column of numerals as bare numbers: it read back numeric).
                      Codec{2, 1, "csv", [](const Value& v, const std::filesystem::path& p) { io::write_csv(p, as<Table>(v)); },
                            [](const std::filesystem::path& p, int) -> ValuePtr {
                              return std::make_shared<const Table>(io::read_csv_keeping_quoted_text(p));
                            }});
  r.value_type<Text>("Plain text.",
                     Codec{1, 1, "txt", [](const Value& v, const std::filesystem::path& p) { io::write_file_atomic(p, as<Text>(v).text); },
                           [](const std::filesystem::path& p, int) -> ValuePtr { return std::make_shared<const Text>(io::read_file(p)); }});
  r.value_type<Json>("A JSON document.",
                     Codec{1, 1, "json", [](const Value& v, const std::filesystem::path& p) { io::write_json(p, as<Json>(v).json); },
                           [](const std::filesystem::path& p, int) -> ValuePtr { return std::make_shared<const Json>(io::read_json(p)); }});
  r.value_type<Path>("A path to a file or directory, stored as {\"path\": ...}.",
                     Codec{1, 1, "json",
                           [](const Value& v, const std::filesystem::path& p) {
                             io::write_json(p, nlohmann::json{{"path", as<Path>(v).path.string()}});
                           },
                           [](const std::filesystem::path& p, int) -> ValuePtr {
                             const auto j = io::read_json(p);
                             if (!j.is_object() || !j.contains("path") || !j["path"].is_string())
                               throw Error(fmt::format("{}: expected {{\"path\": \"...\"}}", p.string()));
                             return std::make_shared<const Path>(j["path"].get<std::string>());
                           }});
  r.value_type<Distribution>(
      "A discrete distribution, stored as a JSON object {\"symbol\": probability}.",
      Codec{1, 1, "json",
            [](const Value& v, const std::filesystem::path& p) { io::write_json(p, nlohmann::json(as<Distribution>(v).probabilities)); },
            [](const std::filesystem::path& p, int) -> ValuePtr {
              const auto j = io::read_json(p);
              if (!j.is_object()) throw Error(fmt::format("{}: expected a JSON object {{\"symbol\": probability}}", p.string()));
              std::map<std::string, double> probabilities;
              for (auto it = j.begin(); it != j.end(); ++it) {
                if (!it.value().is_number())
                  throw Error(fmt::format("{}: probability of '{}' is not a number", p.string(), it.key()));
                probabilities[it.key()] = it.value().get<double>();
              }
              return std::make_shared<const Distribution>(std::move(probabilities));
            }});
}

}  // namespace v0
}  // namespace pipeline
