// Damaged bags are refused before rosbag_storage reads them (bag_check.h): rosbag trusts the
// lengths and positions in the file, so each of these would have it allocate what a header claims
// or read outside its buffers. The fuzz target's findings (fuzz/seeds/rosbag/finding-*) replay here.
#include "bag_check.h"
#include "bounded_stream.h"
#include "error_of.h"
#include "glove_bag.h"
#include "robot_bag.h"
#include "vicon_bag.h"

#include <sensor_msgs/JointState.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_env.h"

#include <cstring>
#include <fstream>
#include <iterator>

namespace pipeline::rosbridge {
namespace {

using ::testing::HasSubstr;

std::string bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

uint32_t u32_at(const std::string& bytes, size_t pos) {
  uint32_t v = 0;
  std::memcpy(&v, bytes.data() + pos, 4);
  return v;
}

void set_u32(std::string& bytes, size_t pos, uint32_t v) { std::memcpy(bytes.data() + pos, &v, 4); }

// A robot trial of three wrench rows as our writer records it.
std::string good_bag(const std::filesystem::path& file) {
  RobotLog log;
  for (int i = 0; i < 3; ++i) {
    RobotLogRow row;
    row.time = 0.01 * i;
    row.wrench(2) = -1.0 * i;
    row.gripper = 12;
    row.action = "approach";
    log.push_back(row);
  }
  {
    BagFile bag(file, rosbag::bagmode::Write);
    write_robot_log(bag.get(), log, RobotTopics{}, 100.0);
  }
  return bytes_of(file);
}

// Where the bag header's index_pos points (its 8 bytes follow the field name).
uint64_t index_pos(const std::string& bytes) {
  const size_t at = bytes.find("index_pos=");
  uint64_t v = 0;
  std::memcpy(&v, bytes.data() + at + 10, 8);
  return v;
}

TEST(RosBagCheck, WellFormedBagsPass) {
  pipe_test::TempDir tmp;
  good_bag(tmp / "trial.bag");
  EXPECT_NO_THROW(check_bag_structure(tmp / "trial.bag"));
  EXPECT_EQ(read_robot_log(tmp / "trial.bag", RobotTopics{}, 100.0).size(), 3u);
  // The fuzz target's seeds: Python's rosbag in the drivers' layouts (fuzz/rosbag_seeds.py).
  for (const char* seed : {"glove.bag", "vicon-topics.bag", "vicon-tf.bag", "robot.bag"})
    EXPECT_NO_THROW(check_bag_structure(pipe_test::source_dir() / "fuzz" / "seeds" / "rosbag" / seed)) << seed;
}

TEST(RosBagCheck, LengthsPastTheEndAreRefusedBeforeRosbagAllocatesThem) {
  pipe_test::TempDir tmp;
  const std::string good = good_bag(tmp / "good.bag");
  const auto bag = tmp / "bad.bag";

  std::string claims = good;  // the index's first record claims a 2.3 GB header (the fuzzer's first finding)
  set_u32(claims, index_pos(good), 2315255808u);
  write_bytes(bag, claims);
  const std::string e = error_of([&] { read_robot_log(bag, RobotTopics{}, 100.0); });
  EXPECT_THAT(e, HasSubstr(bag.string()));
  EXPECT_THAT(e, HasSubstr("byte " + std::to_string(index_pos(good)) + ": record header of 2315255808 bytes runs past the end of the file"));

  write_bytes(bag, good.substr(0, good.size() - 7));  // cut off
  EXPECT_THAT(error_of([&] { check_bag_structure(bag); }), HasSubstr("runs past the end of the file"));

  std::string field = good;  // the bag header's first field claims more than its header
  set_u32(field, 13 + 4, u32_at(good, 13) + 1);
  write_bytes(bag, field);
  EXPECT_THAT(error_of([&] { check_bag_structure(bag); }), HasSubstr("byte 17: header field of"));
}

TEST(RosBagCheck, PositionsThatAreNoRecordAreRefused) {
  pipe_test::TempDir tmp;
  const std::string good = good_bag(tmp / "good.bag");
  const auto bag = tmp / "bad.bag";

  std::string index = good;
  const uint64_t shifted = index_pos(good) + 1;
  std::memcpy(index.data() + index.find("index_pos=") + 10, &shifted, 8);
  write_bytes(bag, index);
  EXPECT_THAT(error_of([&] { check_bag_structure(bag); }), HasSubstr("index position is not the start of a record"));

  std::string chunk = good;  // the chunk info points one byte into its chunk
  const size_t at = chunk.find("chunk_pos=") + 10;
  uint64_t pos = 0;
  std::memcpy(&pos, chunk.data() + at, 8);
  ++pos;
  std::memcpy(chunk.data() + at, &pos, 8);
  write_bytes(bag, chunk);
  EXPECT_THAT(error_of([&] { check_bag_structure(bag); }), HasSubstr("is not the start of a record"));

  write_bytes(bag, "#ROSBAG V1.2\n" + good.substr(13));
  EXPECT_THAT(error_of([&] { check_bag_structure(bag); }), HasSubstr("only bag format 2.0 is read"));
}

TEST(RosBagCheck, ArrayLengthsBeyondTheMessageAreRefusedBeforeSizingTheArray) {
  sensor_msgs::JointState joints;
  joints.name = {"left_s0", "left_gripper"};
  joints.position = {0.5, 12};
  std::vector<uint8_t> bytes(ros::serialization::serializationLength(joints));
  ros::serialization::OStream out(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ros::serialization::serialize(out, joints);

  sensor_msgs::JointState back;
  BoundedIStream in(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ros::serialization::deserialize(in, back);
  EXPECT_EQ(back.name, joints.name);
  EXPECT_EQ(back.position, joints.position);

  // `position` claims 2^28 doubles (2 GB, the fuzzer's second finding): its length follows the two names.
  const size_t names_end = bytes.size() - 3 * 4 - 2 * 8;
  ASSERT_EQ(u32_at(std::string(bytes.begin(), bytes.end()), names_end), 2u);
  const uint32_t claim = 1u << 28;
  std::memcpy(bytes.data() + names_end, &claim, 4);
  BoundedIStream damaged(bytes.data(), static_cast<uint32_t>(bytes.size()));
  EXPECT_THROW(ros::serialization::deserialize(damaged, back), ros::serialization::StreamOverrunException);
}

TEST(RosBagCheck, FuzzFindingsAreErrorsOfEveryReader) {
  const auto seeds = pipe_test::source_dir() / "fuzz" / "seeds" / "rosbag";
  size_t findings = 0;
  for (const auto& entry : std::filesystem::directory_iterator(seeds)) {
    if (entry.path().filename().string().rfind("finding-", 0) != 0) continue;
    ++findings;
    pipe_test::TempDir tmp;
    const auto bag = tmp / "finding.bag";  // the readers take *.bag
    std::filesystem::copy_file(entry.path(), bag);
    for (const std::string& e :
         {error_of([&] { read_glove_bag(bag, GloveBagOptions{}); }), error_of([&] { read_vicon_bag(bag, ViconBagOptions{}); }),
          error_of([&] { read_robot_log(bag, RobotTopics{}, 0); }),
          error_of([&] { read_joint_states(bag, RobotTopics{}, {"s0", "s1", "e0", "e1", "w0", "w1", "w2"}, GripperDescription{}, 0); })})
      EXPECT_THAT(e, HasSubstr(bag.string())) << entry.path();
  }
  EXPECT_GE(findings, 2u);
}

}  // namespace
}  // namespace pipeline::rosbridge
