// Internal: the checks and decoders that run around tinygltf when a glTF file is read.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
class Value;
}  // namespace tinygltf

namespace formwerk::detail {

struct PreparedGltf {
  std::vector<uint8_t> bytes;  // rewritten file, or empty when the original can be read as it is
  // Placeholder URIs given to meshopt fallback buffers (which have no data of their own) and the
  // zero bytes each stands for; the decoded data is written into them.
  std::map<std::string, size_t> fallback_buffers;
};

// Checks what tinygltf trusts without checking: the GLB container's chunk sizes, every buffer's
// byteLength (at least 1), every buffer view inside its buffer, every image's and accessor's
// buffer view index. Throws formwerk::Error naming the first problem. Gives meshopt fallback
// buffers placeholder URIs (their total bounded by 64x the file's size and kMaxDecodedBytes).
PreparedGltf prepare_gltf(const uint8_t* data, size_t size, const std::string& file, bool binary);

// Decodes every EXT_meshopt_compression buffer view into its (fallback) buffer, with meshoptimizer's
// decoders and filters. Throws formwerk::Error for a stream that is malformed or out of bounds.
void decode_meshopt_buffer_views(tinygltf::Model& model, const std::string& file);

// A KHR_draco_mesh_compression primitive decoded by the Draco library: 3 doubles per vertex for
// positions and normals (normals empty if absent), 2 for the given TEXCOORD set (empty if absent),
// and a triangle list.
struct DracoPrimitive {
  std::vector<double> positions, normals, uvs;
  std::vector<uint32_t> indices;
};
DracoPrimitive decode_draco_primitive(const tinygltf::Model& model, const tinygltf::Value& extension, int tex_coord,
                                      const std::string& file);

}  // namespace formwerk::detail
