// The paper pipelines on bags laid out as the lab's drivers record them (issue 17): the simulated
// demonstrator recorded by pipelines/examples/ros.yaml's writer in the glove driver's layout
// (forces in newtons on /force_msg, unstamped orientations on /tac_glove_imutracker_raw) with
// vicon_bridge's bodies, then pipelines/mirroring-bags.yaml and compatibility-bags.yaml on those
// bags, end to end through `pipe run`.
#include "bag_io.h"

#include <pipe/io.h>
#include <pipe/types.h>

#include <geometry_msgs/PoseArray.h>

#include <gtest/gtest.h>

#include "ros_master.h"
#include "test_env.h"

#include <set>

namespace {

using namespace pipeline;
namespace fs = std::filesystem;

fs::path pipelines() { return pipe_test::source_dir() / "pipelines"; }

// Simulated demonstrations of `bottles` recorded as driver-style bags; returns their directory.
fs::path record_bags(const pipe_test::TempDir& tmp, const std::string& name, const std::string& bottles, int trials) {
  const auto r = pipe_test::run_pipe("run " + (pipelines() / "examples" / "ros.yaml").string() + " --cache-dir " +
                                         (tmp / "cache").string() + " --out " + (tmp / name).string() +
                                         " --set simulate.bottles=" + bottles + " --set simulate.trials=" + std::to_string(trials),
                                     tmp.path());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return tmp / name / "artifacts" / "record_demos" / "bags";
}

void expect_drivers_layout(const fs::path& bag) {
  rosbridge::BagReader b(bag);
  EXPECT_EQ(b.type("/force_msg"), "fsr_glove/glove");
  EXPECT_EQ(b.type("/tac_glove_imutracker_raw"), "geometry_msgs/PoseArray");
  EXPECT_EQ(b.type("/vicon/lid/lid"), "geometry_msgs/TransformStamped");
  bool stamped = false;
  b.each<geometry_msgs::PoseArray>("/tac_glove_imutracker_raw", [&](const geometry_msgs::PoseArray& m, const ros::Time&) {
    stamped = stamped || !m.header.stamp.isZero();
  });
  EXPECT_FALSE(stamped) << bag;
}

std::map<std::string, double> cells(const fs::path& table_csv, const std::string& column) {
  const Table t = io::read_csv(table_csv);
  std::map<std::string, double> out;
  for (size_t i = 0; i < t.rows(); ++i) out[t.strings("method")[i] + " " + t.strings("bottle")[i]] = t.numbers(column)[i];
  return out;
}

TEST(BagPipelines, MirroringRunsOnTheGloveDriversBags) {
  pipe_test::ros_loopback_environment();
  pipe_test::TempDir tmp;
  const fs::path bags = record_bags(tmp, "record", "[bottle1]", 8);  // mirroring.yaml's demonstrations
  ASSERT_EQ(std::distance(fs::directory_iterator(bags), fs::directory_iterator()), 8);
  expect_drivers_layout(*fs::directory_iterator(bags));

  // The simulator's glove runs at 40 Hz (the driver's own bags are read at its 50 Hz default), and
  // ros.yaml stamps its bags from a 2017 second.
  const auto r = pipe_test::run_pipe("run " + (pipelines() / "mirroring-bags.yaml").string() + " --cache-dir " +
                                         (tmp / "cache").string() + " --out " + (tmp / "mirroring").string() +
                                         " --set glove.path=" + bags.string() + " --set vicon.path=" + bags.string() +
                                         " --set glove.rate=40 --set glove.time_origin=1500000000 --set vicon.time_origin=1500000000",
                                     tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path out = tmp / "mirroring" / "outputs";
  // Through the firmware law once: the bags hold its output, glove.calibrate gives it its unit.
  const nlohmann::json streams = io::read_json(out / "glove" / "streams" / "index.json");
  ASSERT_EQ(streams.at("recordings").size(), 8u);
  for (const auto& e : streams.at("recordings")) EXPECT_EQ(e.at("force_unit"), "firmware") << e.at("id");
  const Eigen::MatrixXd f = io::read_npy(out / "forces" / "forces" / "0000_force.npy");
  EXPECT_GT(f.maxCoeff(), 1.0);
  EXPECT_LT(f.maxCoeff(), 200.0);  // newtons of a hand, not the law applied twice
  // Every demonstration reaches the goal, and Table 1 has both methods on the three bottles.
  EXPECT_EQ(io::read_json(out / "hoi" / "hoi" / "index.json").at("sequences").size(), 8u);
  const auto trials = cells(out / "table1" / "table.csv", "trials");
  for (const std::string method : {"mirroring", "baseline"})
    for (const std::string bottle : {"mirroring/1", "mirroring/2", "mirroring/3"})
      EXPECT_EQ(trials.count(method + " " + bottle), 1u) << method << " on " << bottle;
}

TEST(BagPipelines, CompatibilityRunsOnTheGloveDriversBags) {
  pipe_test::ros_loopback_environment();
  pipe_test::TempDir tmp;
  const fs::path bags = record_bags(tmp, "record", "[bottle1,bottle2,bottle3,bottle4,bottle5]", 1);
  ASSERT_EQ(std::distance(fs::directory_iterator(bags), fs::directory_iterator()), 7);  // bottle 5: three strategies

  // Fewer epochs and trials than the paper's run: this checks the bags go through, not the tables.
  std::string variant = "pipeline: compatibility-bags-test\nextends: " + (pipelines() / "compatibility-bags.yaml").string() +
                        "\nstages:\n";
  for (const std::string fold : {"", "_fold1", "_fold2", "_fold3", "_fold4"})
    variant += "  autoencoder" + fold + ": {with: {max_epochs: 30}}\n  planner" + fold + ": {with: {max_epochs: 30}}\n";
  for (const std::string method : {"td", "bu", "both"}) variant += "  " + method + ": {with: {trials: 2}}\n";  // bottles 1-5 each
  io::write_file_atomic(tmp / "variant.yaml", variant);

  const auto r = pipe_test::run_pipe("run " + (tmp / "variant.yaml").string() + " --cache-dir " + (tmp / "cache").string() +
                                         " --out " + (tmp / "compatibility").string() + " --set glove_streams.path=" +
                                         bags.string() + " --set vicon.path=" + bags.string() + " --set glove_streams.rate=40" +
                                         " --set glove_streams.time_origin=1500000000 --set vicon.time_origin=1500000000",
                                     tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path out = tmp / "compatibility" / "outputs";
  // One window pair per ground-truth segment of the bags' /execution_status.
  size_t segments = 0;
  const nlohmann::json streams = io::read_json(out / "glove_streams" / "streams" / "index.json");
  for (const auto& e : streams.at("recordings")) segments += e.at("segments").size();
  EXPECT_GT(segments, 20u);
  EXPECT_EQ(io::read_csv(out / "windows" / "windows" / "labels.csv").rows(), segments);
  const auto trials = cells(out / "tables" / "table.csv", "trials");
  EXPECT_EQ(trials.size(), 15u);
  for (const auto& [cell, n] : trials) EXPECT_EQ(n, 2) << cell;
}

}  // namespace
