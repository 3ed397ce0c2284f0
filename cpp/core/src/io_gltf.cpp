// glTF 2.0 / GLB reader and writer through tinygltf. Reading: one element per node that carries a
// mesh (ReadOptions::elements: or per primitive), with the node's world transform applied; materials
// keep base colour, base-colour texture (decoded to RGBA8 by stb_image) and alpha mode. Compressed
// geometry (Draco, meshopt) is decoded in gltf_codecs.cpp. Every size the file claims is checked
// against the bytes it has before anything is read.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wshadow=local"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb_image.h>
#include <stb_image_write.h>
#include <tiny_gltf.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>

#include "formwerk/core/io.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/transform.h"
#include "gltf_codecs.h"
#include "references.h"
#include "text_scanner.h"

namespace formwerk {

namespace {

using M4 = Mat4;

M4 node_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    M4 m;
    for (int i = 0; i < 16; ++i) m[i] = n.matrix[i];
    return m;
  }
  M4 t = identity_matrix(), r = identity_matrix(), s = identity_matrix();
  if (n.translation.size() == 3)
    for (int k = 0; k < 3; ++k) t[12 + k] = n.translation[k];
  if (n.rotation.size() == 4) {
    double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
    double len = std::sqrt(x * x + y * y + z * z + w * w);
    if (len > 0) {
      x /= len; y /= len; z /= len; w /= len;
    }
    r = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w), 0,
         2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w), 0,
         2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y), 0,
         0, 0, 0, 1};
  }
  if (n.scale.size() == 3)
    for (int k = 0; k < 3; ++k) s[k * 5] = n.scale[k];
  return multiply(t, multiply(r, s));
}

// ---- Reading -------------------------------------------------------------------------------------

// What the callbacks and passes of one read share.
struct ReadContext {
  const ReadOptions* options = nullptr;
  std::string file;
  std::vector<std::string> warnings;
  std::string image_error;  // set by the image loader: the read fails with this message
  const std::map<std::string, size_t>* fallback_buffers = nullptr;  // placeholder URI -> zero bytes
};

std::string trimmed_lines(std::string msg) {
  while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
  for (char& c : msg)
    if (c == '\n') c = ';';
  return msg;
}

// Buffers and images resolve through ReadOptions only (side files, then inside the model's folder),
// never through tinygltf's own file access, which expands "~" and environment variables and
// follows any path.
bool fs_file_exists(const std::string&, void*) { return true; }
std::string fs_expand(const std::string& path, void*) { return path; }
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto* ctx = static_cast<ReadContext*>(user);
  auto fallback = ctx->fallback_buffers->find(path);
  if (fallback != ctx->fallback_buffers->end()) {
    out->assign(fallback->second, 0);  // filled by decode_meshopt_buffer_views
    return true;
  }
  std::string why;
  if (detail::read_reference(*ctx->options, path, out, &why)) return true;
  if (err) *err = why;
  return false;
}
bool fs_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

// Names the container of image bytes that stb cannot decode, with the glTF extension that brings it.
std::string image_kind(const unsigned char* b, int size, const std::string& mime) {
  if (size >= 12 && std::memcmp(b, "RIFF", 4) == 0 && std::memcmp(b + 8, "WEBP", 4) == 0)
    return "WebP (EXT_texture_webp)";
  if (size >= 12 && std::memcmp(b, "\xABKTX 20\xBB", 8) == 0) return "KTX2 (KHR_texture_basisu)";
  if (mime == "image/webp") return "WebP (EXT_texture_webp)";
  if (mime == "image/ktx2") return "KTX2 (KHR_texture_basisu)";
  return mime.empty() ? "an unknown format" : mime;
}

// Decodes embedded and external images with stb_image. Images that fail to decode are dropped with
// their texture and a warning (the geometry is still useful); an image larger than kMaxImagePixels
// fails the read, since decoding it would exhaust memory.
bool load_image(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                const unsigned char* bytes, int size, void* user) {
  auto* ctx = static_cast<ReadContext*>(user);
  int w = 0, h = 0, comp = 0;
  if (size <= 0 || !stbi_info_from_memory(bytes, size, &w, &h, &comp)) {
    ctx->warnings.push_back("image " + std::to_string(index) + " is " + image_kind(bytes, size, image->mimeType) +
                            ", which cannot be decoded here: its texture is dropped");
    return true;
  }
  if (w <= 0 || h <= 0 || size_t(w) * size_t(h) > kMaxImagePixels) {
    ctx->image_error = "image " + std::to_string(index) + " claims " + std::to_string(w) + " x " + std::to_string(h) +
                       " pixels, more than the limit of " + std::to_string(kMaxImagePixels / 1000000) + " megapixels";
    return false;
  }
  unsigned char* px = stbi_load_from_memory(bytes, size, &w, &h, &comp, 4);
  if (!px) {
    ctx->warnings.push_back("image " + std::to_string(index) + " could not be decoded (" + stbi_failure_reason() +
                            "): its texture is dropped");
    return true;
  }
  image->width = w;
  image->height = h;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image.assign(px, px + size_t(w) * h * 4);
  stbi_image_free(px);
  return true;
}

// Bounds-checked access to accessor data as doubles (normalised integers mapped to [0,1] / [-1,1]).
// Sparse accessors are materialised: the base values (or zeros) with the sparse values substituted.
class AccessorView {
 public:
  AccessorView(const tinygltf::Model& model, int index, const std::string& file, const char* what) {
    auto fail = [&](const std::string& m) { throw Error(file + ": " + what + " accessor " + std::to_string(index) + " " + m); };
    if (index < 0 || index >= int(model.accessors.size())) fail("does not exist");
    const tinygltf::Accessor& a = model.accessors[index];
    count_ = a.count;
    comps_ = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    csize_ = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    if (comps_ <= 0 || csize_ <= 0) fail("has an invalid type");
    ctype_ = a.componentType;
    normalized_ = a.normalized;
    if (a.bufferView < 0) {
      zero_ = true;  // all zeros per spec, unless sparse
      // Nothing in the file backs these values: a claim beyond the file's size is hostile.
      if (!a.sparse.isSparse || count_ > kMaxTriangles) fail("has no buffer view" + std::string(a.sparse.isSparse ? " and too many elements" : ""));
    } else {
      data_ = view_data(model, a.bufferView, a.byteOffset, count_, size_t(comps_) * size_t(csize_), fail, &stride_);
    }
    if (a.sparse.isSparse) materialise_sparse(model, a, fail);
  }
  size_t count() const { return count_; }
  int components() const { return comps_; }
  double get(size_t i, int c) const {
    if (!dense_.empty()) return dense_[i * size_t(comps_) + size_t(c)];
    if (zero_) return 0;
    return decode(data_ + i * stride_ + size_t(c) * size_t(csize_), ctype_, normalized_);
  }

 private:
  template <typename Fail>
  static const unsigned char* view_data(const tinygltf::Model& model, int view, size_t offset, size_t count,
                                        size_t elem, Fail& fail, size_t* stride) {
    if (view < 0 || view >= int(model.bufferViews.size())) fail("refers to a missing buffer view");
    const tinygltf::BufferView& bv = model.bufferViews[size_t(view)];
    if (bv.buffer < 0 || bv.buffer >= int(model.buffers.size())) fail("refers to a missing buffer");
    const auto& buf = model.buffers[size_t(bv.buffer)].data;
    *stride = bv.byteStride ? bv.byteStride : elem;
    if (*stride < elem) fail("has a byte stride smaller than its elements");
    if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset) fail("has a buffer view beyond its buffer");
    if (count > 0) {
      // (count - 1) * stride + elem <= byteLength - offset, without overflow
      if (offset > bv.byteLength || elem > bv.byteLength - offset ||
          (count - 1) > (bv.byteLength - offset - elem) / *stride)
        fail("reads beyond its buffer view");
    }
    return buf.data() + bv.byteOffset + offset;
  }

  static double decode(const unsigned char* p, int ctype, bool normalized) {
    switch (ctype) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
      case TINYGLTF_COMPONENT_TYPE_DOUBLE: { double v; std::memcpy(&v, p, 8); return v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: { uint8_t v = *p; return normalized ? v / 255.0 : v; }
      case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
      case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return v; }
      case TINYGLTF_COMPONENT_TYPE_INT: { int32_t v; std::memcpy(&v, p, 4); return v; }
    }
    return 0;
  }

  template <typename Fail>
  void materialise_sparse(const tinygltf::Model& model, const tinygltf::Accessor& a, Fail& fail) {
    const size_t n = size_t(a.sparse.count);
    if (a.sparse.count < 1 || n > count_) fail("has a sparse count outside 1.." + std::to_string(count_));
    dense_.resize(count_ * size_t(comps_));
    for (size_t i = 0; i < count_; ++i)
      for (int c = 0; c < comps_; ++c) dense_[i * size_t(comps_) + size_t(c)] = get_base(i, c);
    const int itype = a.sparse.indices.componentType;
    const int isize = tinygltf::GetComponentSizeInBytes(uint32_t(itype));
    if (itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail("has sparse indices that are not unsigned integers");
    size_t istride = 0, vstride = 0;
    const size_t elem = size_t(comps_) * size_t(csize_);
    const unsigned char* idx =
        view_data(model, a.sparse.indices.bufferView, size_t(a.sparse.indices.byteOffset), n, size_t(isize), fail, &istride);
    const unsigned char* val = view_data(model, a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset), n, elem, fail, &vstride);
    istride = size_t(isize);  // sparse data is tightly packed
    vstride = elem;
    for (size_t k = 0; k < n; ++k) {
      const double target = decode(idx + k * istride, itype, false);
      if (!(target >= 0 && target < double(count_))) fail("has a sparse index out of range");
      for (int c = 0; c < comps_; ++c)
        dense_[size_t(target) * size_t(comps_) + size_t(c)] = decode(val + k * vstride + size_t(c) * size_t(csize_), ctype_, normalized_);
    }
  }
  double get_base(size_t i, int c) const {
    return zero_ ? 0.0 : decode(data_ + i * stride_ + size_t(c) * size_t(csize_), ctype_, normalized_);
  }

  const unsigned char* data_ = nullptr;
  size_t count_ = 0, stride_ = 0;
  int comps_ = 0, csize_ = 0, ctype_ = 0;
  bool normalized_ = false, zero_ = false;
  std::vector<double> dense_;
};

Texture convert_image(const tinygltf::Image& img, int index) {
  Texture t;
  t.name = img.name.empty() ? "image_" + std::to_string(index) : img.name;
  if (img.width <= 0 || img.height <= 0 || img.image.empty() || img.bits != 8) return t;
  const int c = img.component;
  if (c < 1 || c > 4 || img.image.size() < size_t(img.width) * img.height * c) return t;
  t.width = img.width;
  t.height = img.height;
  t.rgba.resize(size_t(t.width) * t.height * 4);
  for (size_t p = 0; p < size_t(t.width) * t.height; ++p) {
    const unsigned char* s = &img.image[p * c];
    uint8_t* d = &t.rgba[p * 4];
    if (c == 1) d[0] = d[1] = d[2] = s[0], d[3] = 255;
    else if (c == 2) d[0] = d[1] = d[2] = s[0], d[3] = s[1];
    else {
      d[0] = s[0]; d[1] = s[1]; d[2] = s[2];
      d[3] = c == 4 ? s[3] : 255;
    }
  }
  return t;
}

double number_or(const tinygltf::Value& v, const char* key, double fallback) {
  if (!v.IsObject() || !v.Has(key) || !v.Get(key).IsNumber()) return fallback;
  return v.Get(key).GetNumberAsDouble();
}

// The KHR_texture_transform of a texture reference as a 2x3 matrix (uv' = M [u v 1]^T) and the
// TEXCOORD set it reads.
struct UvTransform {
  double m[6] = {1, 0, 0, 0, 1, 0};
  int tex_coord = 0;
  bool identity = true;
};
UvTransform uv_transform(const tinygltf::TextureInfo& info) {
  UvTransform t;
  t.tex_coord = info.texCoord;
  auto it = info.extensions.find("KHR_texture_transform");
  if (it == info.extensions.end() || !it->second.IsObject()) return t;
  const tinygltf::Value& e = it->second;
  double ox = 0, oy = 0, sx = 1, sy = 1;
  const double r = number_or(e, "rotation", 0);
  if (e.Has("offset") && e.Get("offset").IsArray() && e.Get("offset").ArrayLen() == 2) {
    ox = e.Get("offset").Get(0).GetNumberAsDouble();
    oy = e.Get("offset").Get(1).GetNumberAsDouble();
  }
  if (e.Has("scale") && e.Get("scale").IsArray() && e.Get("scale").ArrayLen() == 2) {
    sx = e.Get("scale").Get(0).GetNumberAsDouble();
    sy = e.Get("scale").Get(1).GetNumberAsDouble();
  }
  if (e.Has("texCoord") && e.Get("texCoord").IsInt()) t.tex_coord = e.Get("texCoord").GetNumberAsInt();
  // T * R * S with R = [cos sin; -sin cos], as the extension defines it.
  const double c = std::cos(r), s = std::sin(r);
  const double m[6] = {c * sx, s * sy, ox, -s * sx, c * sy, oy};
  bool finite = true;
  for (double x : m) finite &= std::isfinite(x);
  if (!finite) return t;
  std::copy(m, m + 6, t.m);
  t.identity = false;
  return t;
}

// A primitive's geometry before it joins the mesh: from accessors or a Draco bitstream.
struct PrimitiveGeometry {
  std::vector<double> positions, normals, uvs;  // 3, 3 and 2 per vertex; normals/uvs may be empty
  std::vector<uint32_t> indices;               // as the primitive's mode lays them out
  bool from_draco = false;
};

struct Reader {
  const tinygltf::Model& model;
  const std::string& file;
  const ReadOptions& options;
  ReadReport& report;
  Mesh mesh;
  std::map<int, uint32_t> material_index;  // glTF material -> Mesh material
  std::vector<int> texture_of_image;
  size_t node_visits = 0;
  int32_t current_element = -1;
  std::string current_name, current_path;

  void warn_once(const std::string& w) {
    if (std::find(report.warnings.begin(), report.warnings.end(), w) == report.warnings.end()) report.warnings.push_back(w);
  }

  const tinygltf::TextureInfo* base_color_info(int m) const {
    if (m < 0 || m >= int(model.materials.size())) return nullptr;
    const tinygltf::Material& gm = model.materials[size_t(m)];
    if (gm.pbrMetallicRoughness.baseColorTexture.index >= 0) return &gm.pbrMetallicRoughness.baseColorTexture;
    return nullptr;
  }

  int texture_for(int tex) {
    if (tex < 0 || tex >= int(model.textures.size())) return -1;
    const tinygltf::Texture& gt = model.textures[size_t(tex)];
    int src = gt.source;
    if (src < 0) {
      for (const char* ext : {"EXT_texture_webp", "KHR_texture_basisu", "MSFT_texture_dds"})
        if (gt.extensions.count(ext))
          warn_once("texture " + std::to_string(tex) + " has only an " + ext + " image, which cannot be decoded here: it is dropped");
      return -1;
    }
    if (src >= int(model.images.size())) return -1;
    if (texture_of_image.empty()) texture_of_image.assign(model.images.size(), -2);
    if (texture_of_image[size_t(src)] == -2) {
      Texture t = convert_image(model.images[size_t(src)], src);
      texture_of_image[size_t(src)] = t.rgba.empty() ? -1 : int(mesh.textures.size());
      if (!t.rgba.empty()) mesh.textures.push_back(std::move(t));
    }
    return texture_of_image[size_t(src)];
  }

  uint32_t material(int m) {
    auto it = material_index.find(m);
    if (it != material_index.end()) return it->second;
    Material out;
    if (m >= 0 && m < int(model.materials.size())) {
      const tinygltf::Material& gm = model.materials[size_t(m)];
      out.name = gm.name.empty() ? "material_" + std::to_string(m) : gm.name;
      const auto& f = gm.pbrMetallicRoughness.baseColorFactor;
      for (int k = 0; k < 4 && k < int(f.size()); ++k) out.base_color[k] = float(f[k]);
      out.alpha_mask = gm.alphaMode == "MASK";
      out.alpha_cutoff = float(gm.alphaCutoff);
      out.double_sided = gm.doubleSided;
      out.base_color_texture = texture_for(gm.pbrMetallicRoughness.baseColorTexture.index);
      // Exporters such as assimp's write the diffuse colour of the (archived) specular-glossiness
      // model only: it is the base colour.
      auto sg = gm.extensions.find("KHR_materials_pbrSpecularGlossiness");
      if (sg != gm.extensions.end() && sg->second.IsObject()) {
        const tinygltf::Value& d = sg->second.Get("diffuseFactor");
        if (d.IsArray() && d.ArrayLen() == 4 && f.size() == 4 && f[0] == 1 && f[1] == 1 && f[2] == 1 && f[3] == 1)
          for (int k = 0; k < 4; ++k) out.base_color[k] = float(d.Get(k).GetNumberAsDouble());
        const tinygltf::Value& dt = sg->second.Get("diffuseTexture");
        if (out.base_color_texture < 0 && dt.IsObject() && dt.Get("index").IsInt())
          out.base_color_texture = texture_for(dt.Get("index").GetNumberAsInt());
      }
      for (float& c : out.base_color)
        if (!std::isfinite(c)) c = 1.f;
      if (!std::isfinite(out.alpha_cutoff)) out.alpha_cutoff = 0.5f;
    } else {
      out.name = "default";
    }
    uint32_t id = uint32_t(mesh.materials.size());
    mesh.materials.push_back(out);
    material_index.emplace(m, id);
    return id;
  }

  // An optional vertex attribute with `comps` components into `out` (left empty when absent).
  void read_attribute(const tinygltf::Primitive& prim, const std::string& name, int comps, size_t nv,
                      std::vector<double>& out) {
    auto it = prim.attributes.find(name);
    if (it == prim.attributes.end()) return;
    AccessorView a(model, it->second, file, name.c_str());
    if (a.count() != nv || a.components() != comps) throw Error(file + ": " + name + " does not match POSITION");
    out.resize(size_t(comps) * nv);
    for (size_t v = 0; v < nv; ++v)
      for (int k = 0; k < comps; ++k) out[size_t(comps) * v + size_t(k)] = a.get(v, k);
  }

  PrimitiveGeometry geometry_of(const tinygltf::Primitive& prim, int tex_coord) {
    PrimitiveGeometry g;
    auto draco = prim.extensions.find("KHR_draco_mesh_compression");
    if (draco != prim.extensions.end()) {
      g.from_draco = true;
      detail::DracoPrimitive d = detail::decode_draco_primitive(model, draco->second, tex_coord, file);
      g.positions = std::move(d.positions);
      g.normals = std::move(d.normals);
      g.uvs = std::move(d.uvs);
      g.indices = std::move(d.indices);
      return g;
    }
    auto pit = prim.attributes.find("POSITION");
    if (pit == prim.attributes.end()) return g;
    AccessorView pos(model, pit->second, file, "POSITION");
    if (pos.components() != 3) throw Error(file + ": POSITION must be a VEC3 accessor");
    const size_t nv = pos.count();
    if (nv > 3 * kMaxTriangles) throw Error(file + ": a primitive has more than " + std::to_string(3 * kMaxTriangles) + " vertices");
    g.positions.resize(3 * nv);
    for (size_t v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k) g.positions[3 * v + size_t(k)] = pos.get(v, k);
    read_attribute(prim, "NORMAL", 3, nv, g.normals);
    read_attribute(prim, "TEXCOORD_" + std::to_string(tex_coord), 2, nv, g.uvs);
    if (prim.indices >= 0) {
      AccessorView ind(model, prim.indices, file, "index");
      if (ind.components() != 1) throw Error(file + ": indices must be SCALAR");
      g.indices.resize(ind.count());
      for (size_t i = 0; i < ind.count(); ++i) {
        double v = ind.get(i, 0);
        if (!(v >= 0 && v < double(nv)))
          throw Error(file + ": index " + std::to_string(int64_t(v)) + " is out of range (" + std::to_string(nv) +
                      " vertices)");
        g.indices[i] = uint32_t(v);
      }
    } else {
      g.indices.resize(nv);
      for (size_t i = 0; i < nv; ++i) g.indices[i] = uint32_t(i);
    }
    return g;
  }

  // The element that the next triangles join: one per node (or per primitive) that has any.
  uint32_t element() {
    if (current_element < 0) {
      current_element = int32_t(mesh.element_names.size());
      mesh.element_names.push_back(current_name);
      report.element_paths.push_back(current_path);
    }
    return uint32_t(current_element);
  }

  void add_primitive(const tinygltf::Primitive& prim, const M4& world) {
    int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
      return;  // points and lines carry no surface
    const tinygltf::TextureInfo* info = base_color_info(prim.material);
    const UvTransform uvt = info ? uv_transform(*info) : UvTransform{};
    PrimitiveGeometry g = geometry_of(prim, uvt.tex_coord);
    if (g.from_draco) mode = TINYGLTF_MODE_TRIANGLES;  // Draco decodes to a triangle list
    const size_t nv = g.positions.size() / 3;
    if (nv == 0) return;

    std::vector<uint32_t> tri;
    const std::vector<uint32_t>& idx = g.indices;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      tri.assign(idx.begin(), idx.begin() + std::ptrdiff_t((idx.size() / 3) * 3));
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 2; i < idx.size(); ++i) {
        if (i % 2 == 0) tri.insert(tri.end(), {idx[i - 2], idx[i - 1], idx[i]});
        else tri.insert(tri.end(), {idx[i - 1], idx[i - 2], idx[i]});
      }
    } else {
      for (size_t i = 2; i < idx.size(); ++i) tri.insert(tri.end(), {idx[0], idx[i - 1], idx[i]});
    }
    if (tri.empty()) return;
    if (mesh.triangle_count() + tri.size() / 3 > kMaxTriangles)
      throw Error(file + ": the model has more than " + std::to_string(kMaxTriangles) + " triangles (after instancing)");

    const uint32_t base = uint32_t(mesh.vertex_count());
    // Normal matrix = inverse transpose of the upper 3x3; mirrored transforms flip the winding.
    double a[9] = {world[0], world[1], world[2], world[4], world[5], world[6], world[8], world[9], world[10]};
    double det = a[0] * (a[4] * a[8] - a[5] * a[7]) - a[3] * (a[1] * a[8] - a[2] * a[7]) + a[6] * (a[1] * a[5] - a[2] * a[4]);
    for (size_t v = 0; v < nv; ++v) {
      double x = g.positions[3 * v], y = g.positions[3 * v + 1], z = g.positions[3 * v + 2];
      for (int k = 0; k < 3; ++k)
        mesh.positions.push_back(float(world[k] * x + world[4 + k] * y + world[8 + k] * z + world[12 + k]));
    }
    if (!g.normals.empty() || !mesh.normals.empty()) {
      if (mesh.normals.size() < 3 * size_t(base)) mesh.normals.resize(3 * size_t(base), 0.f);
      if (!g.normals.empty()) {
        // cofactor matrix = det * inverse transpose, laid out so that n' = sum_j c[3*j + k] * n_j
        double c[9] = {a[4] * a[8] - a[5] * a[7], a[5] * a[6] - a[3] * a[8], a[3] * a[7] - a[4] * a[6],
                       a[2] * a[7] - a[1] * a[8], a[0] * a[8] - a[2] * a[6], a[1] * a[6] - a[0] * a[7],
                       a[1] * a[5] - a[2] * a[4], a[2] * a[3] - a[0] * a[5], a[0] * a[4] - a[1] * a[3]};
        for (size_t v = 0; v < nv; ++v) {
          const double* n = &g.normals[3 * v];
          double r[3];
          for (int k = 0; k < 3; ++k) r[k] = c[k] * n[0] + c[3 + k] * n[1] + c[6 + k] * n[2];
          double len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
          if (det < 0) len = -len;
          for (int k = 0; k < 3; ++k) mesh.normals.push_back(len != 0 && std::isfinite(len) ? float(r[k] / len) : 0.f);
        }
      } else {
        mesh.normals.resize(mesh.positions.size(), 0.f);
      }
    }
    if (!g.uvs.empty() || !mesh.uvs.empty()) {
      if (mesh.uvs.size() < 2 * size_t(base)) mesh.uvs.resize(2 * size_t(base), 0.f);
      if (!g.uvs.empty()) {
        for (size_t v = 0; v < nv; ++v) {
          double u = g.uvs[2 * v], w = g.uvs[2 * v + 1];
          if (!uvt.identity) {
            const double* m = uvt.m;
            const double u2 = m[0] * u + m[1] * w + m[2], w2 = m[3] * u + m[4] * w + m[5];
            u = u2, w = w2;
          }
          mesh.uvs.push_back(std::isfinite(u) ? float(u) : 0.f);
          mesh.uvs.push_back(std::isfinite(w) ? float(w) : 0.f);
        }
      } else {
        mesh.uvs.resize(2 * mesh.vertex_count(), 0.f);
      }
    }

    const uint32_t el = element();
    const uint32_t mat = material(prim.material);
    for (size_t t = 0; t < tri.size(); t += 3) {
      if (det < 0) std::swap(tri[t + 1], tri[t + 2]);
      for (int i = 0; i < 3; ++i) mesh.triangles.push_back(base + tri[t + size_t(i)]);
      mesh.element_ids.push_back(el);
      mesh.material_ids.push_back(mat);
    }
  }

  // `named_ancestor`: the name of the closest ancestor that has one, for a mesh whose node and mesh
  // are both unnamed (tools such as glTF Transform's quantizer add such child nodes).
  void visit(int node_index, const M4& parent, const std::string& parent_path, const std::string& named_ancestor,
             std::vector<bool>& on_path, size_t depth) {
    if (node_index < 0 || node_index >= int(model.nodes.size())) throw Error(file + ": a node index is out of range");
    if (on_path[size_t(node_index)]) throw Error(file + ": the node hierarchy has a cycle");
    if (depth > kMaxNodeDepth)
      throw Error(file + ": the node hierarchy is deeper than " + std::to_string(kMaxNodeDepth) + " levels");
    // A node listed as the child of several parents is drawn once per path: bound the expansion.
    if (++node_visits > std::max<size_t>(100000, 16 * model.nodes.size()))
      throw Error(file + ": the node hierarchy reaches " + std::to_string(node_visits) +
                  " node instances (nodes are shared between parents)");
    on_path[size_t(node_index)] = true;
    const tinygltf::Node& node = model.nodes[size_t(node_index)];
    M4 world = multiply(parent, node_matrix(node));
    const std::string segment = !node.name.empty() ? node.name : "node_" + std::to_string(node_index);
    const std::string path = parent_path.empty() ? segment : parent_path + "/" + segment;
    if (node.mesh >= 0) {
      if (node.mesh >= int(model.meshes.size())) throw Error(file + ": a node refers to a missing mesh");
      const tinygltf::Mesh& gm = model.meshes[size_t(node.mesh)];
      const std::string base = !node.name.empty() ? node.name
                               : !gm.name.empty() ? gm.name
                               : !named_ancestor.empty() ? named_ancestor
                                                         : "node_" + std::to_string(node_index);
      current_element = -1;
      current_name = base;
      current_path = path;
      for (size_t p = 0; p < gm.primitives.size(); ++p) {
        if (options.elements == ElementMode::primitive) {
          current_element = -1;
          current_name = gm.primitives.size() > 1 ? base + "/" + std::to_string(p) : base;
        }
        add_primitive(gm.primitives[p], world);
      }
      current_element = -1;
    }
    for (int c : node.children) visit(c, world, path, node.name.empty() ? named_ancestor : node.name, on_path, depth + 1);
    on_path[size_t(node_index)] = false;
  }
};

// Extensions a file may require that Formwerk reads (geometry) or may ignore (appearance only).
bool supported_required_extension(const std::string& ext) {
  static const char* const kSupported[] = {
      "KHR_mesh_quantization", "KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_texture_transform",
      "KHR_materials_unlit", "KHR_materials_pbrSpecularGlossiness", "KHR_materials_emissive_strength",
      "KHR_materials_ior", "KHR_materials_specular", "KHR_materials_transmission", "KHR_materials_volume",
      "KHR_materials_clearcoat", "KHR_materials_sheen", "KHR_materials_variants", "EXT_texture_webp",
      "KHR_texture_basisu", "MSFT_texture_dds"};
  for (const char* s : kSupported)
    if (ext == s) return true;
  return false;
}

}  // namespace

Mesh read_gltf(const uint8_t* data, size_t size, const std::string& filename, bool binary,
               const ReadOptions& options, ReadReport* report_out) {
  if (size > 0xffffffffu) throw Error(filename + ": the file is too large");
  // Checks what tinygltf trusts (buffer views inside their buffers, GLB chunk sizes) and makes
  // meshopt fallback buffers loadable; the bytes come back rewritten when needed.
  const detail::PreparedGltf prepared = detail::prepare_gltf(data, size, filename, binary);
  if (!prepared.bytes.empty()) {
    data = prepared.bytes.data();
    size = prepared.bytes.size();
  }
  ReadContext ctx;
  ctx.options = &options;
  ctx.file = filename;
  ctx.fallback_buffers = &prepared.fallback_buffers;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(load_image, &ctx);
  loader.SetStoreOriginalJSONForExtrasAndExtensions(false);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{fs_file_exists, fs_expand, fs_read, fs_write, &ctx});
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    if (binary) ok = loader.LoadBinaryFromMemory(&model, &err, &warn, data, unsigned(size), "");
    else ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(data), unsigned(size), "");
  } catch (const std::bad_alloc&) {
    throw Error(filename + ": invalid glTF: it claims more memory than is available");
  } catch (const std::exception& e) {
    throw Error(filename + ": invalid glTF: " + e.what());
  }
  if (!ctx.image_error.empty()) throw Error(filename + ": " + ctx.image_error);
  if (!ok) {
    std::string msg = trimmed_lines(err.empty() ? warn : err);
    throw Error(filename + ": invalid glTF: " + (msg.empty() ? "unknown error" : msg));
  }
  for (const std::string& ext : model.extensionsRequired)
    if (!supported_required_extension(ext))
      throw Error(filename + ": glTF requires extension " + ext + ", which Formwerk does not support");
  detail::decode_meshopt_buffer_views(model, filename);

  ReadReport report;
  report.warnings = std::move(ctx.warnings);
  if (!warn.empty()) {
    // tinygltf's warnings: missing external images and the like.
    std::string w = trimmed_lines(warn);
    if (!w.empty()) report.warnings.push_back(w);
  }
  Reader r{model, filename, options, report, {}, {}, {}, 0, -1, {}, {}};
  std::vector<bool> on_path(model.nodes.size(), false);
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    int scene = model.defaultScene >= 0 && model.defaultScene < int(model.scenes.size()) ? model.defaultScene : 0;
    roots = model.scenes[size_t(scene)].nodes;
  } else {
    // No scene: every node that is nobody's child is a root.
    std::vector<bool> is_child(model.nodes.size(), false);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && c < int(is_child.size())) is_child[size_t(c)] = true;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(int(i));
  }
  for (int n : roots) r.visit(n, identity_matrix(), "", "", on_path, 0);
  if (r.mesh.triangles.empty()) throw Error(filename + ": the glTF file contains no triangles");
  // Element names must be unique for the user to tell them apart.
  std::map<std::string, int> seen;
  for (std::string& n : r.mesh.element_names) {
    int k = seen[n]++;
    if (k > 0) n += "#" + std::to_string(k);
  }
  check_consistent(r.mesh);
  if (report_out) *report_out = std::move(report);
  return r.mesh;
}

namespace {

// Adds the mesh to the model (buffer 0): its textures, materials, one mesh and node per element.
// Returns the element nodes.
// PNG encoding of a texture, with a small cache of the most recent encodings keyed by the pixels'
// content (two independent 64-bit hashes, dimensions and name), so that the same texture written
// into several files is encoded once. Thread-safe.
std::shared_ptr<const std::vector<unsigned char>> png_of(const Texture& t) {
  struct Entry {
    uint64_t h1, h2;
    int w, h;
    std::string name;
    std::shared_ptr<const std::vector<unsigned char>> png;
  };
  static std::mutex lock;
  static std::vector<Entry> cache;  // most recent last
  constexpr size_t kEntries = 16;
  uint64_t h1 = 1469598103934665603ull, h2 = 0x9e3779b97f4a7c15ull;
  for (const uint8_t b : t.rgba) {
    h1 = (h1 ^ b) * 1099511628211ull;                 // FNV-1a
    h2 = (h2 ^ b) * 0xff51afd7ed558ccdull + (h2 >> 29);  // a multiply-xorshift mix
  }
  {
    std::lock_guard<std::mutex> g(lock);
    for (const Entry& e : cache)
      if (e.h1 == h1 && e.h2 == h2 && e.w == t.width && e.h == t.height && e.name == t.name) return e.png;
  }
  auto png = std::make_shared<std::vector<unsigned char>>();
  stbi_write_png_to_func(
      [](void* ctx, void* d, int n) {
        auto* v = static_cast<std::vector<unsigned char>*>(ctx);
        v->insert(v->end(), static_cast<unsigned char*>(d), static_cast<unsigned char*>(d) + n);
      },
      png.get(), t.width, t.height, 4, t.rgba.data(), t.width * 4);
  std::lock_guard<std::mutex> g(lock);
  cache.push_back({h1, h2, t.width, t.height, t.name, png});
  if (cache.size() > kEntries) cache.erase(cache.begin());
  return png;
}

std::vector<int> add_mesh(tinygltf::Model& model, const Mesh& mesh) {
  if (model.buffers.empty()) model.buffers.emplace_back();
  std::vector<unsigned char>& buf = model.buffers[0].data;
  const int texture_base = int(model.textures.size());
  const int material_base = int(model.materials.size());
  std::vector<int> nodes;
  auto align4 = [&]() {
    while (buf.size() % 4) buf.push_back(0);
  };
  auto add_view = [&](const void* p, size_t bytes, int target) -> int {
    align4();
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = buf.size();
    bv.byteLength = bytes;
    bv.target = target;
    const unsigned char* c = static_cast<const unsigned char*>(p);
    buf.insert(buf.end(), c, c + bytes);
    model.bufferViews.push_back(bv);
    return int(model.bufferViews.size() - 1);
  };
  auto add_accessor = [&](int view, int ctype, int type, size_t count) -> int {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = ctype;
    a.type = type;
    a.count = count;
    model.accessors.push_back(a);
    return int(model.accessors.size() - 1);
  };

  // Textures as embedded PNG images (encoded in parallel; a texture already encoded for a recent
  // file, e.g. a LoD level that is also part of a chain, is not encoded again).
  std::vector<std::shared_ptr<const std::vector<unsigned char>>> pngs(mesh.textures.size());
  parallel_for(mesh.textures.size(), [&](size_t i) { pngs[i] = png_of(mesh.textures[i]); });
  for (size_t i = 0; i < mesh.textures.size(); ++i) {
    const Texture& t = mesh.textures[i];
    tinygltf::Image img;
    img.name = t.name;
    img.mimeType = "image/png";
    img.bufferView = add_view(pngs[i]->data(), pngs[i]->size(), 0);
    model.images.push_back(img);
    tinygltf::Texture tex;
    tex.source = int(model.images.size() - 1);
    model.textures.push_back(tex);
  }
  std::vector<Material> mats = mesh.materials;
  if (mats.empty()) mats.push_back(Material{"default"});
  for (const Material& m : mats) {
    tinygltf::Material gm;
    gm.name = m.name;
    gm.pbrMetallicRoughness.baseColorFactor = {m.base_color[0], m.base_color[1], m.base_color[2], m.base_color[3]};
    gm.pbrMetallicRoughness.metallicFactor = 0.0;
    gm.pbrMetallicRoughness.roughnessFactor = 0.8;
    if (m.base_color_texture >= 0) gm.pbrMetallicRoughness.baseColorTexture.index = texture_base + m.base_color_texture;
    if (m.alpha_mask) {
      gm.alphaMode = "MASK";
      gm.alphaCutoff = m.alpha_cutoff;
    }
    gm.doubleSided = m.double_sided;
    model.materials.push_back(gm);
  }

  const size_t ne = std::max<size_t>(1, mesh.element_names.size());
  std::vector<std::vector<uint32_t>> tris_of(ne);
  for (size_t t = 0; t < mesh.triangle_count(); ++t) tris_of[mesh.element_of(t)].push_back(uint32_t(t));
  for (size_t e = 0; e < ne; ++e) {
    if (tris_of[e].empty()) continue;
    // Compact vertices of this element.
    std::map<uint32_t, uint32_t> local;
    std::vector<float> pos, nor, uv;
    std::map<uint32_t, std::vector<uint32_t>> by_material;
    for (uint32_t t : tris_of[e]) {
      for (int i = 0; i < 3; ++i) {
        uint32_t v = mesh.triangles[3 * t + i];
        auto [it, inserted] = local.emplace(v, uint32_t(local.size()));
        if (inserted) {
          for (int k = 0; k < 3; ++k) pos.push_back(mesh.positions[3 * v + k]);
          if (!mesh.normals.empty())
            for (int k = 0; k < 3; ++k) nor.push_back(mesh.normals[3 * v + k]);
          if (!mesh.uvs.empty())
            for (int k = 0; k < 2; ++k) uv.push_back(mesh.uvs[2 * v + k]);
        }
        by_material[mesh.material_of(t)].push_back(it->second);
      }
    }
    const size_t nv = pos.size() / 3;
    int pa = add_accessor(add_view(pos.data(), pos.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                          TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv);
    std::vector<double> mn(3, 1e300), mx(3, -1e300);
    for (size_t v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k) {
        mn[k] = std::min(mn[k], double(pos[3 * v + k]));
        mx[k] = std::max(mx[k], double(pos[3 * v + k]));
      }
    model.accessors[pa].minValues = mn;
    model.accessors[pa].maxValues = mx;
    int na = -1, ta = -1;
    if (!nor.empty())
      na = add_accessor(add_view(nor.data(), nor.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                        TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv);
    if (!uv.empty())
      ta = add_accessor(add_view(uv.data(), uv.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                        TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, nv);
    tinygltf::Mesh gm;
    gm.name = e < mesh.element_names.size() ? mesh.element_names[e] : "mesh";
    for (auto& [mat, idx] : by_material) {
      tinygltf::Primitive prim;
      prim.mode = TINYGLTF_MODE_TRIANGLES;
      prim.attributes["POSITION"] = pa;
      if (na >= 0) prim.attributes["NORMAL"] = na;
      if (ta >= 0) prim.attributes["TEXCOORD_0"] = ta;
      prim.indices = add_accessor(add_view(idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, idx.size());
      prim.material = material_base + int(mat);
      gm.primitives.push_back(prim);
    }
    model.meshes.push_back(gm);
    tinygltf::Node node;
    node.name = gm.name;
    node.mesh = int(model.meshes.size() - 1);
    model.nodes.push_back(node);
    nodes.push_back(int(model.nodes.size() - 1));
  }
  align4();
  return nodes;
}

std::vector<uint8_t> serialize(tinygltf::Model& model, bool binary) {
  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  // For .gltf the buffer becomes a base64 data URI.
  if (!writer.WriteGltfSceneToStream(&model, out, !binary, binary)) throw Error("glTF export failed");
  // A string stream that cannot grow stops writing instead of throwing: check that all of it came
  // out (for GLB, the length its header declares).
  if (!out) throw Error("glTF export failed: out of memory (the model is too large)");
  std::string s = out.str();
  if (binary) {
    uint32_t declared = 0;
    if (s.size() >= 12) std::memcpy(&declared, s.data() + 8, 4);
    if (s.size() < 12 || declared != s.size())
      throw Error("GLB export failed: " + std::to_string(s.size()) + " bytes written of " + std::to_string(declared) +
                  " (out of memory?)");
  }
  return std::vector<uint8_t>(s.begin(), s.end());
}

tinygltf::Model new_model() {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "Formwerk";
  return model;
}

}  // namespace

std::vector<uint8_t> write_gltf(const Mesh& mesh, bool binary) {
  tinygltf::Model model = new_model();
  tinygltf::Scene scene;
  scene.nodes = add_mesh(model, mesh);
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  return serialize(model, binary);
}

std::vector<uint8_t> write_glb_lod_chain(const std::vector<Mesh>& levels, const std::vector<double>& coverage) {
  if (levels.empty()) throw Error("a level-of-detail chain needs at least one level");
  if (coverage.size() != levels.size()) throw Error("a level-of-detail chain needs one screen coverage per level");
  for (size_t i = 0; i < coverage.size(); ++i)
    if (!(coverage[i] >= 0 && coverage[i] <= 1) || (i > 0 && coverage[i] > coverage[i - 1]))
      throw Error("screen coverages must lie in [0, 1] and decrease from the finest level");
  tinygltf::Model model = new_model();
  std::vector<int> level_nodes;
  for (size_t i = 0; i < levels.size(); ++i) {
    check_consistent(levels[i]);
    if (levels[i].triangles.empty()) throw Error("level " + std::to_string(i + 1) + " of the chain is empty");
    std::vector<int> children = add_mesh(model, levels[i]);
    tinygltf::Node parent;
    parent.name = "lod" + std::to_string(i + 1);
    parent.children = children;
    model.nodes.push_back(parent);
    level_nodes.push_back(int(model.nodes.size() - 1));
  }
  // MSFT_lod: the finest level's node lists the coarser ones; the screen-coverage hints sit in
  // its extras (one value per level, finest first).
  tinygltf::Node& root = model.nodes[size_t(level_nodes[0])];
  if (level_nodes.size() > 1) {
    tinygltf::Value::Array ids;
    for (size_t i = 1; i < level_nodes.size(); ++i) ids.emplace_back(level_nodes[i]);
    tinygltf::Value::Object ext;
    ext["ids"] = tinygltf::Value(ids);
    root.extensions["MSFT_lod"] = tinygltf::Value(ext);
    model.extensionsUsed.push_back("MSFT_lod");
  }
  tinygltf::Value::Array cov;
  for (double c : coverage) cov.emplace_back(c);
  tinygltf::Value::Object extras;
  extras["MSFT_screencoverage"] = tinygltf::Value(cov);
  root.extras = tinygltf::Value(extras);
  tinygltf::Scene scene;
  scene.nodes = {level_nodes[0]};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  return serialize(model, true);
}

}  // namespace formwerk
