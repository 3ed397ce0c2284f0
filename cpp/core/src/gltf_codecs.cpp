// The checks and decoders around tinygltf: the GLB container and buffer layout validated before
// tinygltf reads them (it trusts byte ranges and sizes), meshopt buffer views decoded with
// meshoptimizer (EXT_meshopt_compression), Draco primitives decoded with the Draco library
// (KHR_draco_mesh_compression). tinygltf's own Draco support is not used: it indexes buffers and
// attributes without checking them.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wshadow=local"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#include <tiny_gltf.h>
#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <meshoptimizer.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"
#include "formwerk/core/io.h"
#include "gltf_codecs.h"

namespace formwerk::detail {

namespace {

uint32_t u32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// A JSON number that is a whole number >= 0 (glTF writes byte sizes as integers; some exporters
// write 12.0).
bool whole(const nlohmann::json& v, uint64_t* out) {
  if (v.is_number_unsigned()) {
    *out = v.get<uint64_t>();
    return true;
  }
  if (v.is_number_integer()) {
    int64_t i = v.get<int64_t>();
    if (i < 0) return false;
    *out = uint64_t(i);
    return true;
  }
  if (v.is_number_float()) {
    double d = v.get<double>();
    if (!(d >= 0 && d < 1.8e19) || d != std::floor(d)) return false;
    *out = uint64_t(d);
    return true;
  }
  return false;
}

}  // namespace

PreparedGltf prepare_gltf(const uint8_t* data, size_t size, const std::string& file, bool binary) {
  auto fail = [&](const std::string& m) -> void { throw Error(file + ": invalid glTF: " + m); };
  PreparedGltf out;
  std::string json_text;
  const uint8_t* bin = nullptr;
  size_t bin_size = 0;
  if (binary) {
    if (size < 20 || std::memcmp(data, "glTF", 4) != 0) throw Error(file + ": not a GLB file (missing 'glTF' magic)");
    const uint32_t version = u32(data + 4), length = u32(data + 8);
    if (version != 2) fail("GLB version " + std::to_string(version) + " (Formwerk reads glTF 2.0)");
    if (length > size) fail("the GLB header claims " + std::to_string(length) + " bytes, the file has " + std::to_string(size) + " (cut short?)");
    if (length < 20) fail("the GLB header claims only " + std::to_string(length) + " bytes");
    const uint32_t json_len = u32(data + 12);
    if (std::memcmp(data + 16, "JSON", 4) != 0) fail("the GLB's first chunk is not JSON");
    if (json_len > length - 20) fail("the JSON chunk claims " + std::to_string(json_len) + " bytes, more than the file holds");
    json_text.assign(reinterpret_cast<const char*>(data + 20), json_len);
    size_t off = 20 + size_t(json_len);
    off = (off + 3) & ~size_t(3);
    if (off + 8 <= length) {
      const uint32_t blen = u32(data + off);
      if (std::memcmp(data + off + 4, "BIN\0", 4) == 0) {
        if (blen > length - off - 8) fail("the BIN chunk claims " + std::to_string(blen) + " bytes, more than the file holds");
        bin = data + off + 8;
        bin_size = blen;
      }
    }
  } else {
    json_text.assign(reinterpret_cast<const char*>(data), size);
  }
  nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) fail("the JSON is malformed");

  auto array = [&](const char* key) -> nlohmann::json* {
    if (!j.contains(key)) return nullptr;
    if (!j[key].is_array()) fail(std::string("'") + key + "' is not an array");
    return &j[key];
  };
  bool changed = false;
  std::vector<uint64_t> buffer_len;
  uint64_t fallback_total = 0;
  const uint64_t fallback_limit = std::min<uint64_t>(kMaxDecodedBytes, std::max<uint64_t>(uint64_t(64) << 20, 64 * uint64_t(size)));
  if (nlohmann::json* buffers = array("buffers")) {
    for (size_t i = 0; i < buffers->size(); ++i) {
      nlohmann::json& b = (*buffers)[i];
      const std::string name = "buffer " + std::to_string(i);
      if (!b.is_object()) fail(name + " is not an object");
      uint64_t len = 0;
      if (!b.contains("byteLength") || !whole(b["byteLength"], &len)) fail(name + " has no valid byteLength");
      if (len < 1) fail(name + " has a byteLength of 0 (it must be at least 1)");
      const bool has_uri = b.contains("uri") && b["uri"].is_string();
      const bool fallback = b.contains("extensions") && b["extensions"].is_object() &&
                            b["extensions"].contains("EXT_meshopt_compression") &&
                            b["extensions"]["EXT_meshopt_compression"].is_object() &&
                            b["extensions"]["EXT_meshopt_compression"].value("fallback", false) == true;
      if (!has_uri && fallback) {
        fallback_total += len;
        if (fallback_total > fallback_limit)
          fail("meshopt-compressed buffers claim " + std::to_string(fallback_total) + " bytes once decoded, more than the limit of " +
               std::to_string(fallback_limit) + " for this file");
        const std::string uri = "formwerk-meshopt-fallback-" + std::to_string(i) + ".bin";
        b["uri"] = uri;
        out.fallback_buffers[uri] = size_t(len);
        changed = true;
      } else if (!has_uri) {
        if (!binary) fail(name + " has no uri");
        if (len > bin_size)
          fail(name + " claims " + std::to_string(len) + " bytes, but the GLB's BIN chunk has " + std::to_string(bin_size));
      } else if (len > kMaxInputBytes) {
        fail(name + " claims " + std::to_string(len) + " bytes, more than 1 GiB");
      }
      buffer_len.push_back(len);
    }
  }
  size_t view_count = 0;
  if (nlohmann::json* views = array("bufferViews")) {
    view_count = views->size();
    for (size_t i = 0; i < views->size(); ++i) {
      const nlohmann::json& v = (*views)[i];
      const std::string name = "buffer view " + std::to_string(i);
      if (!v.is_object()) fail(name + " is not an object");
      uint64_t buf = 0, off = 0, len = 0;
      if (!v.contains("buffer") || !whole(v["buffer"], &buf) || buf >= buffer_len.size()) fail(name + " refers to a missing buffer");
      if (v.contains("byteOffset") && !whole(v["byteOffset"], &off)) fail(name + " has an invalid byteOffset");
      if (!v.contains("byteLength") || !whole(v["byteLength"], &len) || len < 1) fail(name + " has no valid byteLength");
      if (off > buffer_len[buf] || len > buffer_len[buf] - off)
        fail(name + " (bytes " + std::to_string(off) + " to " + std::to_string(off + len) + ") lies outside buffer " +
             std::to_string(buf) + " (" + std::to_string(buffer_len[buf]) + " bytes)");
      uint64_t stride = 0;
      if (v.contains("byteStride") && (!whole(v["byteStride"], &stride) || stride < 4 || stride > 252))
        fail(name + " has a byteStride outside 4..252");
    }
  }
  auto check_view_refs = [&](const char* key, const char* what) {
    if (nlohmann::json* items = array(key))
      for (size_t i = 0; i < items->size(); ++i) {
        const nlohmann::json& it = (*items)[i];
        if (!it.is_object()) fail(std::string(what) + " " + std::to_string(i) + " is not an object");
        uint64_t view = 0;
        if (it.contains("bufferView") && (!whole(it["bufferView"], &view) || view >= view_count))
          fail(std::string(what) + " " + std::to_string(i) + " refers to a missing buffer view");
      }
  };
  check_view_refs("images", "image");
  check_view_refs("accessors", "accessor");
  // tinygltf wants the index accessor of every primitive to have a buffer view, which a Draco
  // primitive's lacks (its indices are in the bitstream): the reader does not use it.
  if (nlohmann::json* meshes = array("meshes"))
    for (nlohmann::json& m : *meshes)
      if (m.is_object() && m.contains("primitives") && m["primitives"].is_array())
        for (nlohmann::json& p : m["primitives"])
          if (p.is_object() && p.contains("indices") && p.contains("extensions") && p["extensions"].is_object() &&
              p["extensions"].contains("KHR_draco_mesh_compression")) {
            p.erase("indices");
            changed = true;
          }
  if (!changed) return out;

  std::string text = j.dump();
  if (!binary) {
    out.bytes.assign(text.begin(), text.end());
    return out;
  }
  while (text.size() % 4) text += ' ';
  const size_t bin_chunk = bin ? 8 + ((bin_size + 3) & ~size_t(3)) : 0;
  const size_t total = 12 + 8 + text.size() + bin_chunk;
  if (total > 0xffffffffu) fail("the file is too large");
  out.bytes.resize(total, 0);
  auto put = [&](size_t at, uint32_t v) { std::memcpy(&out.bytes[at], &v, 4); };
  std::memcpy(&out.bytes[0], "glTF", 4);
  put(4, 2);
  put(8, uint32_t(total));
  put(12, uint32_t(text.size()));
  std::memcpy(&out.bytes[16], "JSON", 4);
  std::memcpy(&out.bytes[20], text.data(), text.size());
  if (bin) {
    const size_t at = 20 + text.size();
    put(at, uint32_t(bin_size));
    std::memcpy(&out.bytes[at + 4], "BIN\0", 4);
    std::memcpy(&out.bytes[at + 8], bin, bin_size);
  }
  return out;
}

void decode_meshopt_buffer_views(tinygltf::Model& model, const std::string& file) {
  for (size_t i = 0; i < model.bufferViews.size(); ++i) {
    tinygltf::BufferView& bv = model.bufferViews[i];
    auto it = bv.extensions.find("EXT_meshopt_compression");
    if (it == bv.extensions.end()) continue;
    const std::string name = file + ": meshopt buffer view " + std::to_string(i);
    const tinygltf::Value& e = it->second;
    auto integer = [&](const char* key, double fallback) -> size_t {
      const tinygltf::Value& v = e.Get(key);
      const double d = v.IsNumber() ? v.GetNumberAsDouble() : fallback;
      if (!(d >= 0 && d <= double(kMaxDecodedBytes)) || d != std::floor(d)) throw Error(name + " has an invalid " + key);
      return size_t(d);
    };
    if (!e.IsObject()) throw Error(name + " has an invalid extension object");
    const size_t src_buffer = integer("buffer", -1), src_off = integer("byteOffset", 0), src_len = integer("byteLength", -1);
    const size_t stride = integer("byteStride", -1), count = integer("count", -1);
    const std::string mode = e.Get("mode").IsString() ? e.Get("mode").Get<std::string>() : "";
    const std::string filter = e.Get("filter").IsString() ? e.Get("filter").Get<std::string>() : "NONE";
    if (src_buffer >= model.buffers.size()) throw Error(name + " refers to a missing buffer");
    const std::vector<unsigned char>& src = model.buffers[src_buffer].data;
    if (src_off > src.size() || src_len > src.size() - src_off) throw Error(name + " reads beyond its buffer");
    if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size() || size_t(bv.buffer) == src_buffer)
      throw Error(name + " has no separate buffer to decode into");
    std::vector<unsigned char>& dst = model.buffers[size_t(bv.buffer)].data;
    if (stride == 0 || count > kMaxDecodedBytes / stride || count * stride > bv.byteLength || bv.byteOffset > dst.size() ||
        count * stride > dst.size() - bv.byteOffset)
      throw Error(name + " decodes to more bytes than its buffer view holds");
    if (bv.byteOffset % 4 != 0) throw Error(name + " is not 4-byte aligned");
    unsigned char* out = dst.data() + bv.byteOffset;
    const unsigned char* in = src.data() + src_off;
    int rc = -1;
    if (mode == "ATTRIBUTES") {
      if (stride % 4 != 0 || stride > 256) throw Error(name + " has a byteStride that is not a multiple of 4 up to 256");
      rc = meshopt_decodeVertexBuffer(out, count, stride, in, src_len);
    } else if (mode == "TRIANGLES" || mode == "INDICES") {
      if (stride != 2 && stride != 4) throw Error(name + " has an index size other than 2 or 4 bytes");
      if (mode == "TRIANGLES" && count % 3 != 0) throw Error(name + " has a triangle index count that is not a multiple of 3");
      rc = mode == "TRIANGLES" ? meshopt_decodeIndexBuffer(out, count, stride, in, src_len)
                               : meshopt_decodeIndexSequence(out, count, stride, in, src_len);
    } else {
      throw Error(name + " has an unknown mode '" + mode + "'");
    }
    if (rc != 0) throw Error(name + " is malformed (meshoptimizer could not decode it)");
    if (filter == "OCTAHEDRAL") {
      if (stride != 4 && stride != 8) throw Error(name + " has an octahedral filter on a stride other than 4 or 8");
      meshopt_decodeFilterOct(out, count, stride);
    } else if (filter == "QUATERNION") {
      if (stride != 8) throw Error(name + " has a quaternion filter on a stride other than 8");
      meshopt_decodeFilterQuat(out, count, stride);
    } else if (filter == "EXPONENTIAL") {
      if (stride % 4 != 0) throw Error(name + " has an exponential filter on a stride that is not a multiple of 4");
      meshopt_decodeFilterExp(out, count, stride);
    } else if (filter != "NONE") {
      throw Error(name + " has an unknown filter '" + filter + "'");
    }
  }
}

DracoPrimitive decode_draco_primitive(const tinygltf::Model& model, const tinygltf::Value& ext, int tex_coord,
                                      const std::string& file) {
  const std::string name = file + ": a Draco-compressed primitive";
  if (!ext.IsObject() || !ext.Get("bufferView").IsInt() || !ext.Get("attributes").IsObject())
    throw Error(name + " has an invalid KHR_draco_mesh_compression object");
  const int view = ext.Get("bufferView").GetNumberAsInt();
  if (view < 0 || size_t(view) >= model.bufferViews.size()) throw Error(name + " refers to a missing buffer view");
  const tinygltf::BufferView& bv = model.bufferViews[size_t(view)];
  if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size()) throw Error(name + " refers to a missing buffer");
  const std::vector<unsigned char>& buf = model.buffers[size_t(bv.buffer)].data;
  if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset) throw Error(name + " reads beyond its buffer");
  draco::DecoderBuffer in;
  in.Init(reinterpret_cast<const char*>(buf.data() + bv.byteOffset), bv.byteLength);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  if (!decoded.ok()) throw Error(name + " could not be decoded: " + decoded.status().error_msg_string());
  const std::unique_ptr<draco::Mesh>& mesh = decoded.value();
  const size_t np = mesh->num_points(), nf = mesh->num_faces();
  if (nf > kMaxTriangles || np > 3 * kMaxTriangles) throw Error(name + " decodes to more than " + std::to_string(kMaxTriangles) + " triangles");

  const tinygltf::Value& attributes = ext.Get("attributes");
  auto read = [&](const std::string& semantic, int comps, std::vector<double>* out, bool required) {
    const tinygltf::Value& id = attributes.Get(semantic);
    if (!id.IsInt()) {
      if (required) throw Error(name + " has no " + semantic + " attribute");
      return;
    }
    const draco::PointAttribute* a = mesh->GetAttributeByUniqueId(uint32_t(id.GetNumberAsInt()));
    if (!a) throw Error(name + " names a " + semantic + " attribute that its bitstream lacks");
    if (a->num_components() < comps) throw Error(name + ": its " + semantic + " attribute has too few components");
    out->resize(np * size_t(comps));
    float v[4] = {0, 0, 0, 0};
    for (draco::PointIndex p(0); p < uint32_t(np); ++p) {
      if (!a->ConvertValue<float>(a->mapped_index(p), int8_t(comps), v)) throw Error(name + ": its " + semantic + " attribute cannot be read");
      for (int k = 0; k < comps; ++k) (*out)[size_t(p.value()) * size_t(comps) + size_t(k)] = v[k];
    }
  };
  DracoPrimitive d;
  read("POSITION", 3, &d.positions, true);
  read("NORMAL", 3, &d.normals, false);
  read("TEXCOORD_" + std::to_string(tex_coord), 2, &d.uvs, false);
  d.indices.resize(3 * nf);
  for (draco::FaceIndex f(0); f < uint32_t(nf); ++f) {
    const draco::Mesh::Face& face = mesh->face(f);
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = face[k].value();
      if (v >= np) throw Error(name + " has a face index out of range");
      d.indices[3 * size_t(f.value()) + size_t(k)] = v;
    }
  }
  return d;
}

}  // namespace formwerk::detail
