// Where contact is measured on a body's surface. Vertices alone leave the force field sparse:
// an obstacle's edge or corner pressing into a face between vertices is not felt, and a flat pad
// loads only the few vertices under it. Each boundary triangle is therefore split into s^2 equal
// sub-triangles (s = its longest edge over `spacing`, rounded up) and a contact point placed at
// each corner of the refined lattice, weighted by a third of the area of the sub-triangles
// around it: the vertex-lumped rule of the refined surface, which integrates area exactly and is
// the plain vertex rule for s = 1. Points on a shared edge or vertex are one point, whatever
// triangle produced them, so each point's weight is its whole share of the surface.
#pragma once

#include "contact.h"

#include <pipe/vocab/tet_mesh.h>

#include <vector>

namespace pipeline::fem {

// Contact points of `mesh`'s boundary with barrier stiffness kappa_q = young * A_q / dhat
// (contact.h); `spacing` <= 0 puts points at the vertices only. In a deterministic order.
std::vector<ContactPoint> surface_contact_points(const TetMesh& mesh, double young, double dhat, double spacing);

}  // namespace pipeline::fem
