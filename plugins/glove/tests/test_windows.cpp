#include <gtest/gtest.h>

#include "mat_windows.h"

#include <pipe/error.h>


#include <test_env.h>

#include <fstream>
#include <limits>

#include <matio.h>

using pipeline::HumanWindows;
using pipeline::glove::read_window_file;

namespace {

std::filesystem::path human(const std::string& name) { return pipe_test::openbottle_dir() / "human" / name; }

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const pipeline::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GloveWindows, PushFileHolds48PairsFollowedByTwist) {
  const HumanWindows w = read_window_file(human("push_windows.mat"));
  ASSERT_EQ(w.pairs(), 48);
  EXPECT_EQ(w.pre.cols(), 159);
  EXPECT_EQ(w.post.cols(), 159);
  for (Eigen::Index i = 0; i < w.pairs(); ++i) {
    EXPECT_EQ(w.action(i), pipeline::human_action_index("push"));
    EXPECT_EQ(w.next_action(i), pipeline::human_action_index("twist"));
    EXPECT_EQ(w.source[static_cast<size_t>(i)], "push_windows.mat");
  }
  // First pair as stored: frame 33 then 35; the pose starts 0.189793, the 11th force is 143.056.
  EXPECT_EQ(w.pre_frame(0), 33);
  EXPECT_EQ(w.post_frame(0), 35);
  EXPECT_NEAR(w.pre(0, 0), 0.189793, 1e-6);
  EXPECT_NEAR(w.pre(0, 133 + 10), 143.056, 1e-3);
  EXPECT_NEAR(w.pre_time(0), 1481747627.762716774, 1e-6);
}

TEST(GloveWindows, EveryRealFileReadsWithLabelsInTheVocabulary) {
  const auto files = pipeline::glove::list_window_files(pipe_test::openbottle_dir() / "human");
  ASSERT_EQ(files.size(), 10u);
  const HumanWindows all = pipeline::glove::read_window_files(files);
  EXPECT_EQ(all.pairs(), (126 + 200 + 142 + 96 + 24 + 130 + 96 + 248 + 70 + 24) / 2);
  EXPECT_TRUE((all.next_action.array() >= 0).all() && (all.next_action.array() < 13).all());
  EXPECT_TRUE((all.action.array() > 0).all());
}

TEST(GloveWindows, PullIsTheLastActionSoItsNextIsEnd) {
  const HumanWindows w = read_window_file(human("pull_windows.mat"));
  ASSERT_EQ(w.pairs(), 65);
  EXPECT_TRUE((w.next_action.array() == 0).all());
}

TEST(GloveWindows, TruncatedFileIsAnErrorNamingIt) {
  pipe_test::TempDir dir;
  const std::string bytes = read_bytes(human("push_windows.mat"));
  for (size_t keep : {size_t{60}, size_t{200}, bytes.size() / 2, bytes.size() - 9}) {
    const auto file = dir / "push_windows.mat";
    write_bytes(file, bytes.substr(0, keep));
    const std::string msg = error_of([&] { read_window_file(file); });
    EXPECT_NE(msg.find("push_windows.mat"), std::string::npos) << "kept " << keep << ": " << msg;
  }
}

TEST(GloveWindows, GarbageAndMissingFilesAreErrors) {
  pipe_test::TempDir dir;
  write_bytes(dir / "twist_windows.mat", std::string(4096, 'x'));
  EXPECT_NE(error_of([&] { read_window_file(dir / "twist_windows.mat"); }).find("twist_windows.mat"), std::string::npos);
  EXPECT_NE(error_of([&] { read_window_file(dir / "none_windows.mat"); }).find("no such file"), std::string::npos);
}

TEST(GloveWindows, FileNameMustNameAnAction) {
  pipe_test::TempDir dir;
  write_bytes(dir / "dance_windows.mat", read_bytes(human("push_windows.mat")));
  write_bytes(dir / "push.mat", read_bytes(human("push_windows.mat")));
  EXPECT_NE(error_of([&] { read_window_file(dir / "dance_windows.mat"); }).find("'dance'"), std::string::npos);
  EXPECT_NE(error_of([&] { read_window_file(dir / "push.mat"); }).find("file name"), std::string::npos);
  // An explicit action overrides the name.
  EXPECT_EQ(read_window_file(dir / "push.mat", {"push"}).pairs(), 48);
}

namespace {

// Writes a MATLAB 5 file shaped like the recordings, with `windows` as given.
void write_windows_mat(const std::filesystem::path& file, const Eigen::MatrixXd& windows, double pose_width = 133,
                       bool with_windows = true) {
  mat_t* mat = Mat_CreateVer(file.string().c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(mat, nullptr);
  auto put = [&](const char* name, const Eigen::MatrixXd& m) {
    size_t dims[2] = {static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols())};
    matvar_t* var = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(m.data()), 0);
    Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
    Mat_VarFree(var);
  };
  if (with_windows) put("windows", windows);
  put("pose_window_width", Eigen::MatrixXd::Constant(1, 1, pose_width));
  put("force_window_width", Eigen::MatrixXd::Constant(1, 1, 26));
  put("window_len", Eigen::MatrixXd::Constant(1, 1, 1));
  Mat_Close(mat);
}

Eigen::MatrixXd valid_windows(int pairs) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Random(2 * pairs, 163);
  for (int i = 0; i < 2 * pairs; ++i) {
    w(i, 0) = 1000 + i;
    w(i, 1) = 5e8;
    w(i, 2) = 10 * i;
    w(i, 162) = i % 2 == 0 ? 7 : 0;
  }
  return w;
}

}  // namespace

TEST(GloveWindows, WrittenFileRoundTrips) {
  pipe_test::TempDir dir;
  const Eigen::MatrixXd w = valid_windows(3);
  write_windows_mat(dir / "push_windows.mat", w);
  const HumanWindows r = read_window_file(dir / "push_windows.mat");
  ASSERT_EQ(r.pairs(), 3);
  EXPECT_EQ(r.post(2, 158), w(5, 161));
  EXPECT_EQ(r.pre(1, 0), w(2, 3));
  EXPECT_DOUBLE_EQ(r.post_time(0), 1001.5);
  EXPECT_EQ(r.pre_frame(2), 40);
}

TEST(GloveWindows, BadContentIsAnErrorNamingTheFieldAndRow) {
  pipe_test::TempDir dir;
  const auto file = dir / "push_windows.mat";
  struct Case {
    Eigen::MatrixXd windows;
    std::string expected;
  };
  Eigen::MatrixXd nan = valid_windows(2);
  nan(3, 40) = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd inf = valid_windows(2);
  inf(1, 150) = -std::numeric_limits<double>::infinity();
  Eigen::MatrixXd next = valid_windows(2);
  next(2, 162) = 13;
  Eigen::MatrixXd fraction = valid_windows(2);
  fraction(0, 162) = 2.5;
  const std::vector<Case> cases = {
      {Eigen::MatrixXd::Zero(4, 160), "160 columns"},
      {valid_windows(2).topRows(3), "odd number of rows"},
      {nan, "row 3 column 40"},
      {inf, "row 1 column 150"},
      {next, "row 2 column 162"},
      {fraction, "row 0 column 162"},
  };
  for (const Case& c : cases) {
    write_windows_mat(file, c.windows);
    const std::string msg = error_of([&] { read_window_file(file); });
    EXPECT_NE(msg.find(c.expected), std::string::npos) << msg;
    EXPECT_NE(msg.find("push_windows.mat"), std::string::npos) << msg;
  }
  write_windows_mat(file, valid_windows(1), 120);
  EXPECT_NE(error_of([&] { read_window_file(file); }).find("pose_window_width 120"), std::string::npos);
  write_windows_mat(file, valid_windows(1), 133, false);
  EXPECT_NE(error_of([&] { read_window_file(file); }).find("'windows'"), std::string::npos);
}

// What a real hand loads (plugins/glove/README.md, issue 16 item 4), the basis the simulated
// demonstrator's grips are judged by: only the pinch is sensed on both sides of the lid (thumb
// distal with the index distal); in a grasp, pull or twist the thumb distal and a fingertip are
// loaded together in at most a quarter of the rows, and the palm carries most of the sensed force.
TEST(GloveWindows, RealGripsAreSensedTwoSidedOnlyInThePinchAndMostlyOnThePalm) {
  constexpr Eigen::Index kForces = 133;  // the 26 forces among the 159 values, firmware order
  auto together = [](const Eigen::MatrixXd& rows) {
    double n = 0;
    for (Eigen::Index r = 0; r < rows.rows(); ++r) {
      const bool thumb = rows(r, kForces + 1) > 0;
      const bool fingertip = rows(r, kForces + 3) > 0 || rows(r, kForces + 5) > 0 || rows(r, kForces + 7) > 0 ||
                             rows(r, kForces + 9) > 0;
      n += thumb && fingertip;
    }
    return n / static_cast<double>(rows.rows());
  };
  auto palm_share = [](const Eigen::MatrixXd& rows) {
    const double fingers = rows.middleCols(kForces, 10).sum(), palm = rows.middleCols(kForces + 10, 16).sum();
    return palm / (palm + fingers);
  };
  const HumanWindows pinch = read_window_file(human("pinch_windows.mat"));
  EXPECT_GE(together(pinch.post), 0.9);
  EXPECT_GE(together(pinch.pre), 0.8);
  for (const char* action : {"grasp_right", "pull", "twist"}) {
    const HumanWindows w = read_window_file(human(std::string(action) + "_windows.mat"));
    for (const Eigen::MatrixXd* rows : {&w.pre, &w.post}) {
      EXPECT_LE(together(*rows), 0.25) << action;
      EXPECT_GE(palm_share(*rows), 0.7) << action;
    }
  }
}

// Where on the palm the real grips press (issue 16, item 4): the 4x4 palm grid, row 0 nearest the
// fingers, column 0 radial (calibration.yaml's cells). Rows 0-2 only: the firmware copies two
// cells of row 2 into row 3 (the wiring quirk), so row 3 is not a reading of its own. A cell
// counts above 25 g, just over the firmware law's floor c1 (15-17 g, the smallest value a loaded
// cell reads). A push's palm on the cap's top loads a disc: its three rows and three or more of
// its four columns. The grips press a strip along the palm's length instead: all three rows, but
// seldom three columns. Neither is the simulator's power grasp, whose palm, its width along the
// cap's axis, touches the cap along one row (README, "The grip").
TEST(GloveWindows, RealGripsPressAStripAlongThePalmNotTheTopsDisc) {
  constexpr Eigen::Index kPalm = 133 + 10;  // palm cells among the 159 values, row by row
  constexpr double kLoaded = 25.0;          // g
  struct Spread {
    double rows = 0, columns = 0;  // fractions of the windows whose palm is loaded
  };
  auto spread = [&](const Eigen::MatrixXd& windows) {
    Spread s;
    double loaded = 0;
    for (Eigen::Index w = 0; w < windows.rows(); ++w) {
      const Eigen::Matrix<double, 3, 4, Eigen::RowMajor> grid =
          Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(windows.row(w).segment(kPalm, 12).eval().data());
      if (grid.sum() <= 0) continue;
      ++loaded;
      s.rows += (grid.rowwise().maxCoeff().array() > kLoaded).all();
      s.columns += (grid.colwise().maxCoeff().array() > kLoaded).count() >= 3;
    }
    EXPECT_GT(loaded, 30);
    s.rows /= loaded;
    s.columns /= loaded;
    return s;
  };
  const HumanWindows push = read_window_file(human("push_windows.mat"));
  for (const Eigen::MatrixXd* rows : {&push.pre, &push.post}) {
    const Spread s = spread(*rows);
    EXPECT_GE(s.rows, 0.9) << "push";
    EXPECT_GE(s.columns, 0.9) << "push";
  }
  for (const char* action : {"grasp_right", "pull"}) {
    const HumanWindows w = read_window_file(human(std::string(action) + "_windows.mat"));
    for (const Eigen::MatrixXd* rows : {&w.pre, &w.post}) {
      const Spread s = spread(*rows);
      EXPECT_GE(s.rows, 0.65) << action;
      EXPECT_LE(s.columns, 0.5) << action;
      EXPECT_GT(s.rows - s.columns, 0.3) << action;
    }
  }
}
