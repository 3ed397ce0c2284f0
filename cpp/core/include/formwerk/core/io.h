// Mesh readers and writers. Readers take the file's bytes and its name (the format comes from the
// extension) so that the same code serves files on disk and bytes handed over by a browser.
// Every reader throws formwerk::Error with a message naming the file and the problem; none crashes
// on malformed input.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk {

enum class MeshFormat { obj, ply, stl, off, gltf, glb };

// Format from the file name's extension (case-insensitive). Throws formwerk::Error if unknown.
MeshFormat format_from_filename(const std::string& filename);
const char* format_name(MeshFormat format);

// Largest input a reader accepts, so that absurd files fail cleanly instead of exhausting memory.
constexpr size_t kMaxInputBytes = size_t(1) << 30;  // 1 GiB
// What a file may claim, whatever its size: larger claims are refused with an Error that names them.
constexpr size_t kMaxImagePixels = size_t(8192) * 8192;   // one decoded texture (256 MB as RGBA8)
constexpr size_t kMaxNodeDepth = 256;                       // glTF node hierarchy depth
constexpr size_t kMaxTriangles = size_t(64) << 20;          // triangles in one model after instancing
constexpr size_t kMaxDecodedBytes = size_t(1) << 30;        // bytes a compressed glTF buffer may expand to

// How a reader divides a file into elements: the objects that the modules group, abstract and keep
// apart, and that `info` lists.
enum class ElementMode {
  node,       // glTF/GLB: one element per node that carries a mesh (all its primitives, its world
              // transform); OBJ: its `o` objects, else its `g` groups; PLY/STL/OFF and files that name
              // nothing: connected components. The default: what viewers and BIM tools call an object.
  primitive,  // glTF/GLB: one element per primitive ("name/0", "name/1", ... for a node with several);
              // OBJ: one per object or group and material; others as `node`.
  component,  // every format: each element's connected components (triangles sharing a vertex).
};
// "node" | "primitive" | "component"; anything else throws formwerk::Error naming the choices.
ElementMode element_mode_from_name(const std::string& name);
const char* element_mode_name(ElementMode mode);

struct ReadOptions {
  ElementMode elements = ElementMode::node;
  // Files that come with the model (a .gltf's buffers and images, an OBJ's .mtl and textures), by
  // the relative path the model refers to them with, e.g. files dropped together in the web app.
  // Looked up first; a reference found neither here nor in `base_dir` is an Error (buffers) or a
  // dropped texture with a warning (images).
  std::map<std::string, std::vector<uint8_t>> side_files;
  // Folder that the model's relative references resolve in (read_mesh_file sets it to the file's
  // own folder). Empty: side_files only. A reference that leaves this folder (absolute paths, "..")
  // is refused.
  std::string base_dir;
};

// What a reader found besides the mesh.
struct ReadReport {
  // One per element: where it is in the file. glTF: the node path from the scene root, node names
  // joined by "/" ("Site/Storey 1/Window 3"); OBJ: "o NAME" or "g NAME"; empty where a format has none.
  std::vector<std::string> element_paths;
  // What was read differently from what the file asks for: a texture that could not be decoded
  // (and which extension or format it needed), ignored appearance extensions. One line each.
  std::vector<std::string> warnings;
};

// Reads a mesh from bytes. `filename` gives the format (its extension) and appears in every error
// message. Elements follow options.elements; files that carry no elements get their connected
// components, named "<stem>_<i>", or one element named after the file's stem. glTF/GLB: Draco
// (KHR_draco_mesh_compression) and meshopt (EXT_meshopt_compression) compressed geometry, quantized
// attributes (KHR_mesh_quantization), sparse accessors, triangle strips and fans, and
// KHR_texture_transform on base colour textures are read.
Mesh read_mesh(const uint8_t* data, size_t size, const std::string& filename, const ReadOptions& options = {},
               ReadReport* report = nullptr);
Mesh read_mesh(const std::vector<uint8_t>& bytes, const std::string& filename, const ReadOptions& options = {},
               ReadReport* report = nullptr);

// Reads a file from disk; its references (a .gltf's buffers and images, an OBJ's materials) resolve
// inside its folder. options.base_dir is ignored (the file's folder is used).
Mesh read_mesh_file(const std::string& path, const ReadOptions& options = {}, ReadReport* report = nullptr);

// Writers. OBJ keeps elements as `o` blocks, normals and UVs; STL is binary; glTF/GLB keep elements
// as one node each, materials and textures (PNG-embedded). `.gltf` output embeds buffers as data URIs.
std::vector<uint8_t> write_mesh(const Mesh& mesh, MeshFormat format);

// Writes atomically: to a temporary file beside `path`, then renames over it.
void write_mesh_file(const Mesh& mesh, const std::string& path);
void write_file_atomically(const std::string& path, const std::vector<uint8_t>& bytes);
std::vector<uint8_t> read_file_bytes(const std::string& path);

// Individual readers (used by read_mesh and by the fuzz targets).
Mesh read_obj(const uint8_t* data, size_t size, const std::string& filename, const ReadOptions& options = {},
              ReadReport* report = nullptr);
Mesh read_ply(const uint8_t* data, size_t size, const std::string& filename);
Mesh read_stl(const uint8_t* data, size_t size, const std::string& filename);
Mesh read_off(const uint8_t* data, size_t size, const std::string& filename);
Mesh read_gltf(const uint8_t* data, size_t size, const std::string& filename, bool binary,
               const ReadOptions& options = {}, ReadReport* report = nullptr);
std::vector<uint8_t> write_obj(const Mesh& mesh);
std::vector<uint8_t> write_stl(const Mesh& mesh);
std::vector<uint8_t> write_gltf(const Mesh& mesh, bool binary);

// One GLB holding a level-of-detail chain with the MSFT_lod extension: the scene shows the finest
// level's node, whose MSFT_lod ids list the coarser levels' nodes; extras.MSFT_screencoverage holds
// one screen-coverage hint per level (finest first, decreasing, in [0, 1]). Readers without the
// extension see the finest level.
std::vector<uint8_t> write_glb_lod_chain(const std::vector<Mesh>& levels, const std::vector<double>& screen_coverage);

}  // namespace formwerk
