// Assembly for 3D printing (thesis Sec. 4.3, Fig. 4.10): the stylized parts of all segments as one
// watertight, manifold surface (their union where they overlap), and a printability report.
#pragma once
#include <cstdint>
#include <string>

#include "formwerk/core/mesh.h"

namespace formwerk::stylize {

// One closed, manifold, outward surface enclosing the union of the mesh's closed pieces (pieces:
// triangles connected through shared vertex indices, each welded on its own). Overlapping pieces
// are merged by a balanced tree of CGAL corefinement unions (exact predicates). Throws
// formwerk::Error for an empty mesh, a piece that is not a closed manifold surface or intersects
// itself, or a union CGAL cannot resolve (a non-manifold contact).
Mesh printable_union(const Mesh& parts);

struct PrintOptions {
  double print_size = 100;   // the model's longest bounding-box side when printed, mm
  double resolution = 0.4;   // the smallest wall or strut the printer makes (e.g. its nozzle), mm
  size_t thickness_samples = 4000;  // surface samples for the wall-thickness measure
  uint64_t seed = 1;
};

struct PrintReport {
  size_t triangles = 0;
  size_t components = 0;       // connected shells, the voids included
  size_t voids = 0;            // inner shells (enclosed cavities, e.g. the cells of orthogonal planes)
  bool closed = false;         // no boundary edges
  bool manifold = false;       // no non-manifold edges or vertices
  bool self_intersecting = true;
  double volume = 0;           // mesh units^3 (positive: oriented outward)
  double scale = 0;            // mm per mesh unit at print_size
  double min_thickness = 0;    // thinnest wall found (mm): ray from each sample inward to the far side
  double thickness_p01 = 0;    // 1st percentile of the samples' wall thickness, mm
  double thin_fraction = 0;    // share of the samples thinner than the resolution
  bool printable = false;      // closed, manifold, not self-intersecting, positive volume and the
                               // 1st percentile thickness at least the resolution
};

// Throws formwerk::Error for an empty mesh or absurd options.
PrintReport print_report(const Mesh& surface, const PrintOptions& options = {});
std::string print_report_json(const PrintReport& report, int indent = -1);

}  // namespace formwerk::stylize
