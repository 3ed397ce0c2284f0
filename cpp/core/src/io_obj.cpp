// Wavefront OBJ reader and writer. Objects (`o`) and groups (`g`) become elements; polygons are
// triangulated as fans; each distinct (position, uv, normal) index triple becomes one vertex.
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "formwerk/core/io.h"
#include "text_scanner.h"

namespace formwerk {

namespace {
struct TripleHash {
  size_t operator()(const std::tuple<int64_t, int64_t, int64_t>& t) const {
    auto [a, b, c] = t;
    return size_t(a * 73856093LL ^ b * 19349663LL ^ c * 83492791LL);
  }
};
}  // namespace

Mesh read_obj(const uint8_t* data, size_t size, const std::string& filename) {
  detail::TextScanner s(data, size, filename);
  std::vector<float> pos, tex, nor;
  Mesh mesh;
  std::unordered_map<std::tuple<int64_t, int64_t, int64_t>, uint32_t, TripleHash> vertex_of;
  std::map<std::string, uint32_t> element_of_name, material_of_name;
  int64_t current_element = -1;
  int64_t current_material = -1;
  std::string pending_name = detail::file_stem(filename);
  bool any_uv_face = false, any_normal_face = false;
  bool named_any = false;  // any `o` or `g` statement: otherwise elements are connected components

  auto element_id = [&]() -> uint32_t {
    if (current_element < 0) {
      auto it = element_of_name.find(pending_name);
      if (it == element_of_name.end()) {
        it = element_of_name.emplace(pending_name, uint32_t(mesh.element_names.size())).first;
        mesh.element_names.push_back(pending_name);
      }
      current_element = it->second;
    }
    return uint32_t(current_element);
  };
  auto resolve = [&](long long idx, size_t count, const char* what) -> int64_t {
    long long r = idx > 0 ? idx - 1 : (idx < 0 ? (long long)count + idx : -1);
    if (idx == 0 || r < 0 || r >= (long long)count)
      s.fail(std::string(what) + " index " + std::to_string(idx) + " is out of range (" +
             std::to_string(count) + " defined so far)");
    return r;
  };

  std::vector<uint32_t> poly;
  while (!s.at_end()) {
    s.skip_blanks();
    std::string kw = s.token();
    if (kw.empty() || kw[0] == '#') {
      s.next_line();
      continue;
    }
    if (kw == "v") {
      for (int k = 0; k < 3; ++k) pos.push_back(float(s.number("a vertex coordinate")));
      // Optional vertex colours (x y z r g b) are ignored.
    } else if (kw == "vt") {
      tex.push_back(float(s.number("a texture coordinate")));
      tex.push_back(s.at_line_end() ? 0.f : float(s.number("a texture coordinate")));
    } else if (kw == "vn") {
      for (int k = 0; k < 3; ++k) nor.push_back(float(s.number("a normal component")));
    } else if (kw == "f") {
      poly.clear();
      while (!s.at_line_end()) {
        std::string t = s.token();
        long long iv = 0, it = 0, in = 0;
        const char* c = t.c_str();
        char* e = nullptr;
        iv = std::strtoll(c, &e, 10);
        if (e == c) s.fail("malformed face vertex '" + t + "'");
        if (*e == '/') {
          c = e + 1;
          if (*c != '/') {
            it = std::strtoll(c, &e, 10);
            if (e == c) s.fail("malformed face vertex '" + t + "'");
          } else {
            e = const_cast<char*>(c);
          }
          if (*e == '/') {
            c = e + 1;
            in = std::strtoll(c, &e, 10);
            if (e == c) s.fail("malformed face vertex '" + t + "'");
          }
        }
        if (*e != '\0') s.fail("malformed face vertex '" + t + "'");
        int64_t rv = resolve(iv, pos.size() / 3, "vertex");
        int64_t rt = it ? resolve(it, tex.size() / 2, "texture coordinate") : -1;
        int64_t rn = in ? resolve(in, nor.size() / 3, "normal") : -1;
        any_uv_face |= rt >= 0;
        any_normal_face |= rn >= 0;
        auto key = std::make_tuple(rv, rt, rn);
        auto found = vertex_of.find(key);
        uint32_t vi;
        if (found == vertex_of.end()) {
          vi = uint32_t(mesh.positions.size() / 3);
          vertex_of.emplace(key, vi);
          for (int k = 0; k < 3; ++k) mesh.positions.push_back(pos[3 * rv + k]);
          // Attributes are filled later once we know whether any face uses them.
          mesh.uvs.push_back(rt >= 0 ? tex[2 * rt] : 0.f);
          mesh.uvs.push_back(rt >= 0 ? 1.f - tex[2 * rt + 1] : 0.f);  // OBJ v is bottom-up
          for (int k = 0; k < 3; ++k) mesh.normals.push_back(rn >= 0 ? nor[3 * rn + k] : 0.f);
        } else {
          vi = found->second;
        }
        poly.push_back(vi);
      }
      if (poly.size() < 3) s.fail("a face needs at least 3 vertices");
      uint32_t el = element_id();
      for (size_t i = 1; i + 1 < poly.size(); ++i) {
        mesh.triangles.insert(mesh.triangles.end(), {poly[0], poly[i], poly[i + 1]});
        mesh.element_ids.push_back(el);
        mesh.material_ids.push_back(current_material < 0 ? 0u : uint32_t(current_material));
      }
    } else if (kw == "o" || kw == "g") {
      std::string name = s.rest_of_line();
      pending_name = name.empty() ? detail::file_stem(filename) : name;
      named_any = true;
      current_element = -1;
    } else if (kw == "usemtl") {
      std::string name = s.rest_of_line();
      auto it = material_of_name.find(name);
      if (it == material_of_name.end()) {
        if (mesh.materials.empty() && current_material < 0 && !mesh.triangles.empty()) {
          mesh.materials.push_back(Material{"default"});  // faces before the first usemtl
          material_of_name.emplace("default", 0);
        }
        it = material_of_name.emplace(name, uint32_t(mesh.materials.size())).first;
        Material m;
        m.name = name;
        mesh.materials.push_back(m);
      }
      current_material = it->second;
    } else if (kw == "l" || kw == "p" || kw == "s" || kw == "mtllib" || kw == "vp" || kw == "usemap" ||
               kw == "cstype" || kw == "curv" || kw == "surf" || kw == "parm" || kw == "end" || kw == "deg") {
      // Lines, points, smoothing groups, material libraries and free-form data carry no triangles.
    } else {
      s.fail("unknown OBJ statement '" + kw + "'");
    }
    s.next_line();
  }
  if (mesh.triangles.empty()) throw Error(filename + ": the OBJ file contains no faces");
  if (!named_any) {
    mesh.element_ids.clear();
    mesh.element_names.clear();
  }
  if (!any_uv_face) mesh.uvs.clear();
  if (!any_normal_face) mesh.normals.clear();
  if (mesh.materials.empty()) mesh.material_ids.clear();
  if (!mesh.normals.empty()) {
    // Faces without normals in a file that has some: fill from geometry.
    std::vector<float> computed = compute_vertex_normals(mesh);
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
      float* n = &mesh.normals[3 * v];
      if (n[0] == 0 && n[1] == 0 && n[2] == 0) std::memcpy(n, &computed[3 * v], 3 * sizeof(float));
    }
  }
  check_consistent(mesh);
  if (!named_any) detail::default_elements(mesh, filename);
  return mesh;
}

std::vector<uint8_t> write_obj(const Mesh& mesh) {
  std::ostringstream out;
  out.precision(9);
  out << "# Formwerk OBJ export\n";
  const size_t nv = mesh.vertex_count();
  for (size_t v = 0; v < nv; ++v)
    out << "v " << mesh.positions[3 * v] << ' ' << mesh.positions[3 * v + 1] << ' ' << mesh.positions[3 * v + 2] << '\n';
  const bool uv = !mesh.uvs.empty(), nr = !mesh.normals.empty();
  if (uv)
    for (size_t v = 0; v < nv; ++v) out << "vt " << mesh.uvs[2 * v] << ' ' << 1.f - mesh.uvs[2 * v + 1] << '\n';
  if (nr)
    for (size_t v = 0; v < nv; ++v)
      out << "vn " << mesh.normals[3 * v] << ' ' << mesh.normals[3 * v + 1] << ' ' << mesh.normals[3 * v + 2] << '\n';
  // Group triangles by element so each element is one `o` block, in element order.
  const size_t ne = std::max<size_t>(1, mesh.element_names.size());
  std::vector<std::vector<uint32_t>> by_element(ne);
  for (size_t t = 0; t < mesh.triangle_count(); ++t) by_element[mesh.element_of(t)].push_back(uint32_t(t));
  for (size_t e = 0; e < ne; ++e) {
    if (by_element[e].empty()) continue;
    std::string name = e < mesh.element_names.size() ? mesh.element_names[e] : "mesh";
    out << "o " << (name.empty() ? "element_" + std::to_string(e) : name) << '\n';
    int64_t last_material = -1;
    for (uint32_t t : by_element[e]) {
      if (!mesh.material_ids.empty() && int64_t(mesh.material_ids[t]) != last_material) {
        last_material = mesh.material_ids[t];
        out << "usemtl " << mesh.materials[last_material].name << '\n';
      }
      out << 'f';
      for (int i = 0; i < 3; ++i) {
        uint32_t v = mesh.triangles[3 * t + i] + 1;
        out << ' ' << v;
        if (uv || nr) out << '/';
        if (uv) out << v;
        if (nr) out << '/' << v;
      }
      out << '\n';
    }
  }
  std::string s = out.str();
  return std::vector<uint8_t>(s.begin(), s.end());
}

}  // namespace formwerk
