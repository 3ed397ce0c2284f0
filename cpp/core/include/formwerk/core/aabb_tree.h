// Spatial queries on a triangle mesh through CGAL's AABB tree (CGAL types stay in the .cpp).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk {

struct ClosestPoint {
  std::array<double, 3> point{0, 0, 0};
  double distance = 0;    // Euclidean, mesh units
  uint32_t triangle = 0;  // index of the triangle that holds `point`
};

struct RayHit {
  std::array<double, 3> point{0, 0, 0};
  double distance = 0;    // along the (normalised) ray direction, mesh units
  uint32_t triangle = 0;
};

class AabbTree {
 public:
  // Builds the tree over the mesh's triangles (degenerate ones are skipped). The mesh is copied.
  explicit AabbTree(const Mesh& mesh);
  ~AabbTree();
  AabbTree(AabbTree&&) noexcept;
  AabbTree& operator=(AabbTree&&) noexcept;
  AabbTree(const AabbTree&) = delete;
  AabbTree& operator=(const AabbTree&) = delete;

  bool empty() const;
  // Throws formwerk::Error on an empty tree.
  ClosestPoint closest_point(const std::array<double, 3>& query) const;
  // Nearest hit along origin + t * direction, t > 0; nullopt when nothing is hit.
  std::optional<RayHit> first_hit(const std::array<double, 3>& origin,
                                   const std::array<double, 3>& direction) const;
  // Number of triangles the ray crosses (t > 0).
  size_t count_hits(const std::array<double, 3>& origin, const std::array<double, 3>& direction) const;
  // Inside/outside of a closed mesh: majority vote of crossing parity over three fixed,
  // non-axis-aligned rays. Meaningful only for closed meshes.
  bool inside(const std::array<double, 3>& query) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Distances to a set of line segments (CGAL's AABB tree over segments), e.g. to compare polylines.
class SegmentTree {
 public:
  using Point = std::array<double, 3>;
  // Zero-length segments are skipped.
  explicit SegmentTree(const std::vector<std::array<Point, 2>>& segments);
  ~SegmentTree();
  SegmentTree(SegmentTree&&) noexcept;
  SegmentTree& operator=(SegmentTree&&) noexcept;
  SegmentTree(const SegmentTree&) = delete;
  SegmentTree& operator=(const SegmentTree&) = delete;

  bool empty() const;
  // Distance from `query` to the nearest segment, mesh units; +infinity when there is none.
  double distance(const Point& query) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formwerk
