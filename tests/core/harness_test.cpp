// pipeline::testing::run_stage behaves as the engine does.
#include "test_stages.h"

#include <pipe/testing.h>

#include <gtest/gtest.h>

using namespace pipeline;

TEST(Harness, RunsAStageWithDefaultsAndChecksParameters) {
  auto registry = pipe_test::make_test_registry();
  auto stage = registry->stage("test.params")->factory();
  auto result = pipeline::testing::run_stage(*stage, {}, {{"count", 4}, {"mode", "exact"}});
  const auto& j = result.get<Json>("out")->json;
  EXPECT_EQ(j["count"], 4);
  EXPECT_EQ(j["mode"], "exact");
  EXPECT_EQ(j["rate"], 0.5);
  try {
    pipeline::testing::run_stage(*stage, {}, {{"count", 400}, {"nope", 1}});
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("400 is above the maximum 100"), std::string::npos) << what;
    EXPECT_NE(what.find("has no parameter 'nope'"), std::string::npos) << what;
  }
}

TEST(Harness, ChecksInputsAndSeedsTheRng) {
  auto registry = pipe_test::make_test_registry();
  auto add = registry->stage("test.add")->factory();
  auto m = std::make_shared<const Matrix>(Eigen::MatrixXd::Ones(2, 2));
  auto sum = pipeline::testing::run_stage(*add, {{"a", {m}}, {"b", {m}}}).get<Matrix>("sum");
  EXPECT_EQ(sum->data, 2 * Eigen::MatrixXd::Ones(2, 2));
  EXPECT_THROW(pipeline::testing::run_stage(*add, {{"a", {m}}}), Error);
  EXPECT_THROW(pipeline::testing::run_stage(*add, {{"a", {m}}, {"b", {std::make_shared<const Text>("x")}}}), Error);
  auto source = registry->stage("test.source")->factory();
  auto one = pipeline::testing::run_stage(*source, {}, {}, 5).get<Matrix>("out")->data;
  auto two = pipeline::testing::run_stage(*source, {}, {}, 5).get<Matrix>("out")->data;
  auto other = pipeline::testing::run_stage(*source, {}, {}, 6).get<Matrix>("out")->data;
  EXPECT_EQ(one, two);
  EXPECT_NE(one, other);
}
