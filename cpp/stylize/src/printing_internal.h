// Inside the stylize module only: the printable assembly's exact-arithmetic pieces.
#pragma once
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

#include "formwerk/core/mesh.h"
#include "plane_slabs.h"
#include "surface_mesh.h"

namespace formwerk::stylize {

// Unions with exact constructions: with rounded intersection points an intermediate union can
// intersect itself, which the next corefinement does not survive.
using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactMesh = CGAL::Surface_mesh<Exact::Point_3>;

ExactMesh to_exact(const SurfaceMesh& sm);

// The union of closed exact meshes: a balanced tree of corefinement unions in the given order.
// Throws formwerk::Error where CGAL cannot resolve a union (a non-manifold contact).
ExactMesh unite(std::vector<ExactMesh> pieces);

// A plane pattern cut exactly: the union of the slabs as boxes a little larger than the solid
// across them (in `frame`), intersected with the closed solid once. Pieces cut one by one with
// rounded arithmetic and united do not survive: where slabs cross, each piece's copy of the
// solid's surface lies a rounding away from the other's, and the union's faces cross.
ExactMesh exact_slabs(const Mesh& solid, const std::vector<Slab>& slabs, const PatternFrame& frame);

// The exact surface rounded to a float Mesh that stays closed, manifold and free of
// self-intersections where that can be reached (see printing.cpp); one element "print".
Mesh round_for_print(const ExactMesh& exact, double diagonal);

// printable_union of the parts together with parts already exact.
Mesh printable_union_with(const Mesh& parts, std::vector<ExactMesh> exact_parts);

}  // namespace formwerk::stylize
