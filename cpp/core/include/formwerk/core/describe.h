// Machine-readable summaries shared by the CLI (`formwerk info`, `tetra`) and the wasm bindings,
// so both report exactly the same fields.
#pragma once
#include <string>

#include "formwerk/core/io.h"
#include "formwerk/core/mesh.h"
#include "formwerk/core/tetrahedralize.h"

namespace formwerk {

// JSON object: vertices, triangles, elements [{id, name, path, triangles, materials}] (path: where
// the element is in the file, from `source`; materials: the names of the materials its triangles
// use), materials, textures, has_normals, has_uvs, closed, manifold, oriented, boundary_edges,
// boundary_loops, non_manifold_edges, non_manifold_vertices, degenerate_triangles,
// bounds {min, max, diagonal}, and with `source` its warnings.
std::string mesh_info_json(const Mesh& mesh, int indent = 2, const ReadReport* source = nullptr);

// JSON array: [{name, base_color [r,g,b,a], texture (index or -1), alpha_mask, alpha_cutoff,
// double_sided}], one entry per material.
std::string materials_json(const Mesh& mesh, int indent = -1);

// JSON object: points, tets, boundary_faces, min/max dihedral angle (degrees), volume.
std::string tet_stats_json(const TetMesh& tets, int indent = 2);

}  // namespace formwerk
