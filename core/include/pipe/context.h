// Context: what a running stage sees. Typed inputs and parameters in, outputs out, and the
// services every stage needs: a logger, a progress reporter, a cancellation flag, an RNG
// seeded from the graph seed and the stage id, and a directory for plots and reports.
#pragma once

#include <pipe/error.h>
#include <pipe/stage.h>
#include <pipe/value.h>

#include <fmt/format.h>
#include <spdlog/logger.h>

#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace pipeline {
inline namespace v0 {

class PIPE_API Context {
 public:
  virtual ~Context() = default;

  // The value connected to a required input; throws pipeline::Error naming the port otherwise.
  template <class T>
  std::shared_ptr<const T> get(const Input<T>& in) const {
    return cast<T>(input_value(in.index, 0), in.index);
  }
  // Whether an optional input is connected.
  template <class T>
  bool has(const Input<T>& in) const {
    return input_count(in.index) > 0;
  }
  template <class T>
  std::vector<std::shared_ptr<const T>> get(const InputList<T>& in) const {
    std::vector<std::shared_ptr<const T>> values;
    for (size_t i = 0; i < input_count(in.index); ++i) values.push_back(cast<T>(input_value(in.index, i), in.index));
    return values;
  }

  template <class T>
  void set(const Output<T>& out, std::shared_ptr<const T> value) {
    set_output(out.index, std::move(value));
  }
  template <class T>
  void set(const Output<T>& out, T value) {
    set_output(out.index, std::make_shared<const T>(std::move(value)));
  }

  template <class T>
  T param(const Param<T>& p) const {
    const nlohmann::json& value = param_value(p.index);
    if constexpr (std::is_same_v<T, std::filesystem::path>) {
      return std::filesystem::path(value.get<std::string>());
    } else {
      return value.get<T>();
    }
  }

  // This stage's logger; its warnings are also kept in the run record.
  virtual spdlog::logger& log() = 0;
  // Reports progress in [0, 1] for the progress display; cheap to call often.
  virtual void progress(double fraction, std::string_view note = {}) = 0;
  virtual bool cancelled() const = 0;
  void check_cancelled() const {
    if (cancelled()) throw Cancelled();
  }
  // Deterministic for the graph seed and this stage's id, whatever the schedule.
  virtual std::mt19937_64& rng() = 0;
  virtual uint64_t seed() const = 0;
  // How many threads this stage may use for its own parallel loops.
  virtual unsigned threads() const = 0;
  // This stage's artifact directory (plots, reports), created on first use. The run report shows
  // its files in the stage's folded section.
  virtual const std::filesystem::path& artifacts() = 0;
  // Where the stage puts what a reader of the run comes for (a paper's table, its headline
  // figure): the folder `results` of artifacts(), which the report shows first, under Results.
  static constexpr const char* kResultsFolder = "results";
  std::filesystem::path results() {
    std::filesystem::path dir = artifacts() / kResultsFolder;
    std::filesystem::create_directories(dir);
    return dir;
  }
  virtual const std::string& stage_id() const = 0;

 protected:
  virtual ValuePtr input_value(size_t port, size_t item) const = 0;
  virtual size_t input_count(size_t port) const = 0;
  virtual const PortSpec& input_spec(size_t port) const = 0;
  virtual void set_output(size_t port, ValuePtr value) = 0;
  virtual const nlohmann::json& param_value(size_t index) const = 0;

 private:
  template <class T>
  std::shared_ptr<const T> cast(const ValuePtr& value, size_t port) const {
    if (!value) throw Error(fmt::format("input '{}' is not connected", input_spec(port).name));
    if constexpr (std::is_same_v<T, Value>) {
      return value;
    } else {
      auto typed = std::dynamic_pointer_cast<const T>(value);
      if (!typed)
        throw Error(fmt::format("input '{}' holds a {}, expected {}", input_spec(port).name, value->type_name(),
                                T::kTypeName));
      return typed;
    }
  }
};

}  // namespace v0
}  // namespace pipeline
