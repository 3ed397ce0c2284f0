// Segments of a model for stylization (thesis Sec. 4.3): the parts a fill pattern is applied to,
// each with a closed solid that volume operations (clipping, inside tests) can rely on.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk::stylize {

struct SegmentOptions {
  bool connected_components = false;  // one segment per connected component instead of per element
  // Segments that are not closed, manifold and consistently oriented (polygon soups, open shells)
  // are replaced by their alpha wrap (CGAL Alpha_wrap_3): a closed, manifold surface around them.
  double wrap_alpha = 0.02;   // the wrap's ball radius, fraction of the segment's bounding-box diagonal
  double wrap_offset = 0.002; // the wrap's distance from the input, fraction of the diagonal
  // Tree crowns (Sec. 4.6, Fig. 4.13): the leaves clustered into this many lobes (k-means on the
  // leaves' centres, seeded), each lobe one segment, wrapped into a closed blob; 0 = off. Leaves:
  // the elements named like leaves (leaf, leaves, foliage, needle, crown), else the connected
  // components smaller than 5% of the model's bounding-box diagonal.
  int crown_lobes = 0;
  uint64_t seed = 1;  // for the lobes' clustering
  // Automatic segmentation (CGAL Surface_mesh_segmentation; Shapira et al. 2008): each element
  // (or component) split into parts of similar shape diameter (SDF, rays in a cone into the
  // volume), soft-clustered into this many levels and cut along concave boundaries by a graph
  // cut; 0 = off. Parts are named "<element>_part_N". Elements that are not manifold surfaces,
  // or of fewer than 64 triangles, stay whole.
  int sdf_clusters = 0;
  double sdf_smoothing = 0.26;  // the graph cut's smoothing (CGAL's lambda, [0, 1]): higher, fewer parts
};

struct Segment {
  uint32_t id = 0;                  // index in the model's segment list
  std::string name;                 // the element's name, or "component_N" / "selection" / "lobe_N" /
                                    // "<element>_part_N"
  std::vector<uint32_t> triangles;  // into the model (triangles with area)
  Mesh solid;                       // closed, manifold, outward-oriented: the triangles welded, or
                                    // their alpha wrap; one element named like the segment
  bool wrapped = false;             // the solid is an alpha wrap
};

// One segment per element of the model when it has several (else per connected component, or
// always with connected_components); with crown_lobes, the leaves' lobes instead of the leaves;
// with sdf_clusters, each of these split into its SDF parts.
// Throws formwerk::Error for an empty model, absurd options, or lobes asked of a model without
// leaves.
std::vector<Segment> model_segments(const Mesh& model, const SegmentOptions& options = {});

// A segment of the given triangles (a user's selection of several elements as one segment).
// Throws formwerk::Error for an empty or out-of-range selection or one without area.
Segment make_segment(const Mesh& model, const std::vector<uint32_t>& triangles, const std::string& name,
                     const SegmentOptions& options = {});

// Signed volume of a closed mesh (positive when oriented outward), mesh units^3.
double signed_volume(const Mesh& mesh);

}  // namespace formwerk::stylize
