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
  std::vector<std::vector<uint32_t>> leaf_parts;
  if (parts.leaves_from_names) {
    leaf_parts = connected_components(m, leaf_candidates);
    parts.wood_triangles = all;
  } else {
    for (auto& c : connected_components(m, all)) {
      const Bounds b = bounds(m, c);
      if (c.size() <= o.leaf_max_triangles && b.diagonal() <= o.leaf_max_size * diag && is_flat(m, c, o.leaf_min_planarity))
        leaf_parts.push_back(std::move(c));
      else parts.wood_triangles.insert(parts.wood_triangles.end(), c.begin(), c.end());
    }
    std::sort(parts.wood_triangles.begin(), parts.wood_triangles.end());
  }

  // Leaves, their centroids and shape prototypes.
  std::map<std::pair<size_t, size_t>, std::vector<std::pair<uint32_t, Signature>>> buckets;
  for (auto& tris : leaf_parts) {
    Leaf leaf;
    double cx = 0, cy = 0, cz = 0;
    const Bounds b = bounds(m, tris);
    for (uint32_t t : tris) {
      const float* p[3];
      for (int i = 0; i < 3; ++i) p[i] = &m.positions[3 * m.triangles[3 * t + i]];
      double u[3], v[3];
      for (int k = 0; k < 3; ++k) {
        u[k] = p[1][k] - p[0][k];
        v[k] = p[2][k] - p[0][k];
      }
      double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      double a = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      leaf.area += a;
      cx += a * (p[0][0] + p[1][0] + p[2][0]) / 3;
      cy += a * (p[0][1] + p[1][1] + p[2][1]) / 3;
      cz += a * (p[0][2] + p[1][2] + p[2][2]) / 3;
    }
    if (leaf.area > 0) leaf.center = {cx / leaf.area, cy / leaf.area, cz / leaf.area};
    else leaf.center = b.center();
    leaf.size = b.diagonal();
    Signature sig = signature_of(m, tris, weld);
    auto& bucket = buckets[{sig.triangles, sig.vertices}];
    bool found = false;
    for (const auto& [proto, psig] : bucket) {
      if (psig.distances.size() != sig.distances.size()) continue;
      double worst = 0;
      for (size_t i = 0; i < sig.distances.size(); ++i) worst = std::max(worst, std::fabs(psig.distances[i] - sig.distances[i]));
      if (worst <= o.shape_tolerance * std::max(leaf.size, 1e-30)) {
        leaf.prototype = proto;
        found = true;
        break;
      }
    }
    if (!found) {
      leaf.prototype = uint32_t(parts.prototypes.size());
      parts.prototypes.push_back(uint32_t(parts.leaves.size()));
      bucket.emplace_back(leaf.prototype, std::move(sig));
    }
    leaf.triangles = std::move(tris);
    parts.leaves.push_back(std::move(leaf));
  }
  return parts;
}

}  // namespace formwerk::lod
