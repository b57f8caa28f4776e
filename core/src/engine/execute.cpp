#include "execute.h"

#include <pipe/context.h>
#include <pipe/error.h>

#include <fmt/format.h>
#include <spdlog/sinks/base_sink.h>

#include <mutex>

namespace pipeline {
inline namespace v0 {
namespace {

// Keeps the stage's warnings for the run record.
class WarningSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  std::vector<std::string> warnings;

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (msg.level >= spdlog::level::warn) warnings.emplace_back(msg.payload.data(), msg.payload.size());
  }
  void flush_() override {}
};

class ContextImpl final : public Context {
 public:
  explicit ContextImpl(const StageInvocation& inv)
      : inv_(inv), spec_(inv.stage->spec()), rng_(inv.seed), warnings_(std::make_shared<WarningSink>()) {
    std::vector<spdlog::sink_ptr> sinks = inv.sinks;
    sinks.push_back(warnings_);
    logger_ = std::make_shared<spdlog::logger>(inv.id, sinks.begin(), sinks.end());
    logger_->set_level(inv.level);
    outputs_.resize(spec_.outputs.size());
  }

  spdlog::logger& log() override { return *logger_; }
  void progress(double fraction, std::string_view note) override {
    if (inv_.progress) inv_.progress->update(inv_.id, fraction, std::string(note));
  }
  bool cancelled() const override { return inv_.cancel && inv_.cancel->load(std::memory_order_relaxed); }
  std::mt19937_64& rng() override { return rng_; }
  uint64_t seed() const override { return inv_.seed; }
  unsigned threads() const override { return inv_.threads; }
  const std::filesystem::path& artifacts() override {
    if (!artifacts_made_) {
      if (inv_.artifacts.empty()) throw Error("this run has no artifact directory");
      std::filesystem::create_directories(inv_.artifacts);
      artifacts_made_ = true;
    }
    return inv_.artifacts;
  }
  const std::string& stage_id() const override { return inv_.id; }

  StageOutcome finish() {
    for (size_t i = 0; i < outputs_.size(); ++i)
      if (!outputs_[i]) throw Error(fmt::format("stage did not set its output '{}'", spec_.outputs[i].name));
    logger_->flush();
    return StageOutcome{std::move(outputs_), std::move(warnings_->warnings), artifacts_made_};
  }

 protected:
  ValuePtr input_value(size_t port, size_t item) const override {
    const auto& values = inv_.inputs.at(port);
    return item < values.size() ? values[item] : nullptr;
  }
  size_t input_count(size_t port) const override { return inv_.inputs.at(port).size(); }
  const PortSpec& input_spec(size_t port) const override { return spec_.inputs.at(port); }
  void set_output(size_t port, ValuePtr value) override {
    if (port >= outputs_.size()) throw Error("output handle out of range");
    if (!value) throw Error(fmt::format("output '{}' set to nothing", spec_.outputs[port].name));
    const PortSpec& out = spec_.outputs[port];
    if (out.type != Value::kTypeName && out.type != value->type_name())
      throw Error(fmt::format("output '{}' set to a {}, but it is declared {}", out.name, value->type_name(), out.type));
    outputs_[port] = std::move(value);
  }
  const nlohmann::json& param_value(size_t index) const override { return inv_.params->at(spec_.params.at(index).name); }

 private:
  const StageInvocation& inv_;
  const StageSpec& spec_;
  std::mt19937_64 rng_;
  std::shared_ptr<WarningSink> warnings_;
  std::shared_ptr<spdlog::logger> logger_;
  std::vector<ValuePtr> outputs_;
  bool artifacts_made_ = false;
};

}  // namespace

StageOutcome execute_stage(const StageInvocation& invocation) {
  ContextImpl context(invocation);
  invocation.stage->run(context);
  return context.finish();
}

}  // namespace v0
}  // namespace pipeline
