// Mesh readers and writers. Readers take the file's bytes and its name (the format comes from the
// extension) so that the same code serves files on disk and bytes handed over by a browser.
// Every reader throws formwerk::Error with a message naming the file and the problem; none crashes
// on malformed input.
#pragma once
#include <cstdint>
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

// Reads a mesh from bytes. Elements: OBJ objects/groups, glTF node+primitive pairs, PLY/STL/OFF none
// (one element). `filename` gives the format and appears in error messages.
// Files that carry no elements get one element named after the file's stem.
Mesh read_mesh(const uint8_t* data, size_t size, const std::string& filename);
Mesh read_mesh(const std::vector<uint8_t>& bytes, const std::string& filename);

// Reads a file from disk; a .gltf file may reference external buffers and images beside it.
Mesh read_mesh_file(const std::string& path);

// Writers. OBJ keeps elements as `o` blocks, normals and UVs; STL is binary; glTF/GLB keep elements
// as one node each, materials and textures (PNG-embedded). `.gltf` output embeds buffers as data URIs.
std::vector<uint8_t> write_mesh(const Mesh& mesh, MeshFormat format);

// Writes atomically: to a temporary file beside `path`, then renames over it.
void write_mesh_file(const Mesh& mesh, const std::string& path);
void write_file_atomically(const std::string& path, const std::vector<uint8_t>& bytes);
std::vector<uint8_t> read_file_bytes(const std::string& path);

// Individual readers (used by read_mesh and by the fuzz targets).
Mesh read_obj(const uint8_t* data, size_t size, const std::string& filename);
Mesh read_ply(const uint8_t* data, size_t size, const std::string& filename);
Mesh read_stl(const uint8_t* data, size_t size, const std::string& filename);
Mesh read_off(const uint8_t* data, size_t size, const std::string& filename);
Mesh read_gltf(const uint8_t* data, size_t size, const std::string& filename, bool binary,
               const std::string& base_dir = "");
std::vector<uint8_t> write_obj(const Mesh& mesh);
std::vector<uint8_t> write_stl(const Mesh& mesh);
std::vector<uint8_t> write_gltf(const Mesh& mesh, bool binary);

// One GLB holding a level-of-detail chain with the MSFT_lod extension: the scene shows the finest
// level's node, whose MSFT_lod ids list the coarser levels' nodes; extras.MSFT_screencoverage holds
// one screen-coverage hint per level (finest first, decreasing, in [0, 1]). Readers without the
// extension see the finest level.
std::vector<uint8_t> write_glb_lod_chain(const std::vector<Mesh>& levels, const std::vector<double>& screen_coverage);

}  // namespace formwerk
