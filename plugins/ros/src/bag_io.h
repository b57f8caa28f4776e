// What every bag reader and writer shares: finding bags, checking that the topics a reader needs
// are there with the types it expects, and the mapping between the recordings' clock (seconds)
// and ROS stamps.
#pragma once

#include "bounded_stream.h"

#include <pipe/error.h>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <ros/exception.h>
#include <ros/message_traits.h>
#include <ros/time.h>

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pipeline::rosbridge {

// The *.bag files of a directory (sorted), or the one file given.
std::vector<std::filesystem::path> list_bags(const std::filesystem::path& file_or_directory);

// A bag file, open for reading or writing. rosbag::Bag loads its encryption plugin through
// pluginlib, whose class loader breaks when threads create or destroy bags at the same time (the
// engine runs stages in parallel), so creating, opening, closing and destroying a bag take one
// process-wide lock; reading and writing messages do not.
class BagFile {
 public:
  // Throws pipeline::Error naming the file; Write replaces it.
  BagFile(const std::filesystem::path& file, rosbag::bagmode::BagMode mode);
  ~BagFile();
  BagFile(const BagFile&) = delete;
  BagFile& operator=(const BagFile&) = delete;
  rosbag::Bag& get() { return *bag_; }
  void close();

 private:
  std::unique_ptr<rosbag::Bag> bag_;
};

// A bag opened for reading, with the type of each topic it holds.
class BagReader {
 public:
  explicit BagReader(const std::filesystem::path& file);  // throws pipeline::Error naming the file

  const std::filesystem::path& file() const { return file_; }
  bool has(const std::string& topic) const { return types_.count(topic) > 0; }
  // The topic's message type ("geometry_msgs/WrenchStamped"), or "" when absent.
  std::string type(const std::string& topic) const;
  const std::map<std::string, std::string>& topics() const { return types_; }
  // Throws one pipeline::Error naming the file, every missing topic and the topics present.
  void require(const std::vector<std::string>& topics) const;

  // Calls f(message, record time) for every message of `topic` in record-time order; the topic
  // must hold messages of type M (same md5 sum), else pipeline::Error names file, topic and types.
  template <class M, class F>
  void each(const std::string& topic, F&& f) {
    expect<M>(topic);
    rosbag::View view(bag_.get(), rosbag::TopicQuery(topic));
    const std::string md5 = ros::message_traits::md5sum<M>();
    std::vector<uint8_t> bytes;
    size_t index = 0;
    for (const rosbag::MessageInstance& m : view) {
      if (m.getMD5Sum() != md5)
        throw Error(fmt::format("{}: topic '{}': cannot read a {}", file_.string(), topic, m.getDataType()));
      // Not m.instantiate<M>(): its stream trusts the array lengths in the bytes (bounded_stream.h).
      M message;
      try {
        bytes.resize(m.size());
        ros::serialization::OStream out(bytes.data(), static_cast<uint32_t>(bytes.size()));
        m.write(out);
        BoundedIStream in(bytes.data(), static_cast<uint32_t>(bytes.size()));
        ros::serialization::deserialize(in, message);
      } catch (const ros::Exception& e) {  // the message's bytes end before its fields do
        throw Error(fmt::format("{}: topic '{}': message {}: {}", file_.string(), topic, index, e.what()));
      }
      f(message, m.getTime());
      ++index;
    }
  }

  template <class M>
  void expect(const std::string& topic) const {
    const std::string want = ros::message_traits::datatype<M>();
    const std::string md5 = ros::message_traits::md5sum<M>();
    auto it = md5_.find(topic);
    if (it == md5_.end()) throw Error(fmt::format("{}: no topic '{}'", file_.string(), topic));
    if (it->second != md5)
      throw Error(fmt::format("{}: topic '{}' holds {} (md5 {}), expected {} (md5 {})", file_.string(), topic,
                              type(topic), it->second, want, md5));
  }

 private:
  std::filesystem::path file_;
  BagFile bag_;
  std::map<std::string, std::string> types_, md5_;
};

// Seconds of the recordings' clock <-> ROS stamps: stamp = seconds + origin. Throws
// pipeline::Error naming `where` when the stamp would be negative or not finite.
ros::Time to_stamp(double seconds, double origin, const std::string& where);
double to_seconds(const ros::Time& stamp, double origin);
// Bags refuse a record time of zero; a message stamped 0 is recorded at the first nanosecond.
ros::Time record_time(const ros::Time& stamp);


}  // namespace pipeline::rosbridge
