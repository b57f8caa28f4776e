// A per-vertex force plot of one primitive as SVG: the object's surface vertices seen from above
// (x-y) and from the side (x-z), coloured by force magnitude.
#pragma once

#include <pipe/vocab/primitive_forces.h>

#include <string>

namespace pipeline::fem {

std::string force_plot_svg(const Eigen::MatrixX3d& vertices, const PrimitiveForce& primitive);

}  // namespace pipeline::fem
