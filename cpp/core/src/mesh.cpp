#include "formwerk/core/mesh.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "formwerk/core/error.h"

namespace formwerk {

size_t Mesh::element_count() const {
  if (!element_names.empty()) return element_names.size();
  return triangles.empty() ? 0 : 1;
}

double Bounds::diagonal() const {
  if (empty) return 0;
  auto e = extent();
  return std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
}

Bounds bounds(const Mesh& mesh) {
  Bounds b;
  auto add = [&](size_t v) {
    for (int k = 0; k < 3; ++k) {
      double x = mesh.positions[3 * v + k];
      if (b.empty) {
        b.min[k] = b.max[k] = x;
      } else {
        b.min[k] = std::min(b.min[k], x);
        b.max[k] = std::max(b.max[k], x);
      }
    }
    b.empty = false;
  };
  if (mesh.triangles.empty()) {
    for (size_t v = 0; v < mesh.vertex_count(); ++v) add(v);
  } else {
    for (uint32_t v : mesh.triangles) add(v);
  }
  return b;
}

Bounds bounds(const Mesh& mesh, const std::vector<uint32_t>& triangles) {
  Bounds b;
  for (uint32_t t : triangles)
    for (int i = 0; i < 3; ++i) {
      const uint32_t v = mesh.triangles[3 * size_t(t) + i];
      for (int k = 0; k < 3; ++k) {
        const double x = mesh.positions[3 * v + k];
        b.min[k] = b.empty ? x : std::min(b.min[k], x);
        b.max[k] = b.empty ? x : std::max(b.max[k], x);
      }
      b.empty = false;
    }
  return b;
}

void check_consistent(const Mesh& mesh) {
  if (mesh.positions.size() % 3 != 0) throw Error("mesh positions are not a multiple of 3 floats");
  if (mesh.triangles.size() % 3 != 0) throw Error("mesh triangle indices are not a multiple of 3");
  const size_t nv = mesh.vertex_count();
  const size_t nt = mesh.triangle_count();
  if (!mesh.normals.empty() && mesh.normals.size() != 3 * nv) throw Error("mesh has a wrong number of normals");
  if (!mesh.uvs.empty() && mesh.uvs.size() != 2 * nv) throw Error("mesh has a wrong number of texture coordinates");
  for (size_t i = 0; i < mesh.positions.size(); ++i)
    if (!std::isfinite(mesh.positions[i]))
      throw Error("vertex " + std::to_string(i / 3 + 1) + " has a coordinate that is not a finite number (" +
                  (std::isnan(mesh.positions[i]) ? "NaN" : "infinite or beyond float range") + ")");
  for (uint32_t i : mesh.triangles)
    if (i >= nv) throw Error("mesh has a triangle index out of range (" + std::to_string(i) + " >= " +
                             std::to_string(nv) + " vertices)");
  if (!mesh.element_ids.empty()) {
    if (mesh.element_ids.size() != nt) throw Error("mesh has a wrong number of element ids");
    for (uint32_t e : mesh.element_ids)
      if (e >= mesh.element_names.size()) throw Error("mesh has an element id without a name");
  }
  if (!mesh.material_ids.empty()) {
    if (mesh.material_ids.size() != nt) throw Error("mesh has a wrong number of material ids");
    for (uint32_t m : mesh.material_ids)
      if (m >= mesh.materials.size()) throw Error("mesh has a material id out of range");
  }
  for (const Material& m : mesh.materials)
    if (m.base_color_texture >= int(mesh.textures.size())) throw Error("material refers to a missing texture");
  for (const Texture& t : mesh.textures)
    if (t.width <= 0 || t.height <= 0 || t.rgba.size() != size_t(t.width) * size_t(t.height) * 4)
      throw Error("texture '" + t.name + "' has inconsistent size");
}

void append(Mesh& mesh, const Mesh& other) {
  const size_t nv = mesh.vertex_count(), ov = other.vertex_count();
  const size_t nt = mesh.triangle_count(), ot = other.triangle_count();
  auto merge_attr = [&](std::vector<float>& dst, const std::vector<float>& src, size_t stride) {
    if (dst.empty() && src.empty()) return;
    dst.resize(nv * stride, 0.f);
    if (src.empty()) dst.resize((nv + ov) * stride, 0.f);
    else dst.insert(dst.end(), src.begin(), src.end());
  };
  merge_attr(mesh.normals, other.normals, 3);
  merge_attr(mesh.uvs, other.uvs, 2);
  mesh.positions.insert(mesh.positions.end(), other.positions.begin(), other.positions.end());
  for (uint32_t i : other.triangles) mesh.triangles.push_back(uint32_t(i + nv));

  // Elements: existing mesh keeps its ids; other's elements follow.
  if (mesh.element_names.empty() && nt > 0) mesh.element_names.push_back("element_0");
  if (mesh.element_ids.empty()) mesh.element_ids.assign(nt, 0);
  const uint32_t base = uint32_t(mesh.element_names.size());
  if (other.element_names.empty()) {
    if (ot > 0) mesh.element_names.push_back("element_" + std::to_string(base));
    for (size_t t = 0; t < ot; ++t) mesh.element_ids.push_back(base);
  } else {
    mesh.element_names.insert(mesh.element_names.end(), other.element_names.begin(), other.element_names.end());
    for (size_t t = 0; t < ot; ++t) mesh.element_ids.push_back(base + other.element_of(t));
  }

  // Materials and textures likewise.
  if (!mesh.material_ids.empty() || !other.material_ids.empty() || !other.materials.empty()) {
    if (mesh.materials.empty()) mesh.materials.push_back(Material{"default"});
    if (mesh.material_ids.empty()) mesh.material_ids.assign(nt, 0);
    const uint32_t mbase = uint32_t(mesh.materials.size());
    const int tbase = int(mesh.textures.size());
    mesh.textures.insert(mesh.textures.end(), other.textures.begin(), other.textures.end());
    if (other.materials.empty()) {
      mesh.materials.push_back(Material{"default"});
    } else {
      for (Material m : other.materials) {
        if (m.base_color_texture >= 0) m.base_color_texture += tbase;
        mesh.materials.push_back(m);
      }
    }
    for (size_t t = 0; t < ot; ++t) mesh.material_ids.push_back(mbase + other.material_of(t));
  }
}

Vec3 triangle_normal(const Mesh& mesh, uint32_t a, uint32_t b, uint32_t c) {
  const auto at = [&](uint32_t v) {
    const float* p = &mesh.positions[3 * size_t(v)];
    return Vec3{p[0], p[1], p[2]};
  };
  const Vec3 pa = at(a);
  return cross(sub(at(b), pa), sub(at(c), pa));
}

Vec3 triangle_normal(const Mesh& mesh, size_t t) {
  return triangle_normal(mesh, mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]);
}

double triangle_area(const Mesh& m, size_t t) { return 0.5 * norm(triangle_normal(m, t)); }

std::vector<float> compute_vertex_normals(const Mesh& mesh) {
  std::vector<double> acc(mesh.positions.size(), 0.0);
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const uint32_t* f = &mesh.triangles[3 * t];
    const Vec3 n = triangle_normal(mesh, t);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) acc[3 * f[i] + k] += n[size_t(k)];  // |n| = 2 * area: area weighting
  }
  std::vector<float> out(acc.size(), 0.f);
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    double len = std::sqrt(acc[3 * v] * acc[3 * v] + acc[3 * v + 1] * acc[3 * v + 1] + acc[3 * v + 2] * acc[3 * v + 2]);
    if (len > 0)
      for (int k = 0; k < 3; ++k) out[3 * v + k] = float(acc[3 * v + k] / len);
    else
      out[3 * v + 1] = 1.f;
  }
  return out;
}

namespace {
// Index of vertex v of `mesh` in `out`, copying it (with its attributes) on first use.
uint32_t copied_vertex(Mesh& out, const Mesh& mesh, uint32_t v, std::vector<int64_t>& remap) {
  if (remap[v] < 0) {
    remap[v] = int64_t(out.vertex_count());
    for (int k = 0; k < 3; ++k) out.positions.push_back(mesh.positions[3 * v + k]);
    if (!mesh.normals.empty())
      for (int k = 0; k < 3; ++k) out.normals.push_back(mesh.normals[3 * v + k]);
    if (!mesh.uvs.empty())
      for (int k = 0; k < 2; ++k) out.uvs.push_back(mesh.uvs[2 * v + k]);
  }
  return uint32_t(remap[v]);
}
}  // namespace

Mesh extract_element(const Mesh& mesh, uint32_t element_id) {
  Mesh out;
  std::vector<int64_t> remap(mesh.vertex_count(), -1);
  if (element_id < mesh.element_names.size()) out.element_names.push_back(mesh.element_names[element_id]);
  out.materials = mesh.materials;
  out.textures = mesh.textures;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (mesh.element_of(t) != element_id) continue;
    for (int i = 0; i < 3; ++i) {
      uint32_t v = mesh.triangles[3 * t + i];
      out.triangles.push_back(copied_vertex(out, mesh, v, remap));
    }
    if (!mesh.material_ids.empty()) out.material_ids.push_back(mesh.material_ids[t]);
  }
  if (!out.element_names.empty()) out.element_ids.assign(out.triangle_count(), 0);
  return out;
}

Mesh with_triangles(const Mesh& mesh, const std::vector<uint32_t>& tris) {
  if (tris.size() % 3) throw Error("an index buffer needs 3 indices per triangle");
  const size_t nv = mesh.vertex_count();
  for (uint32_t v : tris)
    if (v >= nv) throw Error("index " + std::to_string(v) + " is out of range (" + std::to_string(nv) + " vertices)");
  // Original triangle at each vertex (the first one that uses it).
  std::vector<int64_t> at(nv, -1);
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int i = 0; i < 3; ++i)
      if (at[mesh.triangles[3 * t + i]] < 0) at[mesh.triangles[3 * t + i]] = int64_t(t);
  Mesh out;
  out.element_names = mesh.element_names;
  out.materials = mesh.materials;
  out.textures = mesh.textures;
  std::vector<int64_t> remap(nv, -1);
  for (size_t t = 0; 3 * t < tris.size(); ++t) {
    for (int i = 0; i < 3; ++i) {
      const uint32_t v = tris[3 * t + i];
      out.triangles.push_back(copied_vertex(out, mesh, v, remap));
    }
    const int64_t src = at[tris[3 * t]];
    if (!mesh.element_ids.empty()) out.element_ids.push_back(src >= 0 ? mesh.element_ids[size_t(src)] : 0);
    if (!mesh.material_ids.empty()) out.material_ids.push_back(src >= 0 ? mesh.material_ids[size_t(src)] : 0);
  }
  return out;
}

}  // namespace formwerk
