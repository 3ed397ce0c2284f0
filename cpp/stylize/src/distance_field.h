// Inside the stylize module only: the signed distance field of a segment's closed solid (thesis
// Sec. 4.5: growth patterns sample their seeds inside the segment within a band of its surface,
// and stay inside it), and generalised cylinders along curves with parallel-transport frames
// (Sec. 4.5.1, after Hanson and Ma).
#pragma once
#include <array>
#include <vector>

#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/mesh.h"
#include "formwerk/core/vec.h"

namespace formwerk::stylize {

class DistanceField {
 public:
  // The solid must be closed and oriented outward.
  explicit DistanceField(const Mesh& solid);
  // Signed distance: positive inside the solid, mesh units.
  double depth(const Vec3& p) const;
  // A point near p at depth >= d when the solid is that thick there (moved along the direction
  // to the nearest surface point; a few steps); otherwise the deepest point found on the way.
  Vec3 push_inside(const Vec3& p, double d) const;
  // The first crossing of the surface on the segment a-b, if any.
  bool crossing(const Vec3& a, const Vec3& b, Vec3& hit) const;
  const AabbTree& tree() const { return tree_; }

 private:
  Mesh solid_;
  std::vector<Vec3> normals_;  // per triangle, outward unit
  AabbTree tree_;
};

// A closed generalised cylinder along the polyline `centres` (at least two distinct points) with a
// radius per centre: rings of `sides` vertices in parallel-transport frames, flat caps. Consecutive
// duplicate centres are skipped. An empty mesh when fewer than two distinct centres remain.
Mesh sweep_tube(const std::vector<Vec3>& centres, const std::vector<double>& radii, int sides);

// Points on a centripetal Catmull-Rom spline through `controls`, about `step` apart.
std::vector<Vec3> catmull_rom(const std::vector<Vec3>& controls, double step);

}  // namespace formwerk::stylize
