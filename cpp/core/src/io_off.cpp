// OFF reader (Geomview object file format; also COFF/NOFF/STOFF variants' extra vertex data).
#include "formwerk/core/io.h"
#include "text_scanner.h"

namespace formwerk {

Mesh read_off(const uint8_t* data, size_t size, const std::string& filename) {
  detail::TextScanner s(data, size, filename);
  auto skip_comments = [&]() {
    for (;;) {
      s.skip_space();
      if (!s.at_end() && *s.pos() == '#') s.next_line();
      else break;
    }
  };
  skip_comments();
  std::string magic = s.token();
  bool has_normals = false, has_colors = false, has_uv = false;
  std::string head = magic;
  if (head.size() < 3 || head.substr(head.size() - 3) != "OFF") {
    throw Error(filename + ": not an OFF file (missing 'OFF' header)");
  }
  std::string prefix = head.substr(0, head.size() - 3);
  if (prefix.find("ST") != std::string::npos) has_uv = true;
  if (prefix.find('C') != std::string::npos) has_colors = true;
  if (prefix.find('N') != std::string::npos) has_normals = true;
  if (prefix.find('4') != std::string::npos || prefix.find('n') != std::string::npos)
    throw Error(filename + ": 4D and n-dimensional OFF variants are not supported");
  skip_comments();
  long long nv = s.integer("the vertex count");
  skip_comments();
  long long nf = s.integer("the face count");
  s.next_line();
  if (nv < 0 || nf < 0) throw Error(filename + ": negative counts in the OFF header");
  if (size_t(nv) > size / 6 + 1 || size_t(nf) > size / 8 + 1)
    throw Error(filename + ": the OFF header claims more vertices or faces than the file can hold");
  Mesh mesh;
  mesh.positions.reserve(size_t(nv) * 3);
  for (long long v = 0; v < nv; ++v) {
    skip_comments();
    for (int k = 0; k < 3; ++k) mesh.positions.push_back(float(s.number("a vertex coordinate")));
    if (has_normals)
      for (int k = 0; k < 3; ++k) mesh.normals.push_back(float(s.number("a normal component")));
    (void)has_colors;
    (void)has_uv;  // colours and texture coordinates after the position are skipped
    s.next_line();
  }
  for (long long f = 0; f < nf; ++f) {
    skip_comments();
    if (s.at_end()) s.fail("the OFF file ends before all " + std::to_string(nf) + " faces");
    long long n = s.integer("a face's vertex count");
    if (n < 3 || n > 1000000) s.fail("a face has an invalid vertex count " + std::to_string(n));
    std::vector<uint32_t> poly;
    for (long long i = 0; i < n; ++i) {
      long long idx = s.integer("a vertex index");
      if (idx < 0 || idx >= nv) s.fail("vertex index " + std::to_string(idx) + " is out of range");
      poly.push_back(uint32_t(idx));
    }
    for (size_t i = 1; i + 1 < poly.size(); ++i) mesh.triangles.insert(mesh.triangles.end(), {poly[0], poly[i], poly[i + 1]});
    s.next_line();  // optional face colour
  }
  if (mesh.triangles.empty()) throw Error(filename + ": the OFF file contains no faces");
  detail::default_elements(mesh, filename);
  check_consistent(mesh);
  return mesh;
}

}  // namespace formwerk
