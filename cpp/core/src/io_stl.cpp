// STL reader (ascii and binary) and binary writer. STL is a triangle soup: identical corner
// positions are merged so that topology (closedness, manifoldness) is visible to later stages.
#include <cmath>
#include <cstring>
#include <map>
#include <unordered_map>

#include "formwerk/core/io.h"
#include "text_scanner.h"

namespace formwerk {

namespace {
struct PosKey {
  float x, y, z;
  bool operator==(const PosKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PosHash {
  size_t operator()(const PosKey& k) const {
    uint32_t a, b, c;
    std::memcpy(&a, &k.x, 4);
    std::memcpy(&b, &k.y, 4);
    std::memcpy(&c, &k.z, 4);
    return size_t(a) * 73856093u ^ size_t(b) * 19349663u ^ size_t(c) * 83492791u;
  }
};

class SoupBuilder {
 public:
  explicit SoupBuilder(Mesh& m) : m_(m) {}
  void corner(float x, float y, float z) {
    if (x == 0.f) x = 0.f;  // -0 and +0 are one position
    if (y == 0.f) y = 0.f;
    if (z == 0.f) z = 0.f;
    PosKey k{x, y, z};
    auto it = index_.find(k);
    if (it == index_.end()) {
      it = index_.emplace(k, uint32_t(m_.positions.size() / 3)).first;
      m_.positions.insert(m_.positions.end(), {x, y, z});
    }
    m_.triangles.push_back(it->second);
  }

 private:
  Mesh& m_;
  std::unordered_map<PosKey, uint32_t, PosHash> index_;
};

Mesh read_stl_binary(const uint8_t* data, const std::string& filename) {
  uint32_t n;
  std::memcpy(&n, data + 80, 4);
  Mesh mesh;
  mesh.triangles.reserve(size_t(n) * 3);
  SoupBuilder soup(mesh);
  for (uint32_t t = 0; t < n; ++t) {
    const uint8_t* rec = data + 84 + size_t(t) * 50;
    float v[12];
    std::memcpy(v, rec, 48);
    for (int i = 0; i < 3; ++i) soup.corner(v[3 + 3 * i], v[4 + 3 * i], v[5 + 3 * i]);
  }
  (void)filename;
  return mesh;
}

Mesh read_stl_ascii(const uint8_t* data, size_t size, const std::string& filename) {
  detail::TextScanner s(data, size, filename);
  Mesh mesh;
  SoupBuilder soup(mesh);
  s.skip_space();
  if (s.token() != "solid") s.fail("an ASCII STL file must start with 'solid'");
  s.next_line();
  int corners = 0;
  bool ended = false;
  while (!s.at_end()) {
    s.skip_space();
    std::string kw = s.token();
    if (kw.empty()) break;
    if (kw == "vertex") {
      float x = float(s.number("a vertex coordinate"));
      float y = float(s.number("a vertex coordinate"));
      float z = float(s.number("a vertex coordinate"));
      soup.corner(x, y, z);
      ++corners;
    } else if (kw == "endloop") {
      if (corners != 3) s.fail("an STL facet must have exactly 3 vertices");
      corners = 0;
    } else if (kw == "facet" || kw == "outer" || kw == "endfacet") {
    } else if (kw == "endsolid") {
      ended = true;
    } else if (kw == "solid") {
      ended = false;  // several solids in one file
    } else {
      s.fail("unexpected STL keyword '" + kw + "'");
    }
    s.next_line();
  }
  if (corners != 0) s.fail("the last STL facet is incomplete");
  if (!ended && mesh.triangles.empty()) s.fail("the ASCII STL file has no 'endsolid'");
  return mesh;
}
}  // namespace

Mesh read_stl(const uint8_t* data, size_t size, const std::string& filename) {
  Mesh mesh;
  bool binary_size_matches = false;
  if (size >= 84) {
    uint32_t n;
    std::memcpy(&n, data + 80, 4);
    binary_size_matches = uint64_t(84) + uint64_t(n) * 50 == size;
  }
  bool starts_solid = size >= 5 && std::memcmp(data, "solid", 5) == 0;
  if (binary_size_matches) mesh = read_stl_binary(data, filename);
  else if (starts_solid) mesh = read_stl_ascii(data, size, filename);
  else if (size < 84) throw Error(filename + ": the file is too short to be an STL file");
  else throw Error(filename + ": not a valid STL file (binary size does not match its triangle count "
                   "and it does not start with 'solid')");
  if (mesh.triangles.empty()) throw Error(filename + ": the STL file contains no triangles");
  detail::default_elements(mesh, filename);
  check_consistent(mesh);
  return mesh;
}

std::vector<uint8_t> write_stl(const Mesh& mesh) {
  const size_t nt = mesh.triangle_count();
  if (nt > 0xffffffffu) throw Error("too many triangles for STL");
  std::vector<uint8_t> out(84 + nt * 50, 0);
  const char header[] = "Formwerk binary STL";
  std::memcpy(out.data(), header, sizeof(header) - 1);
  uint32_t n32 = uint32_t(nt);
  std::memcpy(out.data() + 80, &n32, 4);
  for (size_t t = 0; t < nt; ++t) {
    float p[3][3];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) p[i][k] = mesh.positions[3 * mesh.triangles[3 * t + i] + k];
    float u[3], v[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = p[1][k] - p[0][k];
      v[k] = p[2][k] - p[0][k];
    }
    float nrm[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    float len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    if (len > 0)
      for (float& c : nrm) c /= len;
    uint8_t* rec = out.data() + 84 + t * 50;
    std::memcpy(rec, nrm, 12);
    std::memcpy(rec + 12, p, 36);
  }
  return out;
}

}  // namespace formwerk
