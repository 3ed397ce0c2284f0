// CGAL AABB tree (Alliez, Tayeb, Wormser: CGAL 3D fast intersection and distance computation) on a
// Simple_cartesian<double> triangle soup: ray casts and distances need no exact constructions, and
// this kernel is several times faster in wasm than the filtered one.
#include "formwerk/core/aabb_tree.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <limits>
#include <map>

#include "formwerk/core/error.h"

namespace formwerk {

namespace {
using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Point = K::Point_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;
using Segment = K::Segment_3;
using SegmentIterator = std::vector<Segment>::const_iterator;
using SegmentTraits = CGAL::AABB_traits<K, CGAL::AABB_segment_primitive<K, SegmentIterator>>;
}  // namespace

struct AabbTree::Impl {
  std::vector<Triangle> triangles;
  std::vector<uint32_t> source;  // mesh triangle index of each stored triangle
  Tree tree;
};

AabbTree::AabbTree(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  check_consistent(mesh);
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    Point p[3];
    for (int i = 0; i < 3; ++i) {
      const uint32_t v = mesh.triangles[3 * t + i];
      p[i] = Point(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
    }
    Triangle tri(p[0], p[1], p[2]);
    if (tri.is_degenerate()) continue;
    impl_->triangles.push_back(tri);
    impl_->source.push_back(uint32_t(t));
  }
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  if (!impl_->triangles.empty()) impl_->tree.accelerate_distance_queries();
}

AabbTree::~AabbTree() = default;
AabbTree::AabbTree(AabbTree&&) noexcept = default;
AabbTree& AabbTree::operator=(AabbTree&&) noexcept = default;

bool AabbTree::empty() const { return impl_->triangles.empty(); }

ClosestPoint AabbTree::closest_point(const std::array<double, 3>& q) const {
  if (empty()) throw Error("closest point query on an empty mesh");
  Point query(q[0], q[1], q[2]);
  auto [point, it] = impl_->tree.closest_point_and_primitive(query);
  ClosestPoint r;
  r.point = {point.x(), point.y(), point.z()};
  r.distance = std::sqrt(CGAL::squared_distance(query, point));
  r.triangle = impl_->source[size_t(it - impl_->triangles.cbegin())];
  return r;
}

std::optional<RayHit> AabbTree::first_hit(const std::array<double, 3>& o, const std::array<double, 3>& d) const {
  double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(len > 0)) throw Error("ray direction must be non-zero");
  if (empty()) return std::nullopt;
  Point origin(o[0], o[1], o[2]);
  K::Ray_3 ray(origin, K::Vector_3(d[0] / len, d[1] / len, d[2] / len));
  // All intersections, nearest kept: first_intersection() skips hits at the origin inconsistently
  // across CGAL versions, and we want t > 0 strictly.
  std::vector<Tree::Intersection_and_primitive_id<K::Ray_3>::Type> hits;
  impl_->tree.all_intersections(ray, std::back_inserter(hits));
  std::optional<RayHit> best;
  for (const auto& h : hits) {
    const Point* p = boost::get<Point>(&h.first);
    Point at;
    if (p) {
      at = *p;
    } else if (const auto* s = boost::get<K::Segment_3>(&h.first)) {
      // Ray lies in the triangle's plane: the nearer segment end is the hit.
      at = CGAL::squared_distance(origin, s->source()) < CGAL::squared_distance(origin, s->target()) ? s->source() : s->target();
    } else {
      continue;
    }
    double dist = std::sqrt(CGAL::squared_distance(origin, at));
    if (dist <= 0) continue;
    if (!best || dist < best->distance) {
      RayHit r;
      r.point = {at.x(), at.y(), at.z()};
      r.distance = dist;
      r.triangle = impl_->source[size_t(h.second - impl_->triangles.cbegin())];
      best = r;
    }
  }
  return best;
}

size_t AabbTree::count_hits(const std::array<double, 3>& o, const std::array<double, 3>& d) const {
  if (empty()) return 0;
  K::Ray_3 ray(Point(o[0], o[1], o[2]), K::Vector_3(d[0], d[1], d[2]));
  return impl_->tree.number_of_intersected_primitives(ray);
}

bool AabbTree::inside(const std::array<double, 3>& q) const {
  if (empty()) return false;
  // Irrational-ish directions make hits on edges and vertices (double counts) very unlikely;
  // the majority of three parities absorbs the rare one.
  static const std::array<double, 3> dirs[3] = {{0.5773502691896258, 0.6210904379, 0.5302012034},
                                                {-0.4311837, 0.7326891, -0.5266203},
                                                {0.3137285, -0.5412789, -0.7801449}};
  int votes = 0;
  for (const auto& d : dirs) votes += int(count_hits(q, d) % 2 == 1);
  return votes >= 2;
}

struct SegmentTree::Impl {
  std::vector<Segment> segments;
  CGAL::AABB_tree<SegmentTraits> tree;
};

SegmentTree::SegmentTree(const std::vector<std::array<Point, 2>>& segments) : impl_(std::make_unique<Impl>()) {
  for (const auto& s : segments) {
    const K::Point_3 a(s[0][0], s[0][1], s[0][2]), b(s[1][0], s[1][1], s[1][2]);
    if (!std::isfinite(a.x() + a.y() + a.z() + b.x() + b.y() + b.z())) throw Error("segment with a non-finite coordinate");
    if (a != b) impl_->segments.emplace_back(a, b);
  }
  impl_->tree.insert(impl_->segments.cbegin(), impl_->segments.cend());
  impl_->tree.build();
  if (!impl_->segments.empty()) impl_->tree.accelerate_distance_queries();
}

SegmentTree::~SegmentTree() = default;
SegmentTree::SegmentTree(SegmentTree&&) noexcept = default;
SegmentTree& SegmentTree::operator=(SegmentTree&&) noexcept = default;

bool SegmentTree::empty() const { return impl_->segments.empty(); }

double SegmentTree::distance(const Point& q) const {
  if (empty()) return std::numeric_limits<double>::infinity();
  return std::sqrt(impl_->tree.squared_distance(K::Point_3(q[0], q[1], q[2])));
}

}  // namespace formwerk
