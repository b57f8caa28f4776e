#include "vicon_writer.h"

#include <pipe/error.h>
#include <pipe/io.h>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <cmath>

namespace pipeline::glove {

void write_vicon_csv(const std::filesystem::path& file, const MocapRecording& rec, double rate_hz) {
  constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
  std::string out = fmt::format("Objects\n{}\n", rate_hz);
  std::string names = ",", columns = "Frame,Sub Frame", units = ",";
  for (const RigidBodyTrack& b : rec.bodies) {
    names += "," + b.name + ",,,,,";
    columns += ",RX,RY,RZ,TX,TY,TZ";
    units += ",deg,deg,deg,mm,mm,mm";
  }
  out += names + "\n" + columns + "\n" + units + "\n";
  for (Eigen::Index f = 0; f < rec.time.size(); ++f) {
    out += fmt::format("{},0", f + 1);
    for (const RigidBodyTrack& b : rec.bodies) {
      if (!b.valid[static_cast<size_t>(f)]) {
        out += ",,,,,,";
        continue;
      }
      const Eigen::Quaterniond q(b.orientation(f, 0), b.orientation(f, 1), b.orientation(f, 2), b.orientation(f, 3));
      const Eigen::AngleAxisd aa(q.normalized());
      const Eigen::Vector3d r = aa.axis() * aa.angle() * kRadToDeg;
      const Eigen::Vector3d t = b.position.row(f).transpose() * 1000.0;
      out += fmt::format(",{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}", r.x(), r.y(), r.z(), t.x(), t.y(), t.z());
    }
    out += "\n";
  }
  io::write_file_atomic(file, out);
  std::filesystem::path meta = file;
  meta.replace_extension(".json");
  io::write_json(meta, {{"start_time", rec.time.size() ? rec.time(0) : 0.0}, {"rate_hz", rate_hz}});
}

}  // namespace pipeline::glove
