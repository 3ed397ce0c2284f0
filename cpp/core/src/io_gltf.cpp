// glTF 2.0 / GLB reader and writer through tinygltf. Reading: every mesh primitive reached from the
// scene's node hierarchy becomes an element (node name, plus "/<primitive>" when a mesh has several),
// with the node's world transform applied. Materials keep base colour, base-colour texture (decoded to
// RGBA8) and alpha mode; images are decoded by stb_image.
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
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

#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>

#include "formwerk/core/io.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/transform.h"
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

// Bounds-checked access to accessor data as doubles (normalised integers mapped to [0,1] / [-1,1]).
class AccessorView {
 public:
  AccessorView(const tinygltf::Model& model, int index, const std::string& file, const char* what) {
    auto fail = [&](const std::string& m) { throw Error(file + ": " + what + " accessor " + std::to_string(index) + " " + m); };
    if (index < 0 || index >= int(model.accessors.size())) fail("does not exist");
    const tinygltf::Accessor& a = model.accessors[index];
    if (a.sparse.isSparse) fail("is sparse, which Formwerk does not support");
    count_ = a.count;
    comps_ = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    csize_ = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    if (comps_ <= 0 || csize_ <= 0) fail("has an invalid type");
    ctype_ = a.componentType;
    normalized_ = a.normalized;
    if (a.bufferView < 0) {
      zero_ = true;  // all zeros per spec
      return;
    }
    if (a.bufferView >= int(model.bufferViews.size())) fail("refers to a missing buffer view");
    const tinygltf::BufferView& bv = model.bufferViews[a.bufferView];
    if (bv.buffer < 0 || bv.buffer >= int(model.buffers.size())) fail("refers to a missing buffer");
    const auto& buf = model.buffers[bv.buffer].data;
    size_t elem = size_t(comps_) * size_t(csize_);
    stride_ = bv.byteStride ? bv.byteStride : elem;
    size_t start = bv.byteOffset + a.byteOffset;
    if (bv.byteOffset + bv.byteLength > buf.size()) fail("has a buffer view beyond its buffer");
    if (count_ > 0 && (start + stride_ * (count_ - 1) + elem > bv.byteOffset + bv.byteLength))
      fail("reads beyond its buffer view");
    data_ = buf.data() + start;
  }
  size_t count() const { return count_; }
  int components() const { return comps_; }
  double get(size_t i, int c) const {
    if (zero_) return 0;
    const unsigned char* p = data_ + i * stride_ + size_t(c) * size_t(csize_);
    switch (ctype_) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
      case TINYGLTF_COMPONENT_TYPE_DOUBLE: { double v; std::memcpy(&v, p, 8); return v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: { uint8_t v = *p; return normalized_ ? v / 255.0 : v; }
      case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v; std::memcpy(&v, p, 1); return normalized_ ? std::max(v / 127.0, -1.0) : v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return normalized_ ? v / 65535.0 : v; }
      case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return normalized_ ? std::max(v / 32767.0, -1.0) : v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return v; }
      case TINYGLTF_COMPONENT_TYPE_INT: { int32_t v; std::memcpy(&v, p, 4); return v; }
    }
    return 0;
  }

 private:
  const unsigned char* data_ = nullptr;
  size_t count_ = 0, stride_ = 0;
  int comps_ = 0, csize_ = 0, ctype_ = 0;
  bool normalized_ = false, zero_ = false;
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

// Images that fail to decode (or external files that are missing) are dropped with the texture,
// not fatal: the geometry is still useful.
bool load_image_tolerant(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                         const unsigned char* bytes, int size, void*) {
  int w = 0, h = 0, comp = 0;
  unsigned char* px = stbi_load_from_memory(bytes, size, &w, &h, &comp, 4);
  if (!px) return true;
  image->width = w;
  image->height = h;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image.assign(px, px + size_t(w) * h * 4);
  stbi_image_free(px);
  return true;
}

struct Reader {
  const tinygltf::Model& model;
  const std::string& file;
  Mesh mesh;
  std::map<int, uint32_t> material_index;  // glTF material -> Mesh material
  std::vector<int> texture_of_image;
  int depth_guard = 0;

  uint32_t material(int m) {
    auto it = material_index.find(m);
    if (it != material_index.end()) return it->second;
    Material out;
    if (m >= 0 && m < int(model.materials.size())) {
      const tinygltf::Material& gm = model.materials[m];
      out.name = gm.name.empty() ? "material_" + std::to_string(m) : gm.name;
      const auto& f = gm.pbrMetallicRoughness.baseColorFactor;
      for (int k = 0; k < 4 && k < int(f.size()); ++k) out.base_color[k] = float(f[k]);
      out.alpha_mask = gm.alphaMode == "MASK";
      out.alpha_cutoff = float(gm.alphaCutoff);
      out.double_sided = gm.doubleSided;
      int tex = gm.pbrMetallicRoughness.baseColorTexture.index;
      if (tex >= 0 && tex < int(model.textures.size())) {
        int src = model.textures[tex].source;
        if (src >= 0 && src < int(model.images.size())) {
          if (texture_of_image.empty()) texture_of_image.assign(model.images.size(), -2);
          if (texture_of_image[src] == -2) {
            Texture t = convert_image(model.images[src], src);
            texture_of_image[src] = t.rgba.empty() ? -1 : int(mesh.textures.size());
            if (!t.rgba.empty()) mesh.textures.push_back(std::move(t));
          }
          out.base_color_texture = texture_of_image[src];
        }
      }
    } else {
      out.name = "default";
    }
    uint32_t id = uint32_t(mesh.materials.size());
    mesh.materials.push_back(out);
    material_index.emplace(m, id);
    return id;
  }

  void add_primitive(const tinygltf::Primitive& prim, const M4& world, const std::string& element_name) {
    int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
      return;  // points and lines carry no surface
    auto pit = prim.attributes.find("POSITION");
    if (pit == prim.attributes.end()) return;
    AccessorView pos(model, pit->second, file, "POSITION");
    if (pos.components() != 3) throw Error(file + ": POSITION must be a VEC3 accessor");
    const size_t nv = pos.count();
    const uint32_t base = uint32_t(mesh.vertex_count());

    // Normal matrix = inverse transpose of the upper 3x3; mirrored transforms flip the winding.
    double a[9] = {world[0], world[1], world[2], world[4], world[5], world[6], world[8], world[9], world[10]};
    double det = a[0] * (a[4] * a[8] - a[5] * a[7]) - a[3] * (a[1] * a[8] - a[2] * a[7]) + a[6] * (a[1] * a[5] - a[2] * a[4]);
    for (size_t v = 0; v < nv; ++v) {
      double x = pos.get(v, 0), y = pos.get(v, 1), z = pos.get(v, 2);
      for (int k = 0; k < 3; ++k)
        mesh.positions.push_back(float(world[k] * x + world[4 + k] * y + world[8 + k] * z + world[12 + k]));
    }
    auto nit = prim.attributes.find("NORMAL");
    bool has_normals = nit != prim.attributes.end();
    if (has_normals || !mesh.normals.empty()) {
      if (mesh.normals.size() < 3 * size_t(base)) mesh.normals.resize(3 * size_t(base), 0.f);
      if (has_normals) {
        AccessorView nor(model, nit->second, file, "NORMAL");
        if (nor.count() != nv || nor.components() != 3) throw Error(file + ": NORMAL does not match POSITION");
        // cofactor matrix = det * inverse transpose
        double c[9] = {a[4] * a[8] - a[5] * a[7], a[5] * a[6] - a[3] * a[8], a[3] * a[7] - a[4] * a[6],
                       a[2] * a[7] - a[1] * a[8], a[0] * a[8] - a[2] * a[6], a[1] * a[6] - a[0] * a[7],
                       a[1] * a[5] - a[2] * a[4], a[2] * a[3] - a[0] * a[5], a[0] * a[4] - a[1] * a[3]};
        // c is laid out so that n' = sum_j c[3*j + k] * n_j
        for (size_t v = 0; v < nv; ++v) {
          double n[3] = {nor.get(v, 0), nor.get(v, 1), nor.get(v, 2)};
          double r[3];
          for (int k = 0; k < 3; ++k) r[k] = c[k] * n[0] + c[3 + k] * n[1] + c[6 + k] * n[2];
          double len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
          if (det < 0) len = -len;
          for (int k = 0; k < 3; ++k) mesh.normals.push_back(len != 0 ? float(r[k] / len) : 0.f);
        }
      } else {
        mesh.normals.resize(mesh.positions.size(), 0.f);
      }
    }
    auto tit = prim.attributes.find("TEXCOORD_0");
    bool has_uv = tit != prim.attributes.end();
    if (has_uv || !mesh.uvs.empty()) {
      if (mesh.uvs.size() < 2 * size_t(base)) mesh.uvs.resize(2 * size_t(base), 0.f);
      if (has_uv) {
        AccessorView uv(model, tit->second, file, "TEXCOORD_0");
        if (uv.count() != nv || uv.components() != 2) throw Error(file + ": TEXCOORD_0 does not match POSITION");
        for (size_t v = 0; v < nv; ++v) {
          mesh.uvs.push_back(float(uv.get(v, 0)));
          mesh.uvs.push_back(float(uv.get(v, 1)));
        }
      } else {
        mesh.uvs.resize(2 * mesh.vertex_count(), 0.f);
      }
    }

    std::vector<uint32_t> idx;
    if (prim.indices >= 0) {
      AccessorView ind(model, prim.indices, file, "index");
      if (ind.components() != 1) throw Error(file + ": indices must be SCALAR");
      idx.resize(ind.count());
      for (size_t i = 0; i < ind.count(); ++i) {
        double v = ind.get(i, 0);
        if (!(v >= 0 && v < double(nv))) throw Error(file + ": index " + std::to_string(v) + " is out of range");
        idx[i] = uint32_t(v);
      }
    } else {
      idx.resize(nv);
      for (size_t i = 0; i < nv; ++i) idx[i] = uint32_t(i);
    }
    std::vector<uint32_t> tri;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      tri.assign(idx.begin(), idx.begin() + (idx.size() / 3) * 3);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 2; i < idx.size(); ++i) {
        if (i % 2 == 0) tri.insert(tri.end(), {idx[i - 2], idx[i - 1], idx[i]});
        else tri.insert(tri.end(), {idx[i - 1], idx[i - 2], idx[i]});
      }
    } else {
      for (size_t i = 2; i < idx.size(); ++i) tri.insert(tri.end(), {idx[0], idx[i - 1], idx[i]});
    }
    if (tri.empty()) return;
    uint32_t element = uint32_t(mesh.element_names.size());
    mesh.element_names.push_back(element_name);
    uint32_t mat = material(prim.material);
    for (size_t t = 0; t < tri.size(); t += 3) {
      if (det < 0) std::swap(tri[t + 1], tri[t + 2]);
      for (int i = 0; i < 3; ++i) mesh.triangles.push_back(base + tri[t + i]);
      mesh.element_ids.push_back(element);
      mesh.material_ids.push_back(mat);
    }
  }

  void visit(int node_index, const M4& parent, std::vector<bool>& on_path) {
    if (node_index < 0 || node_index >= int(model.nodes.size())) throw Error(file + ": a node index is out of range");
    if (on_path[node_index]) throw Error(file + ": the node hierarchy has a cycle");
    on_path[node_index] = true;
    const tinygltf::Node& node = model.nodes[node_index];
    M4 world = multiply(parent, node_matrix(node));
    if (node.mesh >= 0) {
      if (node.mesh >= int(model.meshes.size())) throw Error(file + ": a node refers to a missing mesh");
      const tinygltf::Mesh& gm = model.meshes[node.mesh];
      std::string base = !node.name.empty() ? node.name
                         : !gm.name.empty() ? gm.name
                                            : "node_" + std::to_string(node_index);
      for (size_t p = 0; p < gm.primitives.size(); ++p)
        add_primitive(gm.primitives[p], world, gm.primitives.size() > 1 ? base + "/" + std::to_string(p) : base);
    }
    for (int c : node.children) visit(c, world, on_path);
    on_path[node_index] = false;
  }
};

}  // namespace

Mesh read_gltf(const uint8_t* data, size_t size, const std::string& filename, bool binary,
               const std::string& base_dir) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(load_image_tolerant, nullptr);
  loader.SetStoreOriginalJSONForExtrasAndExtensions(false);
  tinygltf::Model model;
  std::string err, warn;
  bool ok;
  if (size > 0xffffffffu) throw Error(filename + ": the file is too large");
  if (binary) {
    if (size < 12 || std::memcmp(data, "glTF", 4) != 0) throw Error(filename + ": not a GLB file (missing 'glTF' magic)");
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn, data, unsigned(size), base_dir);
  } else {
    ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(data), unsigned(size), base_dir);
  }
  if (!ok) {
    std::string msg = err.empty() ? warn : err;
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    std::string hint;
    if (!binary && base_dir.empty() && msg.find("File") != std::string::npos)
      hint = " (a .gltf that refers to external files cannot be opened on its own: use .glb or embedded buffers)";
    throw Error(filename + ": invalid glTF: " + (msg.empty() ? "unknown error" : msg) + hint);
  }
  for (const std::string& ext : model.extensionsRequired)
    // Quantized attributes are read through normalised integer accessors; the others only add
    // appearance that Formwerk ignores.
    if (ext != "KHR_materials_unlit" && ext != "KHR_texture_transform" && ext != "KHR_mesh_quantization")
      throw Error(filename + ": glTF requires extension " + ext + ", which Formwerk does not support");

  Reader r{model, filename, {}, {}, {}, 0};
  std::vector<bool> on_path(model.nodes.size(), false);
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    int scene = model.defaultScene >= 0 && model.defaultScene < int(model.scenes.size()) ? model.defaultScene : 0;
    roots = model.scenes[scene].nodes;
  } else {
    // No scene: every node that is nobody's child is a root.
    std::vector<bool> is_child(model.nodes.size(), false);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && c < int(is_child.size())) is_child[c] = true;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(int(i));
  }
  for (int n : roots) r.visit(n, identity_matrix(), on_path);
  if (r.mesh.triangles.empty()) throw Error(filename + ": the glTF file contains no triangles");
  // Element names must be unique for the user to tell them apart.
  std::map<std::string, int> seen;
  for (std::string& n : r.mesh.element_names) {
    int k = seen[n]++;
    if (k > 0) n += "#" + std::to_string(k);
  }
  check_consistent(r.mesh);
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
  std::string s = out.str();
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
