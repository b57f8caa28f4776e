// Interface value types (a planning term): a plugin's implementation is saved by the codec it
// registers, beside a manifest naming it, and read back by the loaded plugin that registered it;
// such values are cached like any other; manifests no loaded plugin reads are refused naming
// the file and the field.
#include "test_stages.h"
#include "engine/implementation_codec.h"
#include "engine/value_files.h"
#include "test_env.h"

#include <pipe/io.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>

using namespace pipeline;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
namespace fs = std::filesystem;

namespace {

// Behaviour behind an interface, as TopDownTerm and BottomUpTerm are.
struct Scaler : Value {
  PIPE_VALUE_TYPE("TestScaler");
  virtual double apply(double x) const = 0;
};

struct Linear final : Scaler {
  explicit Linear(double f) : factor(f) {}
  double apply(double x) const override { return factor * x; }
  double factor;
};

// An implementation nobody registers a codec for.
struct Identity final : Scaler {
  double apply(double x) const override { return x; }
};

Codec linear_codec() {
  return Codec{2, 1, "",
               [](const Value& v, const fs::path& dir) {
                 io::write_json(dir / "factor.json", {{"factor", dynamic_cast<const Linear&>(v).factor}});
               },
               [](const fs::path& dir, int) -> ValuePtr {
                 return std::make_shared<Linear>(io::read_json(dir / "factor.json").at("factor").get<double>());
               }};
}

std::atomic<int> made{0}, used{0};

struct MakeScaler : Stage {
  MakeScaler() : Stage("test.make_scaler", "A scaler (saved: Linear, else Identity).") {}
  Output<Scaler> scaler = output<Scaler>("scaler", "The scaler.");
  Param<double> factor = param("factor", 2.0, "Linear's factor.");
  Param<bool> saved = param("saved", true, "Make the implementation that has a codec.");
  void run(Context& ctx) const override {
    ++made;
    if (ctx.param(saved)) ctx.set(scaler, std::shared_ptr<const Scaler>(std::make_shared<Linear>(ctx.param(factor))));
    else ctx.set(scaler, std::shared_ptr<const Scaler>(std::make_shared<Identity>()));
  }
};

struct UseScaler : Stage {
  UseScaler() : Stage("test.use_scaler", "Applies a scaler to 1.") {}
  Input<Scaler> scaler = input<Scaler>("scaler", "The scaler.");
  Output<Matrix> out = output<Matrix>("out", "scaler(1), 1 x 1.");
  void run(Context& ctx) const override {
    ++used;
    ctx.set(out, Matrix(Eigen::MatrixXd::Constant(1, 1, ctx.get(scaler)->apply(1))));
  }
};

std::unique_ptr<HostRegistry> registry_with_scaler() {
  auto r = pipe_test::make_test_registry();
  r->value_type<Scaler>("A test interface.");
  r->begin_plugin("test", "1.0", "test-plugin.so");
  r->implementation<Scaler, Linear>("test.linear", linear_codec());
  r->stage<MakeScaler>();
  r->stage<UseScaler>();
  r->end_plugin();
  EXPECT_TRUE(r->errors().empty()) << r->errors().front();
  return r;
}

StageStatus status_of(const RunReport& r, const std::string& id) {
  for (const auto& s : r.stages)
    if (s.id == id) return s.status;
  return StageStatus::NotRun;
}

const char* kGraph = R"(pipeline: scalers
stages:
  make: {use: test.make_scaler, with: {factor: 2.5}}
  use: {use: test.use_scaler, in: {scaler: make.scaler}}
)";

}  // namespace

TEST(Implementations, ValueIsTheImplementationsFilesBesideAManifestNamingIt) {
  auto registry = registry_with_scaler();
  const ValueType* type = registry->value_type("TestScaler");
  ASSERT_TRUE(type && type->info.codec);
  pipe_test::TempDir dir;
  const fs::path payload = dir / payload_name("scaler", *type->info.codec);
  write_value(Linear(2.5), *type, payload);
  EXPECT_EQ(io::read_json(payload / kImplementationManifest),
            (nlohmann::json{{"type", "TestScaler"}, {"implementation", "test.linear"}, {"version", 2}, {"plugin", "test"},
                            {"plugin_version", "1.0"}}));
  EXPECT_TRUE(fs::exists(payload / "factor.json"));
  EXPECT_EQ(io::read_json(payload.string() + ".meta.json")["type"], "TestScaler");
  const auto back = std::dynamic_pointer_cast<const Linear>(read_value(payload, "TestScaler", *registry));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->apply(3), Linear(2.5).apply(3));
  // A port accepting any value reads it through the sidecar too.
  EXPECT_TRUE(std::dynamic_pointer_cast<const Linear>(read_value(payload, Value::kTypeName, *registry)));
}

TEST(Implementations, ManifestsNoLoadedPluginReadsAreRefusedNamingFileAndField) {
  auto registry = registry_with_scaler();
  const ValueType* type = registry->value_type("TestScaler");
  pipe_test::TempDir dir;
  const fs::path payload = dir / "scaler";
  write_value(Linear(2.5), *type, payload);
  const fs::path manifest = payload / kImplementationManifest;
  const nlohmann::json good = io::read_json(manifest);
  // Reading with one field of the manifest changed (null: removed) fails with `message`.
  auto refused = [&](const std::string& field, const nlohmann::json& value, const std::string& message) {
    nlohmann::json m = good;
    if (value.is_null()) m.erase(field);
    else m[field] = value;
    io::write_json(manifest, m);
    EXPECT_THAT([&] { read_value(payload, "TestScaler", *registry); }, ThrowsMessage<Error>(HasSubstr(message)));
  };
  refused("implementation", "other.scaler",
          manifest.string() + ": field 'implementation': no loaded plugin provides 'other.scaler' (written by plugin 'test'); "
                              "loaded implementations of TestScaler: test.linear");
  refused("version", 3, manifest.string() + ": field 'version': test.linear format version 3; plugin 'test' 1.0 reads versions 1 to 2");
  refused("version", 0, manifest.string() + ": field 'version': test.linear format version 0");
  refused("version", nullptr, manifest.string() + ": field 'version' is missing or not an integer");
  refused("type", "TopDownTerm", manifest.string() + ": field 'type' is 'TopDownTerm', expected 'TestScaler'");
  io::write_json(manifest, good);
  EXPECT_EQ(std::dynamic_pointer_cast<const Linear>(read_value(payload, "TestScaler", *registry))->factor, 2.5);
  fs::remove(manifest);
  EXPECT_THAT([&] { read_value(payload, "TestScaler", *registry); },
              ThrowsMessage<Error>(HasSubstr(payload.string() + ": no manifest.json saying which implementation of TestScaler the "
                                                                "directory holds")));
}

TEST(Implementations, AnImplementationWithoutACodecStaysInMemory) {
  auto registry = registry_with_scaler();
  EXPECT_TRUE(registry->can_write(Linear(1)));
  EXPECT_FALSE(registry->can_write(Identity()));
  pipe_test::TempDir dir;
  EXPECT_THAT([&] { write_value(Identity(), *registry->value_type("TestScaler"), dir / "s"); },
              ThrowsMessage<Error>(HasSubstr("this TestScaler (class (anonymous namespace)::Identity) cannot be written: no loaded "
                                             "plugin registers a codec for that implementation (implementations with one: "
                                             "test.linear)")));
  // An interface no plugin implements keeps no codec at all.
  EXPECT_FALSE(pipe_test::make_test_registry()->value_type("TestHandle")->info.codec);
}

TEST(Implementations, RegistrationsThatCouldNotBeReadBackAreRefused) {
  auto registry = pipe_test::make_test_registry();
  registry->value_type<Scaler>("A test interface.");
  registry->begin_plugin("test", "1.0", "test-plugin.so");
  registry->implementation<Scaler, Linear>("other.linear", linear_codec());
  registry->implementation<Matrix, Matrix>("test.matrix", linear_codec());
  Codec file_codec = linear_codec();
  file_codec.extension = "json";
  registry->implementation<Scaler, Linear>("test.file", file_codec);
  registry->implementation<Scaler, Linear>("test.linear", linear_codec());
  registry->implementation<Scaler, Linear>("test.linear_again", linear_codec());
  registry->implementation<Scaler, Identity>("test.linear", linear_codec());
  registry->end_plugin();
  const auto& errors = registry->errors();
  ASSERT_EQ(errors.size(), 5u);
  EXPECT_NE(errors[0].find("implementation 'other.linear' must be named 'test.<implementation>' in plugin 'test'"), std::string::npos);
  EXPECT_NE(errors[1].find("the type has its own codec"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find("its codec must write a directory"), std::string::npos) << errors[2];
  EXPECT_NE(errors[3].find("test-plugin.so already registers that class"), std::string::npos) << errors[3];
  EXPECT_NE(errors[4].find("test-plugin.so already registers that name"), std::string::npos) << errors[4];
  EXPECT_EQ(registry->implementation_names("TestScaler"), std::vector<std::string>{"test.linear"});
}

TEST(Implementations, ASavedImplementationIsCachedAcrossRegistries) {
  pipe_test::TempDir dir;
  made = used = 0;
  {
    auto registry = registry_with_scaler();
    const RunReport first = pipe_test::run_quietly(pipe_test::graph_from_text(*registry, kGraph), *registry, dir.path());
    ASSERT_EQ(first.exit_code, 0);
    EXPECT_EQ(status_of(first, "make"), StageStatus::Ran);
  }
  // A new process: another registry, the same cache.
  auto registry = registry_with_scaler();
  const RunReport second = pipe_test::run_quietly(pipe_test::graph_from_text(*registry, kGraph), *registry, dir.path());
  ASSERT_EQ(second.exit_code, 0);
  EXPECT_EQ(status_of(second, "make"), StageStatus::Cached);
  EXPECT_EQ(status_of(second, "use"), StageStatus::Cached);
  EXPECT_EQ(made, 1);
  EXPECT_EQ(used, 1);
  const auto cached = std::dynamic_pointer_cast<const Linear>(second.outputs[0][0]);
  ASSERT_TRUE(cached);
  EXPECT_EQ(cached->factor, 2.5);
}

TEST(Implementations, AnUnsavedImplementationRerunsWithoutFailingTheRun) {
  pipe_test::TempDir dir;
  made = used = 0;
  auto registry = registry_with_scaler();
  const Graph g = pipe_test::graph_from_text(*registry, kGraph, {"make.saved=false"});
  const RunReport first = pipe_test::run_quietly(g, *registry, dir.path());
  const RunReport second = pipe_test::run_quietly(g, *registry, dir.path());
  ASSERT_EQ(second.exit_code, 0);
  EXPECT_EQ(status_of(second, "make"), StageStatus::Ran);
  EXPECT_EQ(made, 2);
  // Its consumer is keyed on what made the value, so it is still served from the cache.
  EXPECT_EQ(status_of(second, "use"), StageStatus::Cached);
  EXPECT_EQ(first.hashes[0], second.hashes[0]);
}
