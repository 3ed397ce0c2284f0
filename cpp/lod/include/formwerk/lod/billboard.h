// Billboard generators and the simplification quality measure of adaptive billboard clouds
// (thesis Sec. 3.2.3 and 3.3, Eq. 3.1-3.4).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk::lod {

using Point3 = std::array<double, 3>;

// A planar quad: corner + s * u + t * v for s, t in [0, 1]. u and v are orthogonal.
struct Billboard {
  Point3 corner{0, 0, 0};
  Point3 u{1, 0, 0};  // edge vector, mesh units
  Point3 v{0, 1, 0};  // edge vector, mesh units
  Point3 normal() const;  // unit, u x v
  double area() const;
  // Distance from p to the quad (to the rectangle, not to its infinite plane).
  double distance(const Point3& p) const;
};

enum class BillboardGenerator {
  basic_cross,      // two orthogonal quads sharing the main axis from the connector point
  plane_fit,        // one quad in the least-squares plane of the vertices
  plane_fit_strip,  // consecutive quads along the main axis, each plane constrained by the previous end
};
const char* generator_name(BillboardGenerator g);

struct BillboardSet {
  BillboardGenerator generator = BillboardGenerator::plane_fit;
  std::vector<Billboard> quads;  // 2 for basic_cross, 1 for plane_fit, `sections` for the strip
};

// The geometry a billboard set replaces: triangles of `mesh` (indices), e.g. a sub-graph's leaves
// and twigs. Every generator throws formwerk::Error when the triangles have no extent.
BillboardSet basic_cross(const Mesh& mesh, const std::vector<uint32_t>& triangles, const Point3& connector);
BillboardSet plane_fit(const Mesh& mesh, const std::vector<uint32_t>& triangles);
BillboardSet plane_fit_strip(const Mesh& mesh, const std::vector<uint32_t>& triangles, const Point3& connector,
                             int sections = 3);
// The three at once (plane fit, basic cross, strip), gathering the vertices once.
std::array<BillboardSet, 3> all_generators(const Mesh& mesh, const std::vector<uint32_t>& triangles,
                                           const Point3& connector, int sections = 3);

// Coverage C(B), Eq. 3.1: a face is valid when all its vertices lie within epsilon of one quad;
// every face counts with its area projected onto its nearest quad's plane; C = valid / all, in [0, 1].
// epsilon in mesh units.
double coverage(const Mesh& mesh, const std::vector<uint32_t>& triangles, const BillboardSet& billboards,
                double epsilon);
// The same for several candidate sets over one triangle set (the geometry is gathered once).
std::vector<double> coverage(const Mesh& mesh, const std::vector<uint32_t>& triangles,
                             const std::vector<const BillboardSet*>& candidates, double epsilon);

// Metaball density field over generator points (leaf centres), Eq. 3.2, and its normalised
// occlusion sigma, Eq. 3.3 (d_max = the field's maximum, taken over the generator points).
class OcclusionField {
 public:
  // influence_radius in mesh units (the thesis: 0.01 of the unit cube). Throws on radius <= 0.
  OcclusionField(std::vector<Point3> generators, double influence_radius);
  double density(const Point3& q) const;    // F(q) = sum_i D_i(q), exact
  // sigma(q) in [0, 1]. Exact for up to kExactGenerators generators; above, F is splatted once onto
  // a grid of spacing r/6 and interpolated trilinearly (within about 5% of the exact peak), since
  // the exact sum costs as many kernel evaluations per query as there are generators in reach.
  double occlusion(const Point3& q) const;
  static constexpr size_t kExactGenerators = 2048;
  double max_density() const { return d_max_; }
  // Mean occlusion at the triangles' centroids (sigma-bar in Eq. 3.4).
  double mean_occlusion(const Mesh& mesh, const std::vector<uint32_t>& triangles) const;
  // sigma at every triangle's centroid, computed once (the optimiser's quality queries use it).
  std::vector<double> triangle_occlusion(const Mesh& mesh) const;

 private:
  std::vector<Point3> points_;
  double radius_;
  double d_max_ = 0;
  std::vector<std::vector<uint32_t>> cells_;  // uniform grid of cell size radius over the points
  std::array<double, 3> origin_{};
  std::array<double, 3> cell_size_{};
  std::array<int, 3> dims_{};
  int cell_of(double x, int axis) const;
  // Sampled density (empty when exact): dims g_dims_, origin g_origin_, spacing g_step_.
  std::vector<float> grid_;
  std::array<double, 3> g_origin_{};
  std::array<int, 3> g_dims_{};
  double g_step_ = 0;
  double field_value(const Point3& q) const;  // grid interpolation or exact density
};

// quality(B) = sigma-bar(B) * C(B), Eq. 3.4; with occlusion switched off (field == nullptr) the
// quality is C(B) alone.
double quality(const Mesh& mesh, const std::vector<uint32_t>& triangles, const BillboardSet& billboards,
               double epsilon, const OcclusionField* field);
// The same with sigma per triangle precomputed (OcclusionField::triangle_occlusion); nullptr = off.
double quality(const Mesh& mesh, const std::vector<uint32_t>& triangles, const BillboardSet& billboards,
               double epsilon, const std::vector<double>* triangle_occlusion);

}  // namespace formwerk::lod
