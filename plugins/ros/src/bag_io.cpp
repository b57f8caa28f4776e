#include "bag_io.h"

#include "bag_check.h"

#include <algorithm>
#include <cmath>
#include <mutex>

namespace pipeline::rosbridge {

std::vector<std::filesystem::path> list_bags(const std::filesystem::path& p) {
  if (!std::filesystem::exists(p)) throw Error(fmt::format("no bag or directory '{}'", p.string()));
  if (!std::filesystem::is_directory(p)) return {p};
  std::vector<std::filesystem::path> bags;
  for (const auto& entry : std::filesystem::directory_iterator(p))
    if (entry.is_regular_file() && entry.path().extension() == ".bag") bags.push_back(entry.path());
  std::sort(bags.begin(), bags.end());
  if (bags.empty()) throw Error(fmt::format("directory '{}' has no *.bag files", p.string()));
  return bags;
}

namespace {
std::mutex& bag_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

BagFile::BagFile(const std::filesystem::path& file, rosbag::bagmode::BagMode mode) {
  if (mode == rosbag::bagmode::Read) check_bag_structure(file);
  std::lock_guard<std::mutex> lock(bag_mutex());
  bag_ = std::make_unique<rosbag::Bag>();
  try {
    bag_->open(file.string(), mode);
  } catch (const std::exception& e) {  // rosbag's BagException, and pluginlib's for a bag header naming an encryptor
    bag_.reset();
    throw Error(fmt::format("cannot {} bag '{}': {}", mode == rosbag::bagmode::Read ? "open" : "write", file.string(), e.what()));
  }
}

void BagFile::close() {
  std::lock_guard<std::mutex> lock(bag_mutex());
  if (bag_) bag_->close();
}

BagFile::~BagFile() {
  std::lock_guard<std::mutex> lock(bag_mutex());
  bag_.reset();
}

BagReader::BagReader(const std::filesystem::path& file) : file_(file), bag_(file, rosbag::bagmode::Read) {
  rosbag::View all(bag_.get());
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    types_[c->topic] = c->datatype;
    md5_[c->topic] = c->md5sum;
  }
}

std::string BagReader::type(const std::string& topic) const {
  auto it = types_.find(topic);
  return it == types_.end() ? std::string() : it->second;
}

void BagReader::require(const std::vector<std::string>& topics) const {
  std::vector<std::string> missing;
  for (const auto& t : topics)
    if (!has(t)) missing.push_back("'" + t + "'");
  if (missing.empty()) return;
  std::vector<std::string> present;
  for (const auto& [t, type] : types_) present.push_back(fmt::format("{} ({})", t, type));
  throw Error(fmt::format("{}: missing topic{} {}; the bag has {}", file_.string(), missing.size() > 1 ? "s" : "",
                          fmt::join(missing, ", "), present.empty() ? "no topics" : fmt::format("{}", fmt::join(present, ", "))));
}

ros::Time to_stamp(double seconds, double origin, const std::string& where) {
  const double t = seconds + origin;
  if (!std::isfinite(t) || t < 0 || t > 4294967295.0)
    throw Error(fmt::format("{}: time {} s (+ time_origin {} s) is not a valid ROS stamp", where, seconds, origin));
  // As to_seconds: the sum as one double would keep only 0.2 us of a 2017 stamp.
  const double whole = std::floor(origin), rest = seconds + (origin - whole), rest_whole = std::floor(rest);
  auto sec = static_cast<int64_t>(whole) + static_cast<int64_t>(rest_whole);
  auto nsec = static_cast<int64_t>(std::llround((rest - rest_whole) * 1e9));
  if (nsec >= 1000000000) ++sec, nsec -= 1000000000;
  return ros::Time(static_cast<uint32_t>(sec), static_cast<uint32_t>(nsec));
}

double to_seconds(const ros::Time& stamp, double origin) {
  // Whole seconds apart from the fraction: a stamp near 1.5e9 s as one double keeps only 0.2 us.
  const double whole = std::floor(origin);
  return (static_cast<double>(stamp.sec) - whole) + (static_cast<double>(stamp.nsec) * 1e-9 - (origin - whole));
}

ros::Time record_time(const ros::Time& stamp) { return std::max(stamp, ros::TIME_MIN); }

}  // namespace pipeline::rosbridge
