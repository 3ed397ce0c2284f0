// Validation and repair of triangle meshes: welding, degenerate/duplicate removal, manifoldness.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk {

struct ValidationReport {
  size_t vertices = 0;
  size_t triangles = 0;
  size_t boundary_edges = 0;      // edges with exactly one incident triangle
  size_t boundary_loops = 0;      // closed chains of boundary edges
  size_t non_manifold_edges = 0;  // edges with more than two incident triangles
  size_t non_manifold_vertices = 0;  // vertices whose incident triangles form more than one fan
  size_t inconsistent_edges = 0;  // manifold edges whose two triangles disagree on orientation
  size_t degenerate_triangles = 0;  // repeated index or zero area
  bool closed = false;    // no boundary edges, no non-manifold edges (watertight)
  bool manifold = false;  // no non-manifold edges or vertices
  bool oriented = false;  // manifold and consistently oriented
};

// Topology is computed on positions welded exactly (vertices with identical coordinates are one
// vertex), so UV or normal seams do not count as boundaries. The mesh is not changed.
ValidationReport validate(const Mesh& mesh);

struct RepairOptions {
  double weld_tolerance = 0.0;  // vertices closer than this are merged; 0 = identical positions only;
                                // units: the mesh's own units
  bool keep_attribute_seams = true;  // vertices at one position with different normals or UVs
                                     // (seams) stay separate; false merges them (first one's kept)
  bool drop_degenerate = true;   // triangles with a repeated vertex or zero area
  bool drop_duplicates = true;   // triangles on the same three vertices (any order); the first stays
  bool drop_unused_vertices = true;
};

struct RepairReport {
  size_t welded_vertices = 0;
  size_t dropped_degenerate = 0;
  size_t dropped_duplicates = 0;
  size_t dropped_unused_vertices = 0;
  ValidationReport after;
};

RepairReport repair(Mesh& mesh, const RepairOptions& options = {});

// Whether two triangles that share no vertex intersect, or two that share some touch elsewhere (CGAL's
// does_self_intersect). Degenerate triangles count as self-intersections.
bool self_intersects(const Mesh& mesh);
// The intersecting triangle pairs (indices) of an oriented manifold mesh (throws Error otherwise);
// with `faces`, only among those triangles.
std::vector<std::pair<uint32_t, uint32_t>> self_intersecting_pairs(const Mesh& mesh, const std::vector<uint32_t>* faces = nullptr);

// Isotropic remeshing (CGAL's Polygon Mesh Processing, after Botsch and Kobbelt 2004) of a closed,
// oriented manifold (welded exactly first): edges near `edge_length` (mesh units), sharp edges (a
// dihedral angle beyond `feature_angle_deg` from flat) kept as polylines with their corners, every
// vertex on the input surface. The edge length is raised where the result would exceed
// `max_triangles`. Only positions and triangles are kept. Throws formwerk::Error for an open or
// non-manifold mesh or absurd parameters.
struct RemeshOptions {
  double edge_length = 0;         // target edge length, mesh units (> 0)
  double feature_angle_deg = 60;  // sharper edges are kept, degrees in (0, 180)
  int iterations = 3;             // remeshing passes, [1, 20]
  size_t max_triangles = 200000;  // about at most this many triangles
};
Mesh isotropic_remeshed(const Mesh& mesh, const RemeshOptions& options);

// Simplification by edge collapse (CGAL's Surface Mesh Simplification with Garland-Heckbert plane
// quadrics, normal flips refused) within an error bound: collapses go cheapest first and stop
// before one whose quadric error (the sum of squared distances of the new vertex to the planes of
// the original faces merged into it) exceeds max_error^2, so no vertex leaves the original surface's
// planes by more than max_error. Positions are welded exactly first; each material's triangles are
// simplified on their own; a surviving vertex keeps its original normal and UV (at a UV seam one
// side's). Element ids are not kept (one element). Throws formwerk::Error for absurd parameters.
struct DecimateOptions {
  double max_error = 0;  // largest quadric distance, mesh units (> 0)
};
Mesh decimated(const Mesh& mesh, const DecimateOptions& options);

// Gives every connected component (triangles sharing a welded vertex) its own element id, named
// "<prefix><index>", ordered by the first triangle of each component.
// Returns the number of components.
size_t segment_connected_components(Mesh& mesh, const std::string& prefix = "component_");

// The given triangles grouped into connected components (sharing a vertex position), each list in
// the order the triangles were given, components ordered by their first triangle.
std::vector<std::vector<uint32_t>> connected_components(const Mesh& mesh, const std::vector<uint32_t>& triangles);

// The parts a module works on: the triangles with area grouped by element (ascending element ids,
// named as the file names them) when more than one element has area, else (or always, with
// `components`) by connected component, named "component_N". Empty for a mesh without area.
struct TriangleGroups {
  std::vector<std::vector<uint32_t>> triangles;  // per group, into the mesh
  std::vector<std::string> names;                // per group
};
TriangleGroups element_or_component_groups(const Mesh& mesh, bool components = false);

// The distinct vertices used by the given triangles, sorted; with `weld` (e.g. exact_weld_map) the
// welded representatives. Throws formwerk::Error for a triangle index out of range.
std::vector<uint32_t> triangle_vertices(const Mesh& mesh, const std::vector<uint32_t>& triangles,
                                        const std::vector<uint32_t>* weld = nullptr);

// Vertex map that merges vertices with identical positions: result[i] is the smallest index with the
// same coordinates as vertex i.
std::vector<uint32_t> exact_weld_map(const Mesh& mesh);

}  // namespace formwerk
