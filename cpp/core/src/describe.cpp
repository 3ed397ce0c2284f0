#include "formwerk/core/describe.h"

#include <set>

#include <nlohmann/json.hpp>

#include "formwerk/core/repair.h"

namespace formwerk {

std::string mesh_info_json(const Mesh& mesh, int indent, const ReadReport* source) {
  const ValidationReport v = validate(mesh);
  nlohmann::ordered_json j;
  j["vertices"] = mesh.vertex_count();
  j["triangles"] = mesh.triangle_count();
  const size_t ne = std::max<size_t>(1, mesh.element_count());
  std::vector<size_t> per_element(ne, 0);
  std::vector<std::set<uint32_t>> materials_of(ne);
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    ++per_element[mesh.element_of(t)];
    if (!mesh.materials.empty()) materials_of[mesh.element_of(t)].insert(mesh.material_of(t));
  }
  nlohmann::ordered_json elements = nlohmann::ordered_json::array();
  for (size_t e = 0; e < mesh.element_count(); ++e) {
    nlohmann::ordered_json el;
    el["id"] = e;
    el["name"] = e < mesh.element_names.size() ? mesh.element_names[e] : "mesh";
    el["path"] = source && e < source->element_paths.size() ? source->element_paths[e] : "";
    el["triangles"] = per_element[e];
    nlohmann::ordered_json used = nlohmann::ordered_json::array();
    std::set<std::string> names;
    for (uint32_t m : materials_of[e])
      if (names.insert(mesh.materials[m].name).second) used.push_back(mesh.materials[m].name);
    el["materials"] = used;
    elements.push_back(el);
  }
  j["elements"] = elements;
  nlohmann::ordered_json mats = nlohmann::ordered_json::array();
  for (const Material& m : mesh.materials) mats.push_back(m.name);
  j["materials"] = mats;
  j["textures"] = mesh.textures.size();
  j["has_normals"] = !mesh.normals.empty();
  j["has_uvs"] = !mesh.uvs.empty();
  j["closed"] = v.closed;
  j["manifold"] = v.manifold;
  j["oriented"] = v.oriented;
  j["boundary_edges"] = v.boundary_edges;
  j["boundary_loops"] = v.boundary_loops;
  j["non_manifold_edges"] = v.non_manifold_edges;
  j["non_manifold_vertices"] = v.non_manifold_vertices;
  j["degenerate_triangles"] = v.degenerate_triangles;
  Bounds b = bounds(mesh);
  j["bounds"] = {{"min", b.min}, {"max", b.max}, {"diagonal", b.diagonal()}};
  if (source) j["warnings"] = source->warnings;
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string materials_json(const Mesh& mesh, int indent) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const Material& m : mesh.materials) {
    nlohmann::ordered_json j;
    j["name"] = m.name;
    j["base_color"] = m.base_color;
    j["texture"] = m.base_color_texture;
    j["alpha_mask"] = m.alpha_mask;
    j["alpha_cutoff"] = m.alpha_cutoff;
    j["double_sided"] = m.double_sided;
    a.push_back(j);
  }
  return a.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string tet_stats_json(const TetMesh& tets, int indent) {
  TetQuality q = tet_quality(tets);
  nlohmann::ordered_json j;
  j["points"] = tets.point_count();
  j["tets"] = tets.tet_count();
  j["boundary_faces"] = tets.boundary_faces.size() / 3;
  j["min_dihedral_deg"] = q.min_dihedral_deg;
  j["max_dihedral_deg"] = q.max_dihedral_deg;
  j["volume"] = q.total_volume;
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace formwerk
