// The one mesh struct: the currency between every Formwerk module, the CLI, the bindings and the web
// app. Plain flat arrays so that it crosses the wasm boundary without conversion.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/vec.h"

namespace formwerk {

// An RGBA8 image, row-major, first row at the top (as in PNG files).
struct Texture {
  std::string name;
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // 4 bytes per pixel, width * height pixels
};

struct Material {
  std::string name;
  std::array<float, 4> base_color{1.f, 1.f, 1.f, 1.f};  // linear RGBA multiplier
  int base_color_texture = -1;  // index into Mesh::textures, -1 = none
  bool alpha_mask = false;      // alpha-tested (glTF alphaMode MASK), e.g. leaf textures
  float alpha_cutoff = 0.5f;    // texels with alpha below this are discarded when alpha_mask is set
  bool double_sided = false;
};

struct Mesh {
  std::vector<float> positions;     // 3 floats per vertex (x, y, z)
  std::vector<float> normals;       // empty, or 3 floats per vertex (unit length)
  std::vector<float> uvs;           // empty, or 2 floats per vertex (u, v; v = 0 at the image top)
  std::vector<uint32_t> triangles;  // 3 vertex indices per triangle, counter-clockwise = front
  std::vector<uint32_t> element_ids;   // empty (one element), or 1 per triangle: index into element_names
  std::vector<std::string> element_names;  // one name per element id
  std::vector<uint32_t> material_ids;  // empty (default material), or 1 per triangle: index into materials
  std::vector<Material> materials;
  std::vector<Texture> textures;

  size_t vertex_count() const { return positions.size() / 3; }
  size_t triangle_count() const { return triangles.size() / 3; }
  // Number of elements: element_names.size(), at least 1 for a non-empty mesh.
  size_t element_count() const;
  uint32_t element_of(size_t triangle) const { return element_ids.empty() ? 0u : element_ids[triangle]; }
  uint32_t material_of(size_t triangle) const { return material_ids.empty() ? 0u : material_ids[triangle]; }
  std::array<float, 3> vertex(size_t i) const { return {positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]}; }
};

struct Bounds {
  std::array<double, 3> min{0, 0, 0};
  std::array<double, 3> max{0, 0, 0};
  bool empty = true;
  double diagonal() const;
  std::array<double, 3> extent() const { return {max[0] - min[0], max[1] - min[1], max[2] - min[2]}; }
  std::array<double, 3> center() const {
    return {(max[0] + min[0]) / 2, (max[1] + min[1]) / 2, (max[2] + min[2]) / 2};
  }
};

// Axis-aligned bounds of the vertices referenced by triangles (all vertices if there are none).
Bounds bounds(const Mesh& mesh);
// Bounds of the given triangles' vertices (empty for no triangles).
Bounds bounds(const Mesh& mesh, const std::vector<uint32_t>& triangles);

// Throws formwerk::Error when array sizes disagree, an index is out of range or a coordinate is not
// finite. Every reader calls it, so all other code may assume a consistent mesh.
void check_consistent(const Mesh& mesh);

// Appends `other` to `mesh`, offsetting indices, and gives `other`'s elements new ids after the
// existing ones. Attributes present in only one of the two are filled with zeros.
void append(Mesh& mesh, const Mesh& other);

// The normal of the triangle (a, b, c) of vertex indices, (b - a) x (c - a) in double precision:
// counter-clockwise, not normalised (its length is twice the area; zero for a degenerate triangle).
Vec3 triangle_normal(const Mesh& mesh, uint32_t a, uint32_t b, uint32_t c);
// The same for triangle t (no range check).
Vec3 triangle_normal(const Mesh& mesh, size_t t);

// Area of triangle t (no range check), in mesh units squared, computed in double precision.
double triangle_area(const Mesh& mesh, size_t t);

// Per-vertex normals as the area-weighted mean of incident face normals (3 floats per vertex).
std::vector<float> compute_vertex_normals(const Mesh& mesh);

// The triangles of one element as their own mesh (vertices compacted, attributes kept).
Mesh extract_element(const Mesh& mesh, uint32_t element_id);

// The mesh with a new index buffer over its vertices, as index-buffer simplifiers return one
// (3 indices per triangle). A new triangle takes the element and material of an original triangle
// at its first vertex; unused vertices are dropped. Throws formwerk::Error for an index out of range
// or a count that is not a multiple of 3.
Mesh with_triangles(const Mesh& mesh, const std::vector<uint32_t>& triangles);

}  // namespace formwerk
