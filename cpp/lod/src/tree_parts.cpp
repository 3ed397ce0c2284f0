// Wood/leaf separation and leaf instance detection (thesis Sec. 3.2.1). Two leaves are the same
// shape when they have the same counts and their sorted pairwise vertex distances agree: a
// signature invariant under rotation and translation.
#include "formwerk/lod/tree_parts.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <string>
#include <unordered_map>

#include "formwerk/core/error.h"
#include <Eigen/Dense>

#include "formwerk/core/repair.h"

namespace formwerk::lod {

namespace {

bool leaf_name(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s.find("leaf") != std::string::npos || s.find("leaves") != std::string::npos ||
         s.find("needle") != std::string::npos || s.find("foliage") != std::string::npos;
}

// Leaves are (nearly) planar, twigs of the same size are tubes. Planarity: the largest eigenvalue
// of the area-weighted normal tensor sum(a n n^T) / sum(a), 1 for a plane (one- or two-sided),
// about 1/2 for a tube (however curved), 1/3 for a sphere.
bool is_flat(const Mesh& m, const std::vector<uint32_t>& tris, double min_planarity) {
  Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();
  double total = 0;
  for (uint32_t t : tris) {
    const float* p[3];
    for (int i = 0; i < 3; ++i) p[i] = &m.positions[3 * m.triangles[3 * t + i]];
    Eigen::Vector3d u(p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]);
    Eigen::Vector3d v(p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]);
    Eigen::Vector3d n = u.cross(v);
    const double area2 = n.norm();
    if (area2 <= 0) continue;
    n /= area2;
    tensor += area2 * n * n.transpose();
    total += area2;
  }
  if (total <= 0) return true;  // a degenerate sliver counts as flat
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(tensor / total);
  return es.eigenvalues()[2] >= min_planarity;
}

struct Signature {
  size_t triangles = 0, vertices = 0;
  std::vector<double> distances;  // sorted pairwise distances (at most 32 vertices), else radii
};

Signature signature_of(const Mesh& m, const std::vector<uint32_t>& tris, const std::vector<uint32_t>& weld) {
  const std::vector<uint32_t> verts = triangle_vertices(m, tris, &weld);
  Signature s;
  s.triangles = tris.size();
  s.vertices = verts.size();
  auto dist = [&](uint32_t a, uint32_t b) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      double d = double(m.positions[3 * a + k]) - m.positions[3 * b + k];
      d2 += d * d;
    }
    return std::sqrt(d2);
  };
  if (verts.size() <= 32) {
    for (size_t i = 0; i < verts.size(); ++i)
      for (size_t j = i + 1; j < verts.size(); ++j) s.distances.push_back(dist(verts[i], verts[j]));
  } else {
    // Large leaves: distances from the centroid-nearest vertex order are not stable; use the
    // sorted distances to the vertex centroid instead (still rigid-invariant).
    double c[3] = {0, 0, 0};
    for (uint32_t v : verts)
      for (int k = 0; k < 3; ++k) c[k] += m.positions[3 * v + k] / double(verts.size());
    for (uint32_t v : verts) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (m.positions[3 * v + k] - c[k]) * (m.positions[3 * v + k] - c[k]);
      s.distances.push_back(std::sqrt(d2));
    }
  }
  std::sort(s.distances.begin(), s.distances.end());
  return s;
}

}  // namespace

TreeParts split_tree(const Mesh& m, const TreePartsOptions& o) {
  check_consistent(m);
  if (m.triangles.empty()) throw Error("the tree model is empty");
  if (!(o.leaf_max_size > 0 && o.leaf_max_size <= 1)) throw Error("leaf size limit must be in (0, 1] of the tree size");
  if (!(o.shape_tolerance >= 0 && o.shape_tolerance < 1)) throw Error("leaf shape tolerance must be in [0, 1)");
  const std::vector<uint32_t> weld = exact_weld_map(m);
  TreeParts parts;
  std::vector<uint32_t> leaf_candidates, all;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const uint32_t e = m.element_of(t);
    const bool named = e < m.element_names.size() && leaf_name(m.element_names[e]);
    parts.leaves_from_names |= named;
    (named ? leaf_candidates : all).push_back(uint32_t(t));
  }
  const double diag = bounds(m).diagonal();
  std::vector<std::vector<uint32_t>> components = connected_components(m, parts.leaves_from_names ? leaf_candidates : all);
  if (parts.leaves_from_names) parts.wood_triangles = all;

  // Each component's rigid-invariant signature is matched against the leaf shapes seen so far. A
  // copy of a known leaf is a leaf with that leaf's area and size (treated once); only a new shape
  // is tested against the leaf criteria and measured.
  std::map<std::pair<size_t, size_t>, std::vector<std::pair<uint32_t, Signature>>> buckets;
  for (auto& tris : components) {
    Signature sig = signature_of(m, tris, weld);
    const double scale = sig.distances.empty() ? 0.0 : sig.distances.back();  // diameter (or largest radius)
    auto& bucket = buckets[{sig.triangles, sig.vertices}];
    int64_t proto = -1;
    for (const auto& [candidate, psig] : bucket) {
      if (psig.distances.size() != sig.distances.size()) continue;
      double worst = 0;
      for (size_t i = 0; i < sig.distances.size() && worst <= o.shape_tolerance * std::max(scale, 1e-30); ++i)
        worst = std::max(worst, std::fabs(psig.distances[i] - sig.distances[i]));
      if (worst <= o.shape_tolerance * std::max(scale, 1e-30)) {
        proto = candidate;
        break;
      }
    }
    Leaf leaf;
    if (proto >= 0) {
      const Leaf& first = parts.leaves[parts.prototypes[size_t(proto)]];
      leaf.area = first.area;
      leaf.size = first.size;
      leaf.prototype = uint32_t(proto);
    } else {
      const Bounds b = bounds(m, tris);
      if (!parts.leaves_from_names &&
          !(tris.size() <= o.leaf_max_triangles && b.diagonal() <= o.leaf_max_size * diag && is_flat(m, tris, o.leaf_min_planarity))) {
        parts.wood_triangles.insert(parts.wood_triangles.end(), tris.begin(), tris.end());
        continue;
      }
      leaf.area = 0;
      for (uint32_t t : tris) leaf.area += triangle_area(m, t);
      leaf.size = b.diagonal();
      leaf.prototype = uint32_t(parts.prototypes.size());
      parts.prototypes.push_back(uint32_t(parts.leaves.size()));
      bucket.emplace_back(leaf.prototype, std::move(sig));
    }
    // The area centroid, per instance.
    double c[3] = {0, 0, 0}, total = 0;
    for (uint32_t t : tris) {
      const double a = triangle_area(m, t);
      total += a;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) c[k] += a * m.positions[3 * m.triangles[3 * size_t(t) + i] + k] / 3.0;
    }
    if (total > 0) leaf.center = {c[0] / total, c[1] / total, c[2] / total};
    else leaf.center = bounds(m, tris).center();
    leaf.triangles = std::move(tris);
    parts.leaves.push_back(std::move(leaf));
  }
  std::sort(parts.wood_triangles.begin(), parts.wood_triangles.end());
  return parts;
}

}  // namespace formwerk::lod
