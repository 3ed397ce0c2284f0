#include "formwerk/core/io.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>

#include "formwerk/core/error.h"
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

static Mesh read_any(const uint8_t* data, size_t size, const std::string& filename, const std::string& base_dir) {
  const MeshFormat f = format_from_filename(filename);
  if (size == 0) throw Error(filename + ": the file is empty");
  if (size > kMaxInputBytes) throw Error(filename + ": the file is larger than 1 GiB");
  switch (f) {
    case MeshFormat::obj: return read_obj(data, size, filename);
    case MeshFormat::ply: return read_ply(data, size, filename);
    case MeshFormat::stl: return read_stl(data, size, filename);
    case MeshFormat::off: return read_off(data, size, filename);
    case MeshFormat::gltf: return read_gltf(data, size, filename, false, base_dir);
    case MeshFormat::glb: return read_gltf(data, size, filename, true, base_dir);
  }
  throw Error("unreachable");
}

Mesh read_mesh(const uint8_t* data, size_t size, const std::string& filename) {
  return read_any(data, size, filename, "");
}

Mesh read_mesh(const std::vector<uint8_t>& bytes, const std::string& filename) {
  return read_any(bytes.data(), bytes.size(), filename, "");
}

std::vector<uint8_t> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error("cannot open '" + path + "'");
  std::streamoff n = in.tellg();
  if (n < 0) throw Error("cannot read '" + path + "' (is it a folder?)");
  if (size_t(n) > kMaxInputBytes) throw Error(path + ": the file is larger than 1 GiB");
  std::vector<uint8_t> bytes(static_cast<size_t>(n));
  in.seekg(0);
  if (n > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), n)) throw Error("cannot read '" + path + "'");
  return bytes;
}

Mesh read_mesh_file(const std::string& path) {
  format_from_filename(path);  // unknown extensions fail before the file is read
  std::vector<uint8_t> bytes = read_file_bytes(path);
  size_t slash = path.find_last_of("/\\");
  std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  return read_any(bytes.data(), bytes.size(), path, dir);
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
