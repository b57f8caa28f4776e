#include "force_frames.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>
namespace pipeline::cluster {

RowMatrix stack_frames(const VertexForces& forces) {
  if (forces.demos.empty()) throw Error("forces: no demonstrations");
  const Eigen::Index vertices = forces.demos.front().magnitude.cols();
  Eigen::Index frames = 0;
  for (const VertexForceSeries& demo : forces.demos) {
    if (demo.magnitude.cols() != vertices)
      throw Error(fmt::format("forces: demonstration '{}' has {} vertices, '{}' has {}", demo.demo_id,
                              demo.magnitude.cols(), forces.demos.front().demo_id, vertices));
    if (demo.time.size() != demo.magnitude.rows())
      throw Error(fmt::format("forces: demonstration '{}' has {} frames but {} time stamps", demo.demo_id,
                              demo.magnitude.rows(), demo.time.size()));
    if (!demo.magnitude.allFinite())
      for (Eigen::Index f = 0; f < demo.magnitude.rows(); ++f)
        for (Eigen::Index v = 0; v < vertices; ++v)
          if (!std::isfinite(demo.magnitude(f, v)))
            throw Error(fmt::format("forces: demonstration '{}' frame {} vertex {} is {}", demo.demo_id, f, v,
                                    demo.magnitude(f, v)));
    frames += demo.magnitude.rows();
  }
  if (frames == 0 || vertices == 0) throw Error("forces: no frames to categorise");
  RowMatrix points(frames, vertices);
  Eigen::Index row = 0;
  for (const VertexForceSeries& demo : forces.demos) {
    points.middleRows(row, demo.magnitude.rows()) = demo.magnitude;
    row += demo.magnitude.rows();
  }
  if ((points.array() == 0).all())
    throw Error(fmt::format("forces: all {} frames of {} demonstrations are zero everywhere; there is nothing to "
                            "categorise (was the glove's force channel recorded?)",
                            frames, forces.demos.size()));
  return points;
}

std::vector<Eigen::VectorXi> split_labels(const VertexForces& forces, const Eigen::VectorXi& labels) {
  std::vector<Eigen::VectorXi> out;
  Eigen::Index row = 0;
  for (const VertexForceSeries& demo : forces.demos) {
    out.push_back(labels.segment(row, demo.magnitude.rows()));
    row += demo.magnitude.rows();
  }
  return out;
}

}  // namespace pipeline::cluster
