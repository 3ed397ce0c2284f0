// PLY reader (ascii, binary little- and big-endian; Turk 1994). Reads vertex x/y/z, optional
// normals nx/ny/nz and texture coordinates (u/v, s/t, texture_u/texture_v), and face index lists;
// every other element and property is skipped. All counts are checked against the file size.
#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "formwerk/core/io.h"
#include "text_scanner.h"

namespace formwerk {

namespace {

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool parse_type(const std::string& t, PlyType& out) {
  if (t == "char" || t == "int8") out = PlyType::i8;
  else if (t == "uchar" || t == "uint8") out = PlyType::u8;
  else if (t == "short" || t == "int16") out = PlyType::i16;
  else if (t == "ushort" || t == "uint16") out = PlyType::u16;
  else if (t == "int" || t == "int32") out = PlyType::i32;
  else if (t == "uint" || t == "uint32") out = PlyType::u32;
  else if (t == "float" || t == "float32") out = PlyType::f32;
  else if (t == "double" || t == "float64") out = PlyType::f64;
  else return false;
  return true;
}

size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::i8: case PlyType::u8: return 1;
    case PlyType::i16: case PlyType::u16: return 2;
    case PlyType::i32: case PlyType::u32: case PlyType::f32: return 4;
    case PlyType::f64: return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::u8;
  PlyType type = PlyType::f32;
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> props;
};

class BinaryReader {
 public:
  BinaryReader(const uint8_t* p, const uint8_t* end, bool big_endian, const std::string& file)
      : p_(p), end_(end), big_(big_endian), file_(file) {}
  double read(PlyType t) {
    size_t n = type_size(t);
    if (size_t(end_ - p_) < n) throw Error(file_ + ": the binary PLY data ends early (truncated file?)");
    uint8_t b[8];
    std::memcpy(b, p_, n);
    p_ += n;
    if (big_) std::reverse(b, b + n);
    switch (t) {
      case PlyType::i8: { int8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::u8: return b[0];
      case PlyType::i16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::u16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::i32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::u32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::f32: { float v; std::memcpy(&v, b, 4); return v; }
      case PlyType::f64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }
  size_t remaining() const { return size_t(end_ - p_); }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
  bool big_;
  const std::string& file_;
};

}  // namespace

Mesh read_ply(const uint8_t* data, size_t size, const std::string& filename) {
  // --- header ---
  detail::TextScanner s(data, size, filename);
  if (s.token() != "ply") throw Error(filename + ": not a PLY file (missing 'ply' magic)");
  s.next_line();
  enum { ascii, le, be } format = ascii;
  bool have_format = false;
  std::vector<Element> elements;
  for (;;) {
    if (s.at_end()) throw Error(filename + ": the PLY header has no 'end_header'");
    std::string kw = s.token();
    if (kw == "format") {
      std::string f = s.token();
      if (f == "ascii") format = ascii;
      else if (f == "binary_little_endian") format = le;
      else if (f == "binary_big_endian") format = be;
      else s.fail("unknown PLY format '" + f + "'");
      have_format = true;
    } else if (kw == "element") {
      Element e;
      e.name = s.token();
      long long c = s.integer("an element count");
      if (c < 0) s.fail("negative element count");
      e.count = size_t(c);
      elements.push_back(e);
    } else if (kw == "property") {
      if (elements.empty()) s.fail("property before any element");
      Property p;
      std::string t = s.token();
      if (t == "list") {
        p.is_list = true;
        if (!parse_type(s.token(), p.count_type)) s.fail("unknown list count type");
        if (!parse_type(s.token(), p.type)) s.fail("unknown list item type");
      } else if (!parse_type(t, p.type)) {
        s.fail("unknown property type '" + t + "'");
      }
      p.name = s.token();
      elements.back().props.push_back(p);
    } else if (kw == "end_header") {
      s.next_line();
      break;
    } else if (kw == "comment" || kw == "obj_info" || kw.empty()) {
    } else {
      s.fail("unexpected PLY header line '" + kw + "'");
    }
    s.next_line();
  }
  if (!have_format) throw Error(filename + ": the PLY header has no format line");

  Mesh mesh;
  const uint8_t* body = reinterpret_cast<const uint8_t*>(s.pos());
  BinaryReader bin(body, data + size, format == be, filename);
  bool have_normals = false, have_uvs = false;

  for (const Element& e : elements) {
    // Each record takes at least one byte (binary) or two characters (ascii): a cheap guard
    // against counts that would allocate far more than the file could hold.
    size_t min_record = 0;
    for (const Property& p : e.props) min_record += p.is_list ? type_size(p.count_type) : type_size(p.type);
    if (format == ascii) min_record = 2 * e.props.size();
    size_t left = format == ascii ? size_t(data + size - reinterpret_cast<const uint8_t*>(s.pos())) : bin.remaining();
    if (min_record > 0 && e.count > left / min_record + 1)
      throw Error(filename + ": PLY element '" + e.name + "' claims " + std::to_string(e.count) +
                  " records, more than the file can hold");

    int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, iu = -1, iv = -1, iface = -1;
    for (size_t k = 0; k < e.props.size(); ++k) {
      const std::string& n = e.props[k].name;
      if (e.props[k].is_list) {
        if (n == "vertex_indices" || n == "vertex_index") iface = int(k);
        continue;
      }
      if (n == "x") ix = int(k);
      else if (n == "y") iy = int(k);
      else if (n == "z") iz = int(k);
      else if (n == "nx") inx = int(k);
      else if (n == "ny") iny = int(k);
      else if (n == "nz") inz = int(k);
      else if (n == "u" || n == "s" || n == "texture_u") iu = int(k);
      else if (n == "v" || n == "t" || n == "texture_v") iv = int(k);
    }
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    if (is_vertex) {
      if (ix < 0 || iy < 0 || iz < 0) throw Error(filename + ": PLY vertices lack x, y or z");
      have_normals = inx >= 0 && iny >= 0 && inz >= 0;
      have_uvs = iu >= 0 && iv >= 0;
      mesh.positions.reserve(3 * e.count);
    }
    if (is_face && iface < 0) throw Error(filename + ": PLY faces lack a vertex_indices list");

    // An element without properties has no data, whatever its count claims.
    if (e.props.empty()) continue;
    std::vector<double> scalar(e.props.size());
    std::vector<uint32_t> poly;
    for (size_t r = 0; r < e.count; ++r) {
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (p.is_list) {
          double cnt = format == ascii ? (s.skip_space(), double(s.integer("a list count"))) : bin.read(p.count_type);
          if (!(cnt >= 0 && cnt <= 1e6) || cnt != double(size_t(cnt))) throw Error(filename + ": PLY list length " + std::to_string(cnt) + " is invalid");
          if (is_face && int(k) == iface) poly.clear();
          for (size_t j = 0; j < size_t(cnt); ++j) {
            double x = format == ascii ? (s.skip_space(), s.number("a list item")) : bin.read(p.type);
            if (is_face && int(k) == iface) {
              if (!(x >= 0 && x < 4294967295.0) || x != double(uint64_t(x)))
                throw Error(filename + ": PLY face index " + std::to_string(x) + " is invalid");
              poly.push_back(uint32_t(x));
            }
          }
        } else {
          scalar[k] = format == ascii ? (s.skip_space(), s.number("a property value")) : bin.read(p.type);
        }
      }
      if (is_vertex) {
        mesh.positions.insert(mesh.positions.end(), {float(scalar[ix]), float(scalar[iy]), float(scalar[iz])});
        if (have_normals) mesh.normals.insert(mesh.normals.end(), {float(scalar[inx]), float(scalar[iny]), float(scalar[inz])});
        if (have_uvs) mesh.uvs.insert(mesh.uvs.end(), {float(scalar[iu]), 1.f - float(scalar[iv])});
      } else if (is_face) {
        if (poly.size() < 3) throw Error(filename + ": PLY face " + std::to_string(r) + " has fewer than 3 vertices");
        for (size_t i = 1; i + 1 < poly.size(); ++i) mesh.triangles.insert(mesh.triangles.end(), {poly[0], poly[i], poly[i + 1]});
      }
    }
  }
  if (mesh.triangles.empty()) throw Error(filename + ": the PLY file contains no faces");
  detail::default_elements(mesh, filename);
  check_consistent(mesh);
  return mesh;
}

}  // namespace formwerk
