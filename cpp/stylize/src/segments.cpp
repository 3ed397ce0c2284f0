// Segments and their solids (thesis Sec. 4.3). Open segments are wrapped with CGAL's Alpha_wrap_3
// (Portaneri et al., "Alpha Wrapping with an Offset", SIGGRAPH 2022).
#include "formwerk/stylize/segments.h"

#include <CGAL/mesh_segmentation.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <map>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/repair.h"
#include "alpha_wrap.h"
#include "surface_mesh.h"

namespace formwerk::stylize {

namespace {

using K = Kernel;


// An open but otherwise manifold, oriented surface with its holes filled (CGAL's hole
// triangulation, refined to the surrounding density), when that gives a closed surface without
// self-intersections that encloses more than a thousandth of its box: a part cut from a closed
// mesh (an SDF segment), a shell missing a face. Empty otherwise.
Mesh fill_holes(const Mesh& part) {
  SurfaceMesh sm;
  try {
    sm = to_surface_mesh(part);
  } catch (const Error&) {
    return {};
  }
  std::vector<SurfaceMesh::Halfedge_index> borders;
  CGAL::Polygon_mesh_processing::extract_boundary_cycles(sm, std::back_inserter(borders));
  if (borders.empty() || borders.size() > 64) return {};
  for (auto h : borders) {
    std::vector<SurfaceMesh::Face_index> faces;
    std::vector<SurfaceMesh::Vertex_index> vertices;
    CGAL::Polygon_mesh_processing::triangulate_and_refine_hole(sm, h, std::back_inserter(faces), std::back_inserter(vertices));
  }
  if (!CGAL::is_closed(sm) || CGAL::Polygon_mesh_processing::does_self_intersect(sm)) return {};
  Mesh out;
  append_surface_mesh(out, sm);
  const auto e = bounds(out).extent();
  if (!(std::fabs(signed_volume(out)) > 1e-3 * e[0] * e[1] * e[2])) return {};
  return out;
}

}  // namespace

double signed_volume(const Mesh& m) {
  double v = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const float* a = &m.positions[3 * size_t(m.triangles[3 * t])];
    const float* b = &m.positions[3 * size_t(m.triangles[3 * t + 1])];
    const float* c = &m.positions[3 * size_t(m.triangles[3 * t + 2])];
    v += double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) - double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
         double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0]);
  }
  return v / 6.0;
}

Segment make_segment(const Mesh& model, const std::vector<uint32_t>& triangles, const std::string& name, const SegmentOptions& o) {
  if (!(o.wrap_alpha > 0 && o.wrap_alpha <= 1) || !(o.wrap_offset > 0 && o.wrap_offset <= 1))
    throw Error("the wrap's alpha and offset must be in (0, 1] of the segment's size");
  Segment s;
  s.name = name;
  for (uint32_t t : triangles) {
    if (t >= model.triangle_count()) throw Error("a segment refers to a triangle outside the model");
    if (triangle_area(model, t) > 0) s.triangles.push_back(t);
  }
  if (s.triangles.empty()) throw Error("the segment '" + name + "' is empty (no triangle with area)");
  std::vector<uint32_t> idx;
  for (uint32_t t : s.triangles)
    for (int k = 0; k < 3; ++k) idx.push_back(model.triangles[3 * size_t(t) + size_t(k)]);
  Mesh part = with_triangles(model, idx);
  part.normals.clear();
  part.uvs.clear();
  part.element_ids.clear();
  part.material_ids.clear();
  part.materials.clear();
  part.textures.clear();
  part.element_names.clear();
  RepairOptions ro;
  ro.keep_attribute_seams = false;
  const RepairReport rep = repair(part, ro);
  const double diag = bounds(part).diagonal();
  if (!(diag > 0)) throw Error("the segment '" + name + "' has no extent");
  if (rep.after.closed && rep.after.oriented && std::fabs(signed_volume(part)) > 1e-12 * diag * diag * diag) {
    if (signed_volume(part) < 0)
      for (size_t t = 0; t < part.triangle_count(); ++t) std::swap(part.triangles[3 * t + 1], part.triangles[3 * t + 2]);
    s.solid = std::move(part);
  } else if (Mesh filled = rep.after.oriented && rep.after.manifold ? fill_holes(part) : Mesh{}; !filled.triangles.empty()) {
    if (signed_volume(filled) < 0)
      for (size_t t = 0; t < filled.triangle_count(); ++t) std::swap(filled.triangles[3 * t + 1], filled.triangles[3 * t + 2]);
    s.solid = std::move(filled);
  } else {
    // A wrap that encloses little more than twice its offset times the input's area is a shell
    // around an open surface (the ball went through a hole): wrap again with twice the ball, up
    // to a third of the diagonal, until it closes over the hole and encloses a volume.
    double area = 0;
    for (size_t t = 0; t < part.triangle_count(); ++t) area += triangle_area(part, t);
    const double offset = o.wrap_offset * diag;
    for (double alpha = o.wrap_alpha * diag;; alpha *= 2) {
      s.solid = alpha_wrap(part, alpha, offset);
      if (std::fabs(signed_volume(s.solid)) > 8 * offset * area || alpha * 2 > diag / 3) break;
    }
    s.wrapped = true;
    if (s.solid.triangles.empty()) throw Error("the segment '" + name + "' could not be wrapped into a closed surface");
    if (signed_volume(s.solid) < 0)
      for (size_t t = 0; t < s.solid.triangle_count(); ++t) std::swap(s.solid.triangles[3 * t + 1], s.solid.triangles[3 * t + 2]);
  }
  s.solid.element_names = {name};
  return s;
}

namespace {

bool leaf_like(std::string name) {
  for (char& ch : name) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  for (const char* w : {"leaf", "leaves", "foliage", "needle", "crown"})
    if (name.find(w) != std::string::npos) return true;
  return false;
}

// The leaves (whole leaves: connected components) clustered into k lobes by k-means on their
// centres (k-means++ seeding from the project's generator, then Lloyd steps).
std::vector<std::vector<uint32_t>> crown_lobes(const Mesh& model, const std::vector<uint32_t>& leaf_triangles, int k, uint64_t seed) {
  const std::vector<std::vector<uint32_t>> leaves = connected_components(model, leaf_triangles);
  if (leaves.size() < size_t(k)) throw Error("the crown has " + std::to_string(leaves.size()) + " leaves, fewer than " + std::to_string(k) + " lobes");
  std::vector<std::array<double, 3>> centre(leaves.size());
  for (size_t i = 0; i < leaves.size(); ++i) {
    const Bounds b = bounds(model, leaves[i]);
    centre[i] = b.center();
  }
  auto d2 = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
  };
  Random rng(seed);
  std::vector<std::array<double, 3>> means{centre[rng.below(centre.size())]};
  std::vector<double> nearest(centre.size(), 1e300);
  while (means.size() < size_t(k)) {
    double total = 0;
    for (size_t i = 0; i < centre.size(); ++i) total += (nearest[i] = std::min(nearest[i], d2(centre[i], means.back())));
    double pick = rng.uniform() * total;
    size_t chosen = 0;
    for (; chosen + 1 < centre.size() && pick > nearest[chosen]; ++chosen) pick -= nearest[chosen];
    means.push_back(centre[chosen]);
  }
  std::vector<size_t> label(centre.size(), 0);
  for (int step = 0; step < 30; ++step) {
    bool moved = false;
    for (size_t i = 0; i < centre.size(); ++i) {
      size_t best = 0;
      for (size_t m = 1; m < means.size(); ++m)
        if (d2(centre[i], means[m]) < d2(centre[i], means[best])) best = m;
      moved |= best != label[i];
      label[i] = best;
    }
    std::vector<std::array<double, 4>> sum(means.size(), {0, 0, 0, 0});
    for (size_t i = 0; i < centre.size(); ++i)
      for (int c = 0; c < 3; ++c) sum[label[i]][size_t(c)] += centre[i][size_t(c)], sum[label[i]][3] += c == 0;
    for (size_t m = 0; m < means.size(); ++m)
      if (sum[m][3] > 0) means[m] = {sum[m][0] / sum[m][3], sum[m][1] / sum[m][3], sum[m][2] / sum[m][3]};
    if (!moved && step > 0) break;
  }
  std::vector<std::vector<uint32_t>> lobes(means.size());
  for (size_t i = 0; i < leaves.size(); ++i) lobes[label[i]].insert(lobes[label[i]].end(), leaves[i].begin(), leaves[i].end());
  lobes.erase(std::remove_if(lobes.begin(), lobes.end(), [](const std::vector<uint32_t>& l) { return l.empty(); }), lobes.end());
  return lobes;
}

// A group of triangles split by CGAL's SDF segmentation; the group itself when it is small or not
// a manifold surface (welded by position).
std::vector<std::vector<uint32_t>> sdf_parts(const Mesh& model, const std::vector<uint32_t>& group, int clusters, double smoothing) {
  if (group.size() < 64) return {group};
  SurfaceMesh sm;
  std::map<std::array<float, 3>, SurfaceMesh::Vertex_index> weld;
  std::vector<uint32_t> face_triangle;
  for (uint32_t t : group) {
    std::array<SurfaceMesh::Vertex_index, 3> v;
    for (int k = 0; k < 3; ++k) {
      const auto p = model.vertex(model.triangles[3 * size_t(t) + size_t(k)]);
      const std::array<float, 3> key{float(p[0]), float(p[1]), float(p[2])};
      auto it = weld.find(key);
      if (it == weld.end()) it = weld.emplace(key, sm.add_vertex(Kernel::Point_3(key[0], key[1], key[2]))).first;
      v[size_t(k)] = it->second;
    }
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    if (sm.add_face(v[0], v[1], v[2]) == SurfaceMesh::null_face()) return {group};  // not a manifold surface
    face_triangle.push_back(t);
  }
  if (sm.number_of_faces() < 64) return {group};
  auto sdf = sm.add_property_map<SurfaceMesh::Face_index, double>("f:sdf", 0).first;
  CGAL::sdf_values(sm, sdf);
  auto ids = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:segment", 0).first;
  const std::size_t n = CGAL::segmentation_from_sdf_values(sm, sdf, ids, std::size_t(clusters), smoothing);
  std::vector<std::vector<uint32_t>> parts(n);
  for (auto f : sm.faces()) parts[ids[f]].push_back(face_triangle[size_t(f)]);
  parts.erase(std::remove_if(parts.begin(), parts.end(), [](const std::vector<uint32_t>& p) { return p.empty(); }), parts.end());
  // Faces the weld made degenerate go with the largest part.
  std::vector<char> placed(model.triangle_count(), 0);
  for (const auto& p : parts)
    for (uint32_t t : p) placed[t] = 1;
  auto largest = std::max_element(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
  for (uint32_t t : group)
    if (!placed[t]) largest->push_back(t);
  return parts;
}

}  // namespace

std::vector<Segment> model_segments(const Mesh& model, const SegmentOptions& o) {
  check_consistent(model);
  if (model.triangles.empty()) throw Error("the model is empty");
  if (o.crown_lobes < 0 || o.crown_lobes > 64) throw Error("crown lobes must be between 0 (off) and 64");
  TriangleGroups g = element_or_component_groups(model, o.connected_components);
  if (g.triangles.empty()) throw Error("the model has no triangle with area");
  std::vector<std::vector<uint32_t>> groups = g.triangles;
  std::vector<std::string> names = g.names;
  if (o.crown_lobes > 0) {
    // The leaves out of their groups, then back as lobes.
    std::vector<uint32_t> leaves;
    std::vector<std::vector<uint32_t>> kept_groups;
    std::vector<std::string> kept_names;
    const bool named = std::any_of(names.begin(), names.end(), leaf_like);
    const double small = 0.05 * bounds(model).diagonal();
    for (size_t i = 0; i < groups.size(); ++i) {
      if (named && leaf_like(names[i])) {
        leaves.insert(leaves.end(), groups[i].begin(), groups[i].end());
        continue;
      }
      if (!named) {
        std::vector<uint32_t> rest;
        for (const auto& c : connected_components(model, groups[i])) {
          std::vector<uint32_t>& into = bounds(model, c).diagonal() < small ? leaves : rest;
          into.insert(into.end(), c.begin(), c.end());
        }
        if (rest.empty()) continue;
        groups[i] = rest;
      }
      kept_groups.push_back(groups[i]);
      kept_names.push_back(names[i]);
    }
    if (leaves.empty()) throw Error("crown lobes need leaves (elements named like leaves, or small separate parts)");
    const auto lobes = crown_lobes(model, leaves, o.crown_lobes, o.seed);
    groups = std::move(kept_groups);
    names = std::move(kept_names);
    for (size_t l = 0; l < lobes.size(); ++l) groups.push_back(lobes[l]), names.push_back("lobe_" + std::to_string(l));
  }
  if (o.sdf_clusters < 0 || o.sdf_clusters > 16) throw Error("SDF clusters must be between 0 (off) and 16");
  if (!(o.sdf_smoothing >= 0 && o.sdf_smoothing <= 1)) throw Error("the SDF segmentation's smoothing must be in [0, 1]");
  if (o.sdf_clusters > 0) {
    std::vector<std::vector<uint32_t>> split;
    std::vector<std::string> split_names;
    for (size_t i = 0; i < groups.size(); ++i) {
      const auto parts = sdf_parts(model, groups[i], o.sdf_clusters, o.sdf_smoothing);
      for (size_t k = 0; k < parts.size(); ++k) {
        split.push_back(parts[k]);
        split_names.push_back(parts.size() == 1 ? names[i] : names[i] + "_part_" + std::to_string(k));
      }
    }
    groups = std::move(split);
    names = std::move(split_names);
  }
  std::vector<Segment> out;
  for (size_t i = 0; i < groups.size(); ++i) {
    out.push_back(make_segment(model, groups[i], names[i], o));
    out.back().id = uint32_t(i);
  }
  return out;
}

}  // namespace formwerk::stylize
