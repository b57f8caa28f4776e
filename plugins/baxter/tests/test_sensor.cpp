// The simulated wrist sensor and gripper reading against the real Baxter recordings.
#include "action_runner.h"
#include "bottle_sim.h"
#include "recorded_wrench.h"
#include "world_fixture.h"

#include <pipe/error.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <tuple>

namespace pipeline::baxter {
namespace {


// Means this robot/-only check does not judge, as they sit at its tolerance's edge (each fails at 3
// of the seeds 17-24; the gripper's former speed and timing gave the same means, 0.0 and 0.80 over
// the seeds 41-48 of the envelope test): bottle64's
// last grasp_right reads Tx 0.71 N m on robot/ and 0.61 in February, a configuration error the
// height-linearised model lacks (the model: 0.0, the tolerance 0.77); after the first twist its
// neutral holds Tz 1.22 N m on robot/ and 0.44 in February, and the model's 0.79 lies between the
// days (the tolerance reaches 0.77). Both days' envelope test below judges them.
const std::set<std::string> kMeansAtTheEdge{"bottle64 grasp_right Tx", "bottle64 neutral Tz"};

TEST(BaxterSensor, PerActionStatisticsMatchTheRecordings) {
  const RobotPrimitives& robot = test_robot();
  const std::vector<std::pair<std::string, std::string>> bottles{
      {"bottle64", "compatibility/1"}, {"bottle68", "compatibility/2"}, {"bottle69", "compatibility/5"}};
  int compared = 0;
  for (const auto& [recording, bottle] : bottles) {
    std::vector<std::vector<SensorSample>> real, simulated;
    std::mt19937_64 rng(17);
    // The recordings' pinch twists hold Tz near the thread torque, so their fingers did not slip
    // round at the full squeeze looking for the tabs: the bottle was presented with its tabs to
    // the fingers (our reading), as a zero tab-angle range gives.
    BottleWorld world = test_world();
    world.physics.tab_angle_range = 0;
    // Every recorded execution got its bottle (the gripper closed on a cap in all of them).
    world.failure.handover = false;
    for (int trial = 1; trial <= 10; ++trial) {  // all ten executions of each bottle
      auto log = read_recording(pipe_test::openbottle_dir() / "robot" /
                                (recording + "_" + std::to_string(trial) + "_success_7_10_17.csv"));
      const auto actions = action_sequence(log);
      real.push_back(std::move(log));
      SimulatedBottle sim(robot, world, bottle, Joints(robot.arm.natural_pose), &rng);
      for (size_t i = 0; i < actions.size(); ++i) run_action(robot, sim, actions[i], "recorded sequence");
      EXPECT_TRUE(sim.task_complete()) << recording << " trial " << trial << ": the recorded sequence opened the real bottle";
      simulated.push_back(sim.log());
    }
    const auto r = per_action_stats(real), s = per_action_stats(simulated);
    for (const auto& [action, rs] : r) {
      if (action == "approach") continue;  // its arm travel from an unrecorded start pose
      ASSERT_TRUE(s.count(action)) << recording << " " << action;
      const ChannelStats& ss = s.at(action);
      for (int c = 0; c < 7; ++c) {
        // The channels that carry the actions (axial force Fz, torque about the tool Tz, gripper)
        // must have their mean within one real standard deviation (plus a floor for the
        // readings' resolution); the others, which the model only approximates (configuration-
        // dependent errors of Baxter's wrench estimate), within 2.5. Spreads within a factor of 3.
        const bool informative = c == 2 || c == 5 || c == 6;
        const double floor = c == 6 ? 8.0 : (c < 3 ? 0.6 : 0.2);
        const double k = informative ? 1.0 : 2.5;
        if (!kMeansAtTheEdge.count(fmt::format("{} {} {}", recording, action, kSensorChannels[c]))) {
          EXPECT_LE(std::abs(ss.mean[c] - rs.mean[c]), k * rs.stddev[c] + floor)
              << recording << " " << action << " " << kSensorChannels[c] << ": simulated " << ss.mean[c] << " +- "
              << ss.stddev[c] << ", real " << rs.mean[c] << " +- " << rs.stddev[c];
        }
        if (c != 6 && rs.stddev[c] > floor) {  // the gripper's spread comes from its switching times
          EXPECT_LE(ss.stddev[c], 3 * rs.stddev[c] + floor) << recording << " " << action << " " << kSensorChannels[c];
          EXPECT_GE(ss.stddev[c], rs.stddev[c] / 3 - floor) << recording << " " << action << " " << kSensorChannels[c];
        }
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 7 * 15);
}

// The spread across executions of one action's mean gripper reading.
double spread_of_twist_reading(const std::vector<std::vector<SensorSample>>& logs) {
  std::vector<double> means;
  for (const auto& log : logs) means.push_back(per_action_stats({log}).at("twist").mean[6]);
  double m = 0, v = 0;
  for (double x : means) m += x / static_cast<double>(means.size());
  for (double x : means) v += (x - m) * (x - m) / static_cast<double>(means.size() - 1);
  return std::sqrt(v);
}

TEST(BaxterSensor, GripperReadingVariesAcrossExecutionsAsTheRealOne) {
  const RobotPrimitives& robot = test_robot();
  for (const auto& [recording, bottle] : std::vector<std::pair<std::string, std::string>>{
           {"bottle64", "compatibility/1"}, {"bottle69", "compatibility/5"}}) {
    std::vector<std::vector<SensorSample>> real, simulated;
    std::mt19937_64 rng(29);
    BottleWorld world = test_world();
    world.failure.handover = false;  // every recorded execution got its bottle
    for (int trial = 1; trial <= 10; ++trial) {
      real.push_back(read_recording(pipe_test::openbottle_dir() / "robot" /
                                    (recording + "_" + std::to_string(trial) + "_success_7_10_17.csv")));
      SimulatedBottle sim(robot, world, bottle, Joints(robot.arm.natural_pose), &rng);
      for (const auto& a : action_sequence(real.back())) run_action(robot, sim, a, "recorded sequence");
      simulated.push_back(sim.log());
    }
    const double r = spread_of_twist_reading(real), s = spread_of_twist_reading(simulated);
    EXPECT_GT(s, r / 3) << recording << ": simulated " << s << ", real " << r << " units";
    EXPECT_LT(s, 3 * r) << recording << ": simulated " << s << ", real " << r << " units";
  }
}

// Both days of real executions (robot/, robot_feb17/) and a simulation of each recorded action
// sequence on its bottle, simulated once for the tests below.
struct Execution {
  std::string day, name, recording;  // recording: the bottle (bottle64, bottle68, bottle69)
  bool success = true;               // the file's outcome, at its last execution
  std::vector<SensorSample> real, simulated;
  bool opened = false;               // the simulation's outcome, at the file's last execution
  bool opened_nominal = false;       // the same under nominal physics (no noise drawn)
};

// How many samples the last action of a log lasts.
size_t trailing_run(const std::vector<SensorSample>& log) {
  size_t n = 0;
  while (n < log.size() && log[log.size() - 1 - n].label == log.back().label) ++n;
  return n;
}

const std::vector<Execution>& both_days() {
  static const std::vector<Execution> all = [] {
    const RobotPrimitives& robot = test_robot();
    // As in the robot/ test above: the tabs face the fingers, every execution got its bottle.
    BottleWorld world = test_world();
    world.physics.tab_angle_range = 0;
    world.failure.handover = false;
    std::map<std::string, std::string> bottle_of;  // recording -> compatibility bottle id
    for (const auto& b : world.bottles)
      if (b.paper == "compatibility" && !b.recording.empty()) bottle_of[b.recording] = b.id();
    std::vector<Execution> out;
    std::map<std::string, std::vector<double>> readings;
    std::mt19937_64 rng(41);
    for (const std::string day : {"robot", "robot_feb17"}) {
      for (const auto& file : recording_files(pipe_test::openbottle_dir() / day)) {
        const std::string name = file.filename().string();
        const auto log = read_recording(file);
        std::string recording = name.substr(0, name.find('_'));
        if (day == "robot") {
          readings[recording].push_back(closed_gripper_reading(log, robot.gripper.reading_open));
        } else {
          recording = recording_by_closed_reading(readings, closed_gripper_reading(log, robot.gripper.reading_open));
        }
        const bool success = name.find("fail") == std::string::npos;
        EXPECT_TRUE(success == (name.find("success") != std::string::npos)) << name << " says neither success nor fail";
        // The executions of one file act on the same bottle: one simulated bottle runs them in turn.
        SimulatedBottle sim(robot, world, bottle_of.at(recording), Joints(robot.arm.natural_pose), &rng);
        SimulatedBottle nominal(robot, world, bottle_of.at(recording), Joints(robot.arm.natural_pose), nullptr);
        const auto executions = split_executions(log);
        for (size_t k = 0; k < executions.size(); ++k) {
          const size_t from = sim.log().size();
          for (const auto& a : action_sequence(executions[k])) {
            run_action(robot, sim, a, name);
            run_action(robot, nominal, a, name);
          }
          Execution e;
          e.day = day;
          e.name = k == 0 ? name : fmt::format("{}#{}", name, k + 1);
          e.recording = recording;
          e.success = success;
          e.real = executions[k];
          e.simulated.assign(sim.log().begin() + static_cast<long>(from), sim.log().end());
          // The recording stopped during its last action (an `end`, or the file's end: February's
          // failures stop 2 s into a pinch or a grasp): the simulated one is cut to the same length.
          const size_t real_last = trailing_run(e.real), simulated_last = trailing_run(e.simulated);
          if (simulated_last > real_last) e.simulated.resize(e.simulated.size() - (simulated_last - real_last));
          e.opened = sim.task_complete();
          e.opened_nominal = nominal.task_complete();
          out.push_back(std::move(e));
        }
      }
    }
    return out;
  }();
  return all;
}

TEST(BaxterSensor, ReadsBothDaysWithoutSkippingAFile) {
  const auto& all = both_days();
  std::map<std::string, int> per_day;
  std::set<std::string> files;
  for (const auto& e : all) {
    ++per_day[e.day];
    files.insert(e.day + "/" + e.name.substr(0, e.name.find('#')));
    for (const auto& s : e.real) EXPECT_NE(s.label, "end") << e.name;
  }
  EXPECT_EQ(per_day["robot"], 30);
  EXPECT_EQ(per_day["robot_feb17"], 11);  // 10 files, 01success.csv holds two executions
  EXPECT_EQ(files.size(), 40u);
  // February's bottles by their closed reading: the push-twist files on bottle64 (98 units), the
  // grasp-twist successes on bottle69 (114).
  for (const auto& e : all) {
    if (e.day != "robot_feb17") continue;
    const bool grasp_twist = e.name == "07success.csv" || e.name == "08success.csv";
    EXPECT_EQ(e.recording, grasp_twist ? "bottle69" : "bottle64") << e.name;
  }
  pipe_test::TempDir dir;
  std::ofstream(dir / "01success.csv") << "1,2,3,4,5,6,7,8,12,push\n";
  std::ofstream(dir / "02sucess.csv.bak") << "1,2,3,4,5,6,7,8,12,push\n";
  try {
    recording_files(dir.path());
    FAIL() << "a file that is not a recording was skipped";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("02sucess.csv.bak"), std::string::npos) << e.what();
  }
}

// baxter.recorded_wrench's statistics are the envelope test's: the same executions, bottles and pooling.
TEST(BaxterSensor, RecordedActionsAreEachBottlesAndDaysExecutionsPooledPerAction) {
  const auto recorded = read_recorded_actions({pipe_test::openbottle_dir() / "robot", pipe_test::openbottle_dir() / "robot_feb17"},
                                              test_robot().gripper.reading_open);
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::vector<SensorSample>>> expected;
  for (const auto& e : both_days()) {
    const auto sequence = action_sequence(e.real);
    for (const auto& action : std::set<std::string>(sequence.begin(), sequence.end()))
      expected[{e.recording, e.day, action}].push_back(e.real);
  }
  ASSERT_EQ(recorded.size(), expected.size());
  std::set<std::string> february;
  for (const auto& a : recorded) {
    const auto& logs = expected.at({a.recording, a.day, a.action});
    EXPECT_EQ(a.executions, logs.size()) << a.recording << " " << a.day << " " << a.action;
    const ChannelStats want = per_action_stats(logs).at(a.action);
    EXPECT_EQ(a.stats.samples, want.samples);
    EXPECT_LT((a.stats.mean - want.mean).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((a.stats.stddev - want.stddev).cwiseAbs().maxCoeff(), 1e-9);
    if (a.day == "robot_feb17") february.insert(a.recording);
  }
  EXPECT_EQ(february, (std::set<std::string>{"bottle64", "bottle69"})) << "February's bottles by their closed readings";

  // The table round trip, and the envelope: the union of the days' mean +- sd.
  const auto back = recorded_actions_from(recorded_actions_table(recorded));
  ASSERT_EQ(back.size(), recorded.size());
  EXPECT_EQ(back[3].action, recorded[3].action);
  EXPECT_EQ(back[3].stats.stddev, recorded[3].stats.stddev);
  const auto envelopes = envelopes_of(recorded, "bottle64");
  double low = 1e9, high = -1e9;
  for (const auto& a : recorded)
    if (a.recording == "bottle64" && a.action == "twist") {
      low = std::min(low, a.stats.mean[5] - a.stats.stddev[5]);
      high = std::max(high, a.stats.mean[5] + a.stats.stddev[5]);
    }
  EXPECT_EQ(envelopes.at("twist")[5].low, low);
  EXPECT_EQ(envelopes.at("twist")[5].high, high);
  EXPECT_FALSE(envelopes.count("pinch") && envelopes_of(recorded, "bottle69").count("pinch"));

  Table missing = recorded_actions_table(recorded);
  missing.names[5] = "Fx_average";
  try {
    recorded_actions_from(missing);
    FAIL() << "a missing column was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Fx_mean"), std::string::npos) << e.what();
  }
}

TEST(BaxterSensor, PoolingPerActionStatisticsEqualsComputingThemOnAllSamples) {
  const auto& all = both_days();
  std::map<std::string, ChannelStats> pooled;
  std::vector<std::vector<SensorSample>> logs;
  for (size_t i = 0; i < 5; ++i) {
    pool_into(pooled, per_action_stats({all[i].real}));
    logs.push_back(all[i].real);
  }
  const auto direct = per_action_stats(logs);
  ASSERT_EQ(pooled.size(), direct.size());
  for (const auto& [action, st] : direct) {
    EXPECT_EQ(pooled[action].samples, st.samples) << action;
    EXPECT_LT((pooled[action].mean - st.mean).cwiseAbs().maxCoeff(), 1e-9) << action;
    EXPECT_LT((pooled[action].stddev - st.stddev).cwiseAbs().maxCoeff(), 1e-9) << action;
  }
}

// A file that names no bottle takes the nearest closed reading's, or says that none is near.
TEST(BaxterSensor, AFileThatNamesNoBottleTakesTheNearestClosedReadingsOrIsRefused) {
  pipe_test::TempDir dir;
  const auto write = [&](const std::string& name, int closed) {
    std::ofstream out(dir / name);
    for (int i = 0; i < 20; ++i) out << "0," << i * 10000000 << ",1,2,3,4,5,6," << (i < 5 ? 12 : closed) << ",grasp_right\n";
  };
  write("bottle01_1_success.csv", 100);
  write("05success.csv", 102);
  auto actions = read_recorded_actions({dir.path()}, 12);
  ASSERT_EQ(actions.size(), 1u);
  EXPECT_EQ(actions[0].recording, "bottle01");
  EXPECT_EQ(actions[0].executions, 2u);
  write("06success.csv", 140);
  try {
    read_recorded_actions({dir.path()}, 12);
    FAIL() << "a file far from every named bottle got one";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("06success.csv"), std::string::npos) << e.what();
  }
}

TEST(BaxterSensor, EndClosesAnExecution) {
  std::vector<SensorSample> log(6);
  const char* labels[6] = {"approach", "push", "end", "end", "approach", "pull"};
  for (int i = 0; i < 6; ++i) log[static_cast<size_t>(i)].label = labels[i];
  const auto executions = split_executions(log);
  ASSERT_EQ(executions.size(), 2u);
  EXPECT_EQ(action_sequence(executions[0]), (std::vector<std::string>{"approach", "push"}));
  EXPECT_EQ(action_sequence(executions[1]), (std::vector<std::string>{"approach", "pull"}));
}

// The simulated bottle fails where the real one did: each recorded sequence, run on its bottle
// under nominal physics, opens it exactly when the file says the real execution succeeded. With
// the trial's noise drawn (the simulations the tests here compare), the failures still fail, and a
// success may fail by execution as often as the noise makes the human sequences fail (1-3 % a
// trial, BaxterFailureModes): at most 2 of the 36.
TEST(BaxterSensor, RecordedSequencesOpenTheSimulatedBottleAsTheRealOne) {
  std::map<std::string, const Execution*> last;  // file -> its last execution
  for (const auto& e : both_days()) last[e.day + "/" + e.name.substr(0, e.name.find('#'))] = &e;
  int failures = 0, execution_failures = 0;
  for (const auto& [file, e] : last) {
    EXPECT_EQ(e->opened_nominal, e->success) << file;
    if (!e->success) {
      EXPECT_FALSE(e->opened) << file;
    }
    if (e->success && !e->opened) std::cout << file << ": the noise drawn for it fails the recorded success\n";
    failures += !e->success;
    execution_failures += e->success && !e->opened;
  }
  EXPECT_EQ(failures, 4);
  EXPECT_LE(execution_failures, 2);
}

// One closure of the fingers on a cap as the reading shows it: a grasp_right, pinch or push that
// starts open. first_change: s from the action's first sample to the first reading that moved;
// first_step: units it moved by then; closing: s from then to the closed reading.
struct ClosureTiming {
  double first_change = 0, first_step = 0, closing = 0;
};

std::vector<ClosureTiming> closure_timings(const std::vector<SensorSample>& log, double open_reading) {
  std::vector<ClosureTiming> out;
  for (size_t from = 0, to = 0; from < log.size(); from = to) {
    to = from;
    while (to < log.size() && log[to].label == log[from].label) ++to;
    const std::string& action = log[from].label;
    if ((action != "grasp_right" && action != "pinch" && action != "push") || log[from].gripper != open_reading) continue;
    size_t first = from;
    while (first < to && log[first].gripper == open_reading) ++first;
    if (first == to) continue;  // a recording cut before the fingers moved
    const double closed = log[to - 1].gripper;
    size_t done = first;
    while (done < to && log[done].gripper != closed) ++done;
    out.push_back({log[first].time - log[from].time, log[first].gripper - open_reading, log[done].time - log[first].time});
  }
  return out;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The fingers' timing against the recordings (both days, 97 closures): the reading first moves
// 0.20 s after the command (median), then reads 1-4 units from open (the fingers started just
// before that status), and reaches the cap 0.54 s later (195 units/s, plus the wait for the status
// after the fingers stop). The simulation of the same sequences must agree within 0.03 s, 0.05 s
// and 1 unit: the former grip_speed of 0.05 m/s fails it (0.77 s, measured), and so would a status
// at an arbitrary phase of the motion (0-21 units, median about 10).
TEST(BaxterSensor, GripperClosesWithTheRecordingsTiming) {
  const double open = test_robot().gripper.reading_open;
  std::vector<double> real_change, real_step, real_closing, sim_change, sim_step, sim_closing;
  for (const auto& e : both_days()) {
    for (const auto& c : closure_timings(e.real, open))
      real_change.push_back(c.first_change), real_step.push_back(c.first_step), real_closing.push_back(c.closing);
    for (const auto& c : closure_timings(e.simulated, open))
      sim_change.push_back(c.first_change), sim_step.push_back(c.first_step), sim_closing.push_back(c.closing);
  }
  ASSERT_EQ(real_change.size(), 97u);
  ASSERT_GE(sim_change.size(), 90u);
  EXPECT_NEAR(median(sim_change), median(real_change), 0.03) << "s from the command to the first moved reading";
  EXPECT_NEAR(median(sim_step), median(real_step), 1.0) << "units the first moved reading shows";
  EXPECT_NEAR(median(sim_closing), median(real_closing), 0.05) << "s from the first moved reading to the closed one";
  std::cout << fmt::format("closures: real {} / simulated {}; first change {:.2f} / {:.2f} s, first step {} / {} units, "
                           "closing {:.2f} / {:.2f} s (medians)\n",
                           real_change.size(), sim_change.size(), median(real_change), median(sim_change),
                           median(real_step), median(sim_step), median(real_closing), median(sim_closing));
}

struct Cell {
  std::map<std::string, ChannelStats> day;  // pooled over the day's executions
  ChannelStats simulated;                   // pooled over the simulations of both days' executions
  std::vector<Eigen::Matrix<double, 7, 1>> real_trial_sd, simulated_trial_sd;  // one per execution
};

// Per (bottle, action): the days' statistics, the simulation's, and the per-execution spreads.
std::map<std::pair<std::string, std::string>, Cell> cells() {
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::vector<std::vector<SensorSample>>>> real;
  std::map<std::pair<std::string, std::string>, std::vector<std::vector<SensorSample>>> simulated;
  std::map<std::pair<std::string, std::string>, Cell> out;
  for (const auto& e : both_days()) {
    for (const auto& [action, st] : per_action_stats({e.real})) {
      out[{e.recording, action}].real_trial_sd.push_back(st.stddev);
      real[{e.recording, action}][e.day].push_back(e.real);
    }
    for (const auto& [action, st] : per_action_stats({e.simulated})) {
      out[{e.recording, action}].simulated_trial_sd.push_back(st.stddev);
      simulated[{e.recording, action}].push_back(e.simulated);
    }
  }
  for (auto& [key, cell] : out) {
    for (const auto& [day, logs] : real[key]) cell.day[day] = per_action_stats(logs).at(key.second);
    if (simulated.count(key)) cell.simulated = per_action_stats(simulated[key]).at(key.second);
  }
  return out;
}

// Where the simulation leaves the envelope of the two days (seed 41), and why (README, sensor
// section). A cell is "<bottle> <action> <channel> mean" or "... sd". The test fails when another
// cell leaves the envelope and when a listed one comes back into it, so that the list stays true.
const std::set<std::string> kKnownOutside{
    // The approach from the natural pose spreads more than the recordings: the joint-friction term
    // (one gain per channel) and the moving arm's disturbance, whose magnitude was measured on the
    // approach and so also holds what the friction term explains. bottle68's Tx and Tz spread less
    // (0.19 against 0.23-0.33 N m, 0.08 against 0.10-0.16 between the real quartiles), at the
    // edge: outside at 6 and 1 of the seeds 41-48.
    "bottle64 approach Fx sd", "bottle64 approach Fz sd", "bottle64 approach Ty sd", "bottle68 approach Fx sd",
    "bottle68 approach Fz sd", "bottle68 approach Tx sd", "bottle68 approach Ty sd", "bottle68 approach Tz sd",
    "bottle69 approach Fx sd", "bottle69 approach Fz sd", "bottle69 approach Ty sd", "bottle69 approach Tz sd",
    // The approach's Fy since the base-fixed Fy error is gone (world_config: the difference before
    // and after a twist it was read from is the wind-up's, torque_coupling): its mean is higher than
    // the recordings' and bottle68's and bottle69's spread less, so the approach's wrist turn may
    // sweep a smaller base-fixed error that nothing here measures.
    "bottle64 approach Fy mean", "bottle68 approach Fy sd", "bottle69 approach Fy mean", "bottle69 approach Fy sd",
    // The move (wrist roll back with the fingers open): the moving arm's disturbance, measured on the
    // approach, spreads a wrist-only roll more than the recordings do (Fz, Ty; 0.5-4.5 s into the
    // real moves the readings less their mean profile wander by 0.12 N in Fz, the model's by 0.44);
    // the real Tz releases the held wind-up over about 1 s, dips below rest and recovers over 4 s,
    // the model's at once, and bottle68's Fy, which follows Tz through the wind-up
    // (torque_coupling), spreads less for it (0.39 N against 0.45-0.58 between the real quartiles).
    "bottle64 move Fz sd", "bottle64 move Ty sd", "bottle64 move Tz sd", "bottle68 move Fy sd", "bottle68 move Fz sd",
    "bottle68 move Tz sd", "bottle69 move Fz sd", "bottle69 move Tz sd",
    // Tz in a twist: the recordings wind up only 2.9-3.9 s into the twist (README: the roll's end,
    // not a late start), after 0.2-0.4 N m over rest; the simulated twist winds up as the lid turns,
    // and so does the Fy that comes with the wind-up (torque_coupling): a step at the twist's start
    // spreads less within it than the real one near its middle.
    "bottle68 twist Tz sd", "bottle69 twist Tz sd", "bottle68 twist Fy sd", "bottle69 twist Fy sd",
    // Spreads of the wrench the closing fingers raise too much: the taper's squeeze on the push cap
    // (bottle64 grasp_right and push Fz), the fingers' disturbance on bottle68's grasps. The push's
    // Fx and Fy, which follow its Fz (axial_coupling), spread 2.5 and 1.8 N within a push against
    // the recordings' 1.6-2.2 and 1.2-1.6 between the quartiles: at the edge, outside at 2 and 1 of
    // the seeds 41-48.
    "bottle64 grasp_right Fz sd", "bottle64 push Fx sd", "bottle64 push Fy sd", "bottle64 push Fz sd",
    "bottle68 grasp_right Fy sd",
    // The twists' sideways load read with the push's lever (contact_lever, 0.197 m), where within the
    // real twists Tx and Ty follow Fx and Fy by 0.06 m; and bottle64's twists press the push lid
    // harder than the real ones (Fz 4.4 N against 6.1 and 5.1), which the push's lateral coupling
    // (axial_coupling) carries into Fx and, by the lever, into Ty.
    "bottle64 twist Fx mean", "bottle64 twist Ty mean",
    // Contact transients the model lacks, so its spreads are too small: the real pull and twist load
    // the wrist in Fz and Tz more than the model's straight pulls and turns (the twist's Fz falls
    // with the wind-up, -0.57 N per N m, which the model leaves out: world_config), and opening the
    // fingers after a twist releases a sideways load that then creeps for about 3 s (bottle69
    // ungrasp_right Fx: a step of up to 8 N, then 2 N more; bottle68's unpinch likewise).
    "bottle64 grasp_right Tx sd", "bottle64 pull Fz sd", "bottle64 pull Tx sd", "bottle64 pull Tz sd",
    "bottle68 pull Fz sd", "bottle68 pull Tx sd", "bottle68 pull Tz sd", "bottle68 twist Fz sd", "bottle68 unpinch Fz sd",
    "bottle69 pull Fz sd", "bottle69 pull Tx sd", "bottle69 twist Fz sd", "bottle69 twist Tx sd",
    "bottle69 ungrasp_right Fx sd", "bottle69 ungrasp_right Fz sd", "bottle69 ungrasp_right Tx sd",
    "bottle69 ungrasp_right Ty sd", "bottle69 ungrasp_right Tz sd",
    // The closing fingers' own contact transient, which the model lacks: aligned on the fingers' stop,
    // the real grasps of bottle64 raise Fx by 1.1 N, Fy by 1.0 N and Tx by 0.25 N m over the 0.2 s
    // before it (one finger reaching the cap first), and the fingers' disturbance lasts the recorded
    // 0.44 s of closing, so the simulated grasps spread less within an execution (bottle64 Fx 0.34 N
    // against 0.57-0.99). bottle68's pinch Fy likewise (0.25 N against 0.29-0.49 between the real
    // quartiles; at the edge, outside at 1 of the seeds 41-48).
    "bottle64 grasp_right Fx sd", "bottle64 grasp_right Ty sd", "bottle69 grasp_right Tx sd", "bottle68 pinch Fy sd",
    // Means: bottle64's last grasp_right (after the second twist and neutral) reads Fx -5.2 and -2.9 N
    // on the two days, Tx 0.7 and 0.6 N m (a configuration error the height-linearised model
    // lacks); bottle68 rests higher in Tz than the offset, which is all bottles' moves': 0.39 +- 0.12
    // N m in its pinch against the model's 0.25, 0.29 +- 0.07 in its grasp against 0.21, 1.71 +-
    // 0.14 in its unpinch against 1.56; its twist's Fz (8.40 N against 7.37 +- 0.89) sits at the envelope's edge.
    // bottle68's unpinch Fy: the wind-up's Fy stays whole after the fingers open (-1.2 N), where the
    // real one returns part of the way (-0.3 +- 0.8); its Tx (-0.09 N m against 0.17 +- 0.19) is
    // at the edge, outside at 6 of the seeds 41-48.
    "bottle64 grasp_right Fx mean", "bottle64 grasp_right Tx mean", "bottle68 grasp_right Tz mean", "bottle68 pinch Tz mean",
    "bottle68 twist Fz mean", "bottle68 unpinch Fy mean", "bottle68 unpinch Tx mean", "bottle68 unpinch Tz mean"};

// The q-quantile of v, linear between order statistics.
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// Per (bottle, action, channel): the simulated mean lies in the union of the days' mean +- sd (the
// days disagree: after a twist, Tz rests 1.22 N m above zero on robot/ and 0.44 in February), and
// the per-execution spreads agree as two samples: the median of the simulated ones within the range
// of the real ones of both days, and the two interquartile ranges overlapping. Cells with fewer than 3 real executions (bottle64's pinch: February's 09fail alone,
// cut after 2 s) are printed, not judged.
TEST(BaxterSensor, PerActionStatisticsLieInTheEnvelopeOfBothDays) {
  std::set<std::string> outside;
  int judged = 0;
  for (const auto& [key, cell] : cells()) {
    ASSERT_GT(cell.simulated.samples, 0u) << key.first << " " << key.second << ": not simulated";
    for (int c = 0; c < 7; ++c) {
      double lo = 1e9, hi = -1e9;
      std::string days;
      for (const auto& [day, st] : cell.day) {
        lo = std::min(lo, st.mean[c] - st.stddev[c]);
        hi = std::max(hi, st.mean[c] + st.stddev[c]);
        days += fmt::format(" {:>6.2f} {:>5.2f} |", st.mean[c], st.stddev[c]);
      }
      if (cell.day.size() == 1) days += fmt::format(" {:>6} {:>5} |", "", "");
      std::vector<double> r, s;
      for (const auto& v : cell.real_trial_sd) r.push_back(v[c]);
      for (const auto& v : cell.simulated_trial_sd) s.push_back(v[c]);
      const double m = cell.simulated.mean[c], rmin = *std::min_element(r.begin(), r.end()),
                   rmax = *std::max_element(r.begin(), r.end()), smed = quantile(s, 0.5);
      const double r25 = quantile(r, 0.25), r75 = quantile(r, 0.75), s25 = quantile(s, 0.25), s75 = quantile(s, 0.75);
      // The gripper reads whole units: half a unit of rounding either way.
      const double resolution = c == 6 ? 0.5 : 0.0;
      const bool mean_out = m < lo - resolution || m > hi + resolution;
      // The spreads as two samples: the simulated median within the real range, and the middle
      // halves (interquartile ranges) of the two overlapping.
      const bool sd_out = smed < rmin - resolution || smed > rmax + resolution || s75 < r25 - resolution ||
                          s25 > r75 + resolution;
      const std::string name = fmt::format("{} {} {}", key.first, key.second, kSensorChannels[c]);
      std::cout << fmt::format(
          "{:<30}|{} {:>6.2f} {:>5.2f} | trial sd real {:>5.2f} [{:>5.2f} {:>5.2f}] iqr [{:>5.2f} {:>5.2f}] sim {:>5.2f} "
          "iqr [{:>5.2f} {:>5.2f}] {}{}\n",
          name, days, m, cell.simulated.stddev[c], quantile(r, 0.5), rmin, rmax, r25, r75, smed, s25, s75,
          mean_out ? "MEAN-OUT " : "", sd_out ? "SD-OUT" : "");
      if (r.size() < 3) continue;
      ++judged;
      if (mean_out) outside.insert(name + " mean");
      if (sd_out) outside.insert(name + " sd");
    }
  }
  EXPECT_EQ(judged, 7 * 20);  // 21 (bottle, action) cells, bottle64's pinch not judged
  for (const auto& cell : outside) EXPECT_TRUE(kKnownOutside.count(cell)) << cell << " left the envelope of the recordings";
  for (const auto& cell : kKnownOutside) EXPECT_TRUE(outside.count(cell)) << cell << " is back in the envelope: strike it off the list";
}

// A move's change of level as the recordings show it: per move of both days (after a still
// ungrasp_right, unpinch or neutral), the change from that action's last 1 s to the move's mean
// over 0.5-1.0 s from its label ("early") and to its own last 1 s ("end"), each less its mean over
// the moves of the same bottle and day; Fx, Fz, Tx, Ty (Fy and Tz carry the released wind-up).
struct MoveLevelChanges {
  std::vector<Eigen::Vector4d> early, end;
};

MoveLevelChanges move_level_changes(const std::vector<Execution>& all, bool simulated) {
  constexpr size_t kSecond = 100;  // samples at the recordings' 100 Hz and the simulation's dt
  const int channel[4] = {0, 2, 3, 4};
  std::map<std::pair<std::string, std::string>, std::vector<std::pair<Eigen::Vector4d, Eigen::Vector4d>>> groups;
  for (const auto& e : all) {
    const auto& log = simulated ? e.simulated : e.real;
    const auto level = [&](size_t from, size_t to) {
      Eigen::Vector4d m = Eigen::Vector4d::Zero();
      for (size_t k = from; k < to; ++k)
        for (int c = 0; c < 4; ++c) m[c] += log[k].wrench[channel[c]] / static_cast<double>(to - from);
      return m;
    };
    for (auto [from, last] : label_runs(log, "move")) {
      if (from < kSecond || last + 1 - from < 4 * kSecond) continue;  // no still second before, or cut short
      const double t0 = log[from].time;
      size_t early = from;
      while (early <= last && log[early].time - t0 < 0.5) ++early;
      size_t early_end = early;
      while (early_end <= last && log[early_end].time - t0 < 1.0) ++early_end;
      const Eigen::Vector4d before = level(from - kSecond, from);
      groups[{e.recording, e.day}].push_back({level(early, early_end) - before, level(last + 1 - kSecond, last + 1) - before});
    }
  }
  MoveLevelChanges out;
  for (const auto& [key, moves] : groups) {
    if (moves.size() < 3) continue;  // too few to take a group's mean from
    Eigen::Vector4d early_mean = Eigen::Vector4d::Zero(), end_mean = Eigen::Vector4d::Zero();
    for (const auto& [early, end] : moves) {
      early_mean += early / static_cast<double>(moves.size());
      end_mean += end / static_cast<double>(moves.size());
    }
    for (const auto& [early, end] : moves) {
      out.early.push_back(early - early_mean);
      out.end.push_back(end - end_mean);
    }
  }
  return out;
}

// Per channel, the correlation of the early change with the end's (both have zero means).
Eigen::Vector4d early_end_correlation(const MoveLevelChanges& m) {
  Eigen::Vector4d xy = Eigen::Vector4d::Zero(), xx = xy, yy = xy;
  for (size_t i = 0; i < m.early.size(); ++i) {
    xy += m.early[i].cwiseProduct(m.end[i]);
    xx += m.early[i].cwiseProduct(m.early[i]);
    yy += m.end[i].cwiseProduct(m.end[i]);
  }
  return xy.cwiseQuotient((xx.cwiseProduct(yy)).cwiseSqrt());
}

// The bias's step (world_config, bias_start_correlation): within 1 s of a 4 s roll the real moves
// have made most of their change of level, so the early change correlates with the end's (robot/
// and February, 43 moves: 0.8-0.9 in Fx, Tx, Ty, 0.7 in Fz). The simulated moves of the same
// sequences must too, within 0.2 of the real correlation per channel; a bias that changes with the
// joints' travel, spread over the roll, makes the early change a small part of the end's.
TEST(BaxterSensor, AMovesLevelChangesWhenTheRollStarts) {
  const MoveLevelChanges real = move_level_changes(both_days(), false), simulated = move_level_changes(both_days(), true);
  ASSERT_EQ(real.early.size(), 43u);
  ASSERT_GE(simulated.early.size(), 40u);
  const Eigen::Vector4d r = early_end_correlation(real), s = early_end_correlation(simulated);
  const char* names[4] = {"Fx", "Fz", "Tx", "Ty"};
  for (int c = 0; c < 4; ++c) {
    std::cout << fmt::format("move {}: the change at 0.5-1.0 s correlates with the end's by {:.2f} real, {:.2f} simulated\n",
                             names[c], r[c], s[c]);
    EXPECT_NEAR(s[c], r[c], 0.2) << names[c];
  }
}

// The least-squares slope of channel y on channel x over samples [from, to) of a log.
double slope(const std::vector<SensorSample>& log, size_t from, size_t to, int y, int x) {
  double mx = 0, my = 0;
  const auto n = static_cast<double>(to - from);
  for (size_t i = from; i < to; ++i) mx += log[i].wrench[x] / n, my += log[i].wrench[y] / n;
  double sxy = 0, sxx = 0;
  for (size_t i = from; i < to; ++i) {
    sxy += (log[i].wrench[x] - mx) * (log[i].wrench[y] - my);
    sxx += (log[i].wrench[x] - mx) * (log[i].wrench[x] - mx);
  }
  return sxy / sxx;
}

// The lever of lateral forces: the least-squares L of Ty = L Fx and Tx = -L Fy together.
double lever(const std::vector<SensorSample>& log, size_t from, size_t to) {
  Eigen::Matrix<double, 6, 1> m = Eigen::Matrix<double, 6, 1>::Zero();
  for (size_t i = from; i < to; ++i) m += log[i].wrench / static_cast<double>(to - from);
  double num = 0, den = 0;
  for (size_t i = from; i < to; ++i) {
    const Eigen::Matrix<double, 6, 1> d = log[i].wrench - m;
    num += d[4] * d[0] - d[3] * d[1];
    den += d[0] * d[0] + d[1] * d[1];
  }
  return num / den;
}

// Per execution of both days: the slopes within each push (from the fingers' closed reading on,
// when they hold the cap) and each twist that world_config's contact coupling was measured by.
struct ContactSlopes {
  std::vector<double> push_fx, push_fy, push_lever, twist_fy, twist_fz;
};

ContactSlopes contact_slopes(const std::vector<SensorSample>& log) {
  ContactSlopes out;
  for (const std::string action : {"push", "twist"}) {
    for (auto [from, last] : label_runs(log, action)) {
      const size_t to = last + 1;
      if (action == "push") {
        double closed = 0;
        for (size_t i = from; i < to; ++i) closed = std::max(closed, log[i].gripper);
        while (from < to && log[from].gripper != closed) ++from;
      }
      if (to - from < 100) continue;  // a run cut short by the recording's end
      if (action == "push") {
        out.push_fx.push_back(slope(log, from, to, 0, 2));
        out.push_fy.push_back(slope(log, from, to, 1, 2));
        out.push_lever.push_back(lever(log, from, to));
      } else {
        out.twist_fy.push_back(slope(log, from, to, 1, 5));
        out.twist_fz.push_back(slope(log, from, to, 2, 5));
      }
    }
  }
  return out;
}

// The held cap reads as the recordings do (world_config's axial_coupling and contact_lever): over
// both days' recorded sequences, the median of each slope within the simulated pushes lies within
// the interquartile range of robot/'s, the day the values were measured on (both days' are
// printed: February's push slopes are about half robot/'s, and the simulated Fx slope exceeds
// the coupling by about 0.1 as the joint-friction term moves Fx and Fz together); a model that
// reads the contact's axial force alone gives slopes near 0 and fails all three. The twists' slopes are printed, not judged: the simulated
// twist winds up as the lid turns, so its Tz hardly varies within it and noise dilutes the slope
// of the Fy that comes with the wind-up (torque_coupling, -2.48 N per N m, gives about -1.4).
TEST(BaxterSensor, HeldCapReadsWithTheRecordingsCouplings) {
  ContactSlopes real, simulated, measured_on;  // measured_on: robot/'s real executions
  const auto append = [](ContactSlopes& to, const ContactSlopes& from) {
    for (auto [a, b] : {std::pair{&to.push_fx, &from.push_fx}, {&to.push_fy, &from.push_fy},
                        {&to.push_lever, &from.push_lever}, {&to.twist_fy, &from.twist_fy}, {&to.twist_fz, &from.twist_fz}})
      a->insert(a->end(), b->begin(), b->end());
  };
  for (const auto& e : both_days()) {
    append(real, contact_slopes(e.real));
    if (e.day == "robot") append(measured_on, contact_slopes(e.real));
    append(simulated, contact_slopes(e.simulated));
  }
  for (const auto& [name, r, r1, s, judged] :
       {std::tuple{"push Fx per N of Fz", &real.push_fx, &measured_on.push_fx, &simulated.push_fx, true},
        {"push Fy per N of Fz", &real.push_fy, &measured_on.push_fy, &simulated.push_fy, true},
        {"push lever (m)", &real.push_lever, &measured_on.push_lever, &simulated.push_lever, true},
        {"twist Fy per N m of Tz", &real.twist_fy, &measured_on.twist_fy, &simulated.twist_fy, false},
        {"twist Fz per N m of Tz", &real.twist_fz, &measured_on.twist_fz, &simulated.twist_fz, false}}) {
    ASSERT_GE(s->size(), r->size() * 3 / 4) << name;
    const double lo = quantile(*r1, 0.25), hi = quantile(*r1, 0.75), m = quantile(*s, 0.5);
    std::cout << fmt::format(
        "{:<24} both days {:>6.3f} [{:>6.3f} {:>6.3f}] ({}), robot/ {:>6.3f} [{:>6.3f} {:>6.3f}] ({}), simulated {:>6.3f} ({}){}\n",
        name, quantile(*r, 0.5), quantile(*r, 0.25), quantile(*r, 0.75), r->size(), quantile(*r1, 0.5), lo, hi, r1->size(), m,
        s->size(), judged ? "" : ", not judged");
    if (!judged) continue;
    EXPECT_GE(m, lo) << name;
    EXPECT_LE(m, hi) << name;
  }
}

// The coupling changes what the wrist reads, not what happens: a recorded sequence run with and
// without it at the same seed turns, lifts and releases the lid alike, with the same events.
TEST(BaxterSensor, TheContactCouplingChangesTheReadingNotTheMechanics) {
  const RobotPrimitives& robot = test_robot();
  const auto log = read_recording(pipe_test::openbottle_dir() / "robot" / "bottle64_1_success_7_10_17.csv");
  BottleWorld coupled = test_world(), plain = test_world();
  plain.sensor.axial_coupling.setZero();
  plain.sensor.torque_coupling.setZero();
  plain.sensor.contact_lever = 0;
  std::mt19937_64 rng_a(5), rng_b(5);
  SimulatedBottle a(robot, coupled, "compatibility/1", Joints(robot.arm.natural_pose), &rng_a);
  SimulatedBottle b(robot, plain, "compatibility/1", Joints(robot.arm.natural_pose), &rng_b);
  for (const auto& action : action_sequence(log)) {
    run_action(robot, a, action, "recorded sequence");
    run_action(robot, b, action, "recorded sequence");
  }
  ASSERT_EQ(a.states().size(), b.states().size());
  for (size_t i = 0; i < a.states().size(); ++i) {
    ASSERT_EQ(a.states()[i].lid_angle, b.states()[i].lid_angle) << "sample " << i;
    ASSERT_EQ(a.states()[i].lid_top, b.states()[i].lid_top) << "sample " << i;
    ASSERT_EQ(a.states()[i].opening, b.states()[i].opening) << "sample " << i;
  }
  EXPECT_EQ(a.events(), b.events());
  EXPECT_TRUE(a.task_complete());
  double differs = 0;
  for (size_t i = 0; i < a.log().size(); ++i) differs = std::max(differs, (a.log()[i].wrench - b.log()[i].wrench).norm());
  EXPECT_GT(differs, 1.0) << "the coupling changed no reading";
}

// The coupling is the world's: a world file carries it, and validate_world refuses a lever that no
// gripper on a wrist has.
TEST(BaxterSensor, TheContactCouplingIsAWorldField) {
  BottleWorld w = default_world();
  w.sensor.axial_coupling << 0.5, -0.25;
  w.sensor.torque_coupling << 0.1, -1.0, 0.2;
  w.sensor.contact_lever = 0.15;
  const pipe_test::TempDir dir;
  write_bottle_world(w, dir / "world.json");
  const auto back = read_bottle_world(dir / "world.json");
  EXPECT_EQ(back->sensor.axial_coupling, w.sensor.axial_coupling);
  EXPECT_EQ(back->sensor.torque_coupling, w.sensor.torque_coupling);
  EXPECT_DOUBLE_EQ(back->sensor.contact_lever, 0.15);
  w.sensor.contact_lever = 2;
  try {
    validate_world(w);
    FAIL() << "a lever of 2 m was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("contact_lever"), std::string::npos) << e.what();
  }
}

TEST(BaxterSensor, ReadsRecordingsAndNamesBadLines) {
  auto log = read_recording(pipe_test::openbottle_dir() / "robot" / "bottle64_1_success_7_10_17.csv");
  ASSERT_GT(log.size(), 5000u);
  EXPECT_EQ(log.front().label, "approach");
  EXPECT_EQ(action_sequence(log).front(), "approach");
  pipe_test::TempDir dir;
  std::ofstream(dir / "bad.csv") << "1,2,3,4,5,6,7,8,12,push\n1,2,x,4,5,6,7,8,12,push\n";
  try {
    read_recording(dir / "bad.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pipeline::baxter
