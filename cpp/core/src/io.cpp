#include "formwerk/core/io.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>

#include <sys/stat.h>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/union_find.h"
#include "references.h"
#include "text_scanner.h"

namespace formwerk {

MeshFormat format_from_filename(const std::string& filename) {
  size_t dot = filename.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : filename.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == "obj") return MeshFormat::obj;
  if (ext == "ply") return MeshFormat::ply;
  if (ext == "stl") return MeshFormat::stl;
  if (ext == "off") return MeshFormat::off;
  if (ext == "gltf") return MeshFormat::gltf;
  if (ext == "glb") return MeshFormat::glb;
  throw Error("unsupported file type '" + (ext.empty() ? filename : "." + ext) +
              "' (supported: .obj .ply .stl .off .gltf .glb)");
}

const char* format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::obj: return "obj";
    case MeshFormat::ply: return "ply";
    case MeshFormat::stl: return "stl";
    case MeshFormat::off: return "off";
    case MeshFormat::gltf: return "gltf";
    case MeshFormat::glb: return "glb";
  }
  return "?";
}

ElementMode element_mode_from_name(const std::string& name) {
  if (name == "node") return ElementMode::node;
  if (name == "primitive") return ElementMode::primitive;
  if (name == "component") return ElementMode::component;
  throw Error("elements must be node, primitive or component, got '" + name + "'");
}

const char* element_mode_name(ElementMode mode) {
  switch (mode) {
    case ElementMode::node: return "node";
    case ElementMode::primitive: return "primitive";
    case ElementMode::component: return "component";
  }
  return "?";
}

namespace {

// Each element's connected components (triangles sharing a welded vertex; triangles of different
// elements never join). A component keeps its element's name, with "_<k>" when it has several.
void split_into_components(Mesh& mesh, ReadReport& report) {
  const std::vector<uint32_t> w = exact_weld_map(mesh);
  const size_t nt = mesh.triangle_count();
  // Vertices are per element first, so that elements sharing a position stay apart.
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> node_of;
  std::vector<uint32_t> corner(3 * nt);
  for (size_t t = 0; t < nt; ++t)
    for (int i = 0; i < 3; ++i) {
      auto key = std::make_pair(mesh.element_of(t), w[mesh.triangles[3 * t + i]]);
      corner[3 * t + i] = node_of.emplace(key, uint32_t(node_of.size())).first->second;
    }
  UnionFind uf(node_of.size());
  for (size_t t = 0; t < nt; ++t) {
    uf.unite(corner[3 * t], corner[3 * t + 1]);
    uf.unite(corner[3 * t], corner[3 * t + 2]);
  }
  std::map<uint32_t, uint32_t> component_of_root;
  std::vector<uint32_t> component(nt), element_of_component;
  for (size_t t = 0; t < nt; ++t) {
    auto [it, inserted] = component_of_root.emplace(uf.find(corner[3 * t]), uint32_t(element_of_component.size()));
    if (inserted) element_of_component.push_back(mesh.element_of(t));
    component[t] = it->second;
  }
  std::vector<uint32_t> count(std::max<size_t>(1, mesh.element_names.size()), 0), seen(count.size(), 0);
  for (uint32_t e : element_of_component) ++count[e];
  std::vector<std::string> names, paths;
  for (uint32_t e : element_of_component) {
    const std::string base = e < mesh.element_names.size() ? mesh.element_names[e] : "component";
    names.push_back(count[e] > 1 ? base + "_" + std::to_string(seen[e]++) : base);
    paths.push_back(e < report.element_paths.size() ? report.element_paths[e] : "");
  }
  mesh.element_ids = std::move(component);
  mesh.element_names = std::move(names);
  report.element_paths = std::move(paths);
}

Mesh read_any(const uint8_t* data, size_t size, const std::string& filename, const ReadOptions& options,
              ReadReport* report_out) {
  const MeshFormat f = format_from_filename(filename);
  if (size == 0) throw Error(filename + ": the file is empty");
  if (size > kMaxInputBytes) throw Error(filename + ": the file is larger than 1 GiB");
  ReadReport report;
  Mesh mesh;
  try {
    switch (f) {
      case MeshFormat::obj: mesh = read_obj(data, size, filename, options, &report); break;
      case MeshFormat::ply: mesh = read_ply(data, size, filename); break;
      case MeshFormat::stl: mesh = read_stl(data, size, filename); break;
      case MeshFormat::off: mesh = read_off(data, size, filename); break;
      case MeshFormat::gltf: mesh = read_gltf(data, size, filename, false, options, &report); break;
      case MeshFormat::glb: mesh = read_gltf(data, size, filename, true, options, &report); break;
    }
  } catch (const Cancelled&) {
    throw;
  } catch (const Error& e) {
    // Every message names the file, including those from the shared consistency check.
    const std::string what = e.what();
    if (what.compare(0, filename.size(), filename) == 0) throw;
    throw Error(filename + ": " + what);
  }
  report.element_paths.resize(mesh.element_count());
  if (options.elements == ElementMode::component) split_into_components(mesh, report);
  if (report_out) *report_out = std::move(report);
  return mesh;
}

}  // namespace

Mesh read_mesh(const uint8_t* data, size_t size, const std::string& filename, const ReadOptions& options,
               ReadReport* report) {
  return read_any(data, size, filename, options, report);
}

Mesh read_mesh(const std::vector<uint8_t>& bytes, const std::string& filename, const ReadOptions& options,
               ReadReport* report) {
  return read_any(bytes.data(), bytes.size(), filename, options, report);
}

Mesh read_mesh_file(const std::string& path, const ReadOptions& options, ReadReport* report) {
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw Error("'" + path + "' is a folder, not a file");
  format_from_filename(path);  // unknown extensions fail before the file is read
  std::vector<uint8_t> bytes = read_file_bytes(path);
  size_t slash = path.find_last_of("/\\");
  ReadOptions o = options;
  o.base_dir = slash == std::string::npos ? "." : path.substr(0, slash + 1 == 1 ? 1 : slash);
  return read_any(bytes.data(), bytes.size(), path, o, report);
}


std::vector<uint8_t> write_mesh(const Mesh& mesh, MeshFormat format) {
  check_consistent(mesh);
  if (mesh.triangles.empty()) throw Error("cannot write an empty mesh");
  switch (format) {
    case MeshFormat::obj: return write_obj(mesh);
    case MeshFormat::stl: return write_stl(mesh);
    case MeshFormat::gltf: return write_gltf(mesh, false);
    case MeshFormat::glb: return write_gltf(mesh, true);
    case MeshFormat::ply:
    case MeshFormat::off: break;
  }
  throw Error(std::string("writing ") + format_name(format) + " is not supported (use .glb, .gltf, .obj or .stl)");
}

void write_file_atomically(const std::string& path, const std::vector<uint8_t>& bytes) {
  const std::string tmp = path + ".tmp-formwerk";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write '" + path + "' (folder missing or not writable)");
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw Error("writing '" + path + "' failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error("cannot replace '" + path + "'");
  }
}

void write_mesh_file(const Mesh& mesh, const std::string& path) {
  write_file_atomically(path, write_mesh(mesh, format_from_filename(path)));
}

}  // namespace formwerk
