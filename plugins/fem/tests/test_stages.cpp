// The stages through the engine's test harness: the clamped block from parameters, and the
// errors a bad load case or a lid mechanism without its bottle must give.
#include "meshing_stages.h"
#include "primitives_stage.h"
#include "solve_stage.h"

#include <pipe/testing.h>

#include <gtest/gtest.h>

#include <cmath>

namespace pipeline::fem {
namespace {

std::shared_ptr<const TetMesh> block() {
  BoxStage box;
  auto surface = testing::run_stage(box, {}, {{"size", {0.02, 0.02, 0.06}}, {"divisions", {1, 1, 1}}})
                     .get<TriangleMesh>("surface");
  TetrahedralizeStage tet;
  return testing::run_stage(tet, {{"surface", {surface}}},
                            {{"max_volume", 1.2e-8}, {"preserve_surface", false}, {"cache", false}})
      .get<TetMesh>("mesh");
}

TEST(FemStages, ClampedBlockFromParameters) {
  auto mesh = block();
  EXPECT_GT(mesh->tets.rows(), 3000);
  SolveStage solve;
  nlohmann::json params = {
      {"young_modulus", 1e6},
      {"poisson_ratio", 0.35},
      {"relative_tolerance", 1e-10},
      {"boundary",
       {{"bottom", {{"plane", {0, 0, 1, 0}}, {"displacement", {0, 0, 0}}}},
        {"top", {{"plane", {0, 0, 1, 0.06}}, {"displacement", {0, 0, -0.006}}}}}}};
  auto result = testing::run_stage(solve, {{"mesh", {mesh}}}, params);
  auto reactions = result.get<Table>("reactions");
  const auto& region = reactions->strings("region");
  const auto& fz = reactions->numbers("fz");
  ASSERT_EQ(region.size(), 2u);
  const size_t top = region[0] == "top" ? 0 : 1;
  // 10% compression of a 1 MPa block of 4 cm^2, stiffened by the clamped ends: about -45 N.
  EXPECT_LT(fz[top], -40);
  EXPECT_GT(fz[top], -50);
  EXPECT_NEAR(fz[0] + fz[1], 0, 1e-8 * std::abs(fz[top]));  // no body force: the supports balance
  auto u = result.get<Matrix>("displacement");
  EXPECT_NEAR(u->data.col(2).minCoeff(), -0.006, 1e-12);
  EXPECT_GE(result.get<Json>("stats")->json.at("newton_iterations").get<int>(), 2);
  // A rerun gives the same output to the byte: no timings in it (they are in the log).
  auto again = testing::run_stage(solve, {{"mesh", {mesh}}}, params);
  EXPECT_EQ(again.get<Json>("stats")->json.dump(), result.get<Json>("stats")->json.dump());
  EXPECT_EQ(again.get<Matrix>("displacement")->data, u->data);
}

TEST(FemStages, BadLoadCasesAreErrors) {
  auto mesh = block();
  SolveStage solve;
  auto error = [&](const nlohmann::json& boundary) {
    try {
      testing::run_stage(solve, {{"mesh", {mesh}}}, {{"boundary", boundary}});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error({{"lid", {{"plane", {0, 0, 1, 0.5}}, {"displacement", {0, 0, 0}}}}}).find("boundary.lid selects no boundary face"),
            std::string::npos);
  EXPECT_NE(error({{"a", {{"marker", 1}, {"plane", {0, 0, 1, 0}}, {"displacement", {0, 0, 0}}}}}).find("exactly one of 'plane'"),
            std::string::npos);
  EXPECT_NE(error({{"a", {{"plane", {0, 0, 1, 0}}, {"displacment", {0, 0, 0}}}}}).find("unknown field 'displacment'"),
            std::string::npos);
  EXPECT_NE(error({{"a", {{"plane", {0, 0, 1, 0}}, {"traction", {0, 0}}}}}).find("boundary.a.traction must be a list of 3"),
            std::string::npos);
  EXPECT_NE(error(nlohmann::json::object()).find("'boundary' is empty"), std::string::npos);
  // Only a traction, no support: the body floats and Newton cannot find an equilibrium.
  EXPECT_NE(error({{"push", {{"plane", {0, 0, 1, 0.06}}, {"traction", {0, 0, -1000}}}}}), "");
}

TEST(FemStages, ALidMechanismNeedsAPushToOpenBottle) {
  auto mesh = block();
  SimulatePrimitivesStage primitives;
  auto error = [&](const testing::Inputs& inputs) {
    try {
      testing::run_stage(primitives, inputs, {{"base", "lid_mechanism"}, {"bottle", "mirroring/3"}});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error({{"mesh", {mesh}}}).find("base lid_mechanism needs input 'world'"), std::string::npos);
  auto world = std::make_shared<BottleWorld>();
  BottleSpec plain;
  plain.paper = "mirroring";
  plain.number = 3;
  world->bottles.push_back(plain);
  EXPECT_NE(error({{"mesh", {mesh}}, {"world", {world}}}).find("bottle 'mirroring/3' has no push-to-open lid"),
            std::string::npos);
}

}  // namespace
}  // namespace pipeline::fem
