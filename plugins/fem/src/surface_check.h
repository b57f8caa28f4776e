// Checks that a triangle surface bounds a volume before it goes to the mesher, so that the user
// reads which edge or which two triangles are wrong instead of a mesher's abort.
#pragma once

#include <Eigen/Core>

#include <string>

namespace pipeline::fem {

// Throws pipeline::Error naming `name` and the offending element when the surface has an index out
// of range, a degenerate triangle, an edge not shared by exactly two triangles (a hole or a
// non-manifold edge), inconsistently oriented neighbours, inward-facing triangles (negative
// enclosed volume), or two triangles that intersect (other than along shared vertices/edges).
void check_closed_surface(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& faces, const std::string& name);

// The volume enclosed by a closed, consistently oriented surface (negative if it faces inward).
double enclosed_volume(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& faces);

}  // namespace pipeline::fem
