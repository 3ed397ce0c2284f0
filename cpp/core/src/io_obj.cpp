// Wavefront OBJ reader and writer. Elements are the objects (`o`), else the groups (`g`); polygons
// are triangulated as fans; each distinct (position, uv, normal) index triple becomes one vertex.
// Materials take Kd, d/Tr and map_Kd from the `mtllib` libraries the file names.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include <stb_image.h>

#include "formwerk/core/io.h"
#include "references.h"
#include "text_scanner.h"

namespace formwerk {

namespace {
struct TripleHash {
  size_t operator()(const std::tuple<int64_t, int64_t, int64_t>& t) const {
    auto [a, b, c] = t;
    return size_t(a * 73856093LL ^ b * 19349663LL ^ c * 83492791LL);
  }
};
// The colour, opacity and texture of the named materials from the file's MTL libraries (Kd, d or
// Tr, map_Kd), resolved like every reference (ReadOptions). A library or texture that cannot be
// read leaves the material as it was, with a warning; a malformed line in a library is an Error.
void apply_material_libraries(Mesh& mesh, const std::vector<std::string>& libraries, const ReadOptions& options,
                              const std::string& filename, std::vector<std::string>& warnings) {
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < mesh.materials.size(); ++i) index[mesh.materials[i].name] = i;
  std::map<std::string, int> texture_of_file;
  std::set<std::string> defined;
  for (const std::string& lib : libraries) {
    std::vector<uint8_t> bytes;
    std::string why;
    if (!detail::read_reference(options, lib, &bytes, &why)) {
      warnings.push_back("material library " + why + ": materials keep their names only");
      continue;
    }
    detail::TextScanner m(bytes.data(), bytes.size(), filename + " (" + lib + ")");
    Material* current = nullptr;
    while (!m.at_end()) {
      m.skip_blanks();
      const std::string kw = m.token();
      if (kw == "newmtl") {
        const std::string name = m.rest_of_line();
        auto it = index.find(name);
        current = it == index.end() ? nullptr : &mesh.materials[it->second];
        if (current) defined.insert(name);
      } else if (current && kw == "Kd") {
        for (int k = 0; k < 3; ++k) current->base_color[k] = float(std::clamp(m.number("a colour component"), 0.0, 1.0));
      } else if (current && (kw == "d" || kw == "Tr")) {
        const char* before = m.pos();
        if (m.token() != "-halo") m.set_pos(before);  // "d -halo F": the factor follows
        const double v = std::clamp(m.number("an opacity"), 0.0, 1.0);
        current->base_color[3] = float(kw == "d" ? v : 1.0 - v);
      } else if (current && kw == "map_Kd") {
        // Options (-s u v w, -o ..., -bm f, -clamp on) come before the file name, the last token.
        std::string file, t;
        while (!(t = m.token()).empty()) file = t;
        if (file.empty()) m.fail("map_Kd names no file");
        auto cached = texture_of_file.find(file);
        if (cached != texture_of_file.end()) {
          current->base_color_texture = cached->second;
        } else {
          std::vector<uint8_t> image;
          int w = 0, h = 0, comp = 0;
          int id = -1;
          if (!detail::read_reference(options, file, &image, &why)) {
            warnings.push_back("texture " + why + ": material '" + current->name + "' keeps its colour only");
          } else if (image.size() > size_t(INT32_MAX) ||
                     !stbi_info_from_memory(image.data(), int(image.size()), &w, &h, &comp)) {
            warnings.push_back("texture '" + file + "' is not an image stb_image decodes: it is dropped");
          } else if (size_t(w) * size_t(h) > kMaxImagePixels) {
            throw Error(filename + ": texture '" + file + "' claims " + std::to_string(w) + " x " + std::to_string(h) +
                        " pixels, more than the limit of " + std::to_string(kMaxImagePixels / 1000000) + " megapixels");
          } else if (unsigned char* px = stbi_load_from_memory(image.data(), int(image.size()), &w, &h, &comp, 4)) {
            Texture tex;
            tex.name = file;
            tex.width = w;
            tex.height = h;
            tex.rgba.assign(px, px + size_t(w) * size_t(h) * 4);
            stbi_image_free(px);
            id = int(mesh.textures.size());
            mesh.textures.push_back(std::move(tex));
          } else {
            warnings.push_back("texture '" + file + "' could not be decoded: it is dropped");
          }
          texture_of_file[file] = id;
          current->base_color_texture = id;
        }
      }
      m.next_line();
    }
  }
  for (const Material& mat : mesh.materials)
    if (!libraries.empty() && mat.name != "default" && !defined.count(mat.name))
      warnings.push_back("material '" + mat.name + "' is not defined in the material libraries");
}

}  // namespace

Mesh read_obj(const uint8_t* data, size_t size, const std::string& filename, const ReadOptions& options,
              ReadReport* report) {
  detail::TextScanner s(data, size, filename);
  std::vector<float> pos, tex, nor;
  Mesh mesh;
  std::unordered_map<std::tuple<int64_t, int64_t, int64_t>, uint32_t, TripleHash> vertex_of;
  std::map<std::string, uint32_t> material_of_name;
  int64_t current_material = -1;
  std::vector<std::string> libraries;  // mtllib files, in order
  bool any_uv_face = false, any_normal_face = false;
  // Objects (`o`) and groups (`g`) seen, and each triangle's: elements are the objects, else the
  // groups, else connected components (ElementMode::node).
  std::vector<std::string> object_names, group_names;
  std::map<std::string, uint32_t> object_of_name, group_of_name;
  int64_t current_object = -1, current_group = -1;
  std::vector<int64_t> triangle_object, triangle_group;
  auto named = [&](std::vector<std::string>& names, std::map<std::string, uint32_t>& index, const std::string& name) {
    auto it = index.emplace(name, uint32_t(names.size())).first;
    if (it->second == names.size()) names.push_back(name);
    return int64_t(it->second);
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
      for (size_t i = 1; i + 1 < poly.size(); ++i) {
        mesh.triangles.insert(mesh.triangles.end(), {poly[0], poly[i], poly[i + 1]});
        triangle_object.push_back(current_object);
        triangle_group.push_back(current_group);
        mesh.material_ids.push_back(current_material < 0 ? 0u : uint32_t(current_material));
      }
    } else if (kw == "o" || kw == "g") {
      std::string name = s.rest_of_line();
      if (name.empty()) name = detail::file_stem(filename);
      if (kw == "o") current_object = named(object_names, object_of_name, name), current_group = -1;
      else current_group = named(group_names, group_of_name, name);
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
    } else if (kw == "mtllib") {
      // Several libraries may follow on one line; names with spaces are rare and ambiguous.
      while (!s.at_line_end()) libraries.push_back(s.token());
    } else if (kw == "l" || kw == "p" || kw == "s" || kw == "vp" || kw == "usemap" ||
               kw == "cstype" || kw == "curv" || kw == "surf" || kw == "parm" || kw == "end" || kw == "deg") {
      // Lines, points, smoothing groups, material libraries and free-form data carry no triangles.
    } else {
      s.fail("unknown OBJ statement '" + kw + "'");
    }
    s.next_line();
  }
  if (mesh.triangles.empty()) throw Error(filename + ": the OBJ file contains no faces");
  // Elements: objects if the file has any (faces before the first `o` form one named after the
  // file), else groups; in primitive mode each also split by material.
  const bool by_object = !object_names.empty();
  const bool named_any = by_object || !group_names.empty();
  std::vector<std::string> paths;
  if (named_any) {
    const std::vector<int64_t>& of = by_object ? triangle_object : triangle_group;
    const std::vector<std::string>& names = by_object ? object_names : group_names;
    const bool split = options.elements == ElementMode::primitive && mesh.materials.size() > 1;
    std::map<std::pair<int64_t, int64_t>, uint32_t> element_of;
    mesh.element_ids.clear();
    for (size_t t = 0; t < of.size(); ++t) {
      const int64_t mat = split ? int64_t(mesh.material_ids[t]) : -1;
      // Faces before the first object: their group's element, else one named after the file.
      const bool in_group = of[t] < 0 && triangle_group[t] >= 0;
      const int64_t key = of[t] >= 0 ? of[t] : in_group ? -2 - triangle_group[t] : -1;
      auto [it, inserted] = element_of.emplace(std::make_pair(key, mat), uint32_t(mesh.element_names.size()));
      if (inserted) {
        const std::string name = of[t] >= 0 ? names[size_t(of[t])]
                                 : in_group ? group_names[size_t(triangle_group[t])]
                                            : detail::file_stem(filename);
        mesh.element_names.push_back(mat < 0 ? name : name + "/" + mesh.materials[size_t(mat)].name);
        paths.push_back(of[t] >= 0 ? (by_object ? "o " : "g ") + name : in_group ? "g " + name : "");
      }
      mesh.element_ids.push_back(it->second);
    }
  }
  if (!any_uv_face) mesh.uvs.clear();
  if (!any_normal_face) mesh.normals.clear();
  if (mesh.materials.empty()) mesh.material_ids.clear();
  std::vector<std::string> warnings;
  if (!mesh.materials.empty()) apply_material_libraries(mesh, libraries, options, filename, warnings);
  if (report) report->warnings = std::move(warnings);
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
  if (report) report->element_paths = std::move(paths);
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
  // A string stream that cannot grow stops writing instead of throwing: without this check a model
  // near the memory limit would come out cut short.
  if (!out) throw Error("OBJ export failed: out of memory after " + std::to_string(out.tellp()) + " bytes (the model is too large)");
  std::string s = out.str();
  return std::vector<uint8_t>(s.begin(), s.end());
}

}  // namespace formwerk
