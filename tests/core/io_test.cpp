#include <cmath>
#include <cstring>

#include "formwerk/core/error.h"
#include "formwerk/core/io.h"
#include "formwerk/core/samples.h"
#include "test_util.h"

using namespace formwerk;
using namespace formwerk::test;

namespace {

// Two groups; the quad is triangulated as a fan; the second group uses negative indices.
const char* kObjWithGroups = R"(# two elements
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
g floor
f 1/1/1 2/2/1 3/3/1 4/4/1
o roof
v 0 0 1
v 1 0 1
v 0 1 1
f -3 -2 -1
)";

std::string base64(const std::vector<uint8_t>& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    uint32_t v = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
    for (int k = 3; k >= 0; --k) out += t[(v >> (6 * k)) & 63];
  }
  if (i + 1 == in.size()) {
    uint32_t v = in[i] << 16;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    uint32_t v = (in[i] << 16) | (in[i + 1] << 8);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// A glTF with one triangle used by two nodes: "moved" translated by (10, 0, 0); its child "child"
// scaled by -1 in x (mirrored, so the winding must flip to stay outward).
std::string gltf_with_transforms() {
  std::vector<uint8_t> buf(36 + 12);
  float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  uint32_t idx[3] = {0, 1, 2};
  std::memcpy(buf.data(), pos, 36);
  std::memcpy(buf.data() + 36, idx, 12);
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
  "nodes":[{"name":"moved","mesh":0,"translation":[10,0,0],"children":[1]},{"name":"child","mesh":0,"scale":[-1,1,1]}],
  "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
  "buffers":[{"byteLength":48,"uri":"data:application/octet-stream;base64,)" + base64(buf) + R"("}],
  "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":12}],
  "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
               {"bufferView":1,"componentType":5125,"count":3,"type":"SCALAR"}]})";
}

std::vector<uint8_t> binary_ply(bool big_endian) {
  std::string header = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\ncomment tetrahedron\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  std::vector<uint8_t> out(header.begin(), header.end());
  auto put = [&](const void* p, size_t n) {
    const uint8_t* b = static_cast<const uint8_t*>(p);
    std::vector<uint8_t> tmp(b, b + n);
    if (big_endian) std::reverse(tmp.begin(), tmp.end());
    out.insert(out.end(), tmp.begin(), tmp.end());
  };
  Mesh t = tetrahedron();
  for (float x : t.positions) put(&x, 4);
  for (size_t f = 0; f < 4; ++f) {
    out.push_back(3);
    for (int i = 0; i < 3; ++i) {
      int32_t v = int32_t(t.triangles[3 * f + i]);
      put(&v, 4);
    }
  }
  return out;
}

}  // namespace

TEST(Io, ObjGroupsBecomeNamedElements) {
  Mesh m = read_mesh(bytes(kObjWithGroups), "two.obj");
  EXPECT_EQ(m.triangle_count(), 3u);
  ASSERT_EQ(m.element_names.size(), 2u);
  EXPECT_EQ(m.element_names[0], "floor");
  EXPECT_EQ(m.element_names[1], "roof");
  EXPECT_EQ(m.element_ids, (std::vector<uint32_t>{0, 0, 1}));
  EXPECT_FALSE(m.uvs.empty());
  EXPECT_FALSE(m.normals.empty());
  // OBJ's v axis points up; Formwerk's v = 0 is the image top.
  EXPECT_FLOAT_EQ(m.uvs[1], 1.f);
}

TEST(Io, ObjRoundTripKeepsElementsAndGeometry) {
  Mesh m = read_mesh(bytes(kObjWithGroups), "two.obj");
  Mesh back = read_mesh(write_mesh(m, MeshFormat::obj), "back.obj");
  EXPECT_EQ(back.triangle_count(), m.triangle_count());
  EXPECT_EQ(back.element_names, m.element_names);
  EXPECT_TRUE(BoundsNear(bounds(back), bounds(m), 1e-6));
  ASSERT_EQ(back.uvs.size(), m.uvs.size());
  for (size_t i = 0; i < m.uvs.size(); ++i) EXPECT_NEAR(back.uvs[i], m.uvs[i], 1e-6);
}

TEST(Io, PlyAsciiAndBinaryReadTheSameMesh) {
  const char* ascii = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
                      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  Mesh a = read_mesh(bytes(ascii), "t.ply");
  Mesh le = read_mesh(binary_ply(false), "t.ply");
  Mesh be = read_mesh(binary_ply(true), "t.ply");
  for (const Mesh* m : {&a, &le, &be}) {
    EXPECT_EQ(m->positions, tetrahedron().positions);
    EXPECT_EQ(m->triangles, tetrahedron().triangles);
    EXPECT_TRUE(IsClosedManifold(*m));
  }
}

TEST(Io, PlySkipsUnknownElementsAndProperties) {
  const char* ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "property uchar red\nelement face 1\nproperty list uchar int vertex_indices\nproperty int flags\n"
                    "element edge 1\nproperty int a\nproperty int b\nend_header\n"
                    "0 0 0 255\n1 0 0 0\n0 1 0 9\n3 0 1 2 7\n0 1\n";
  Mesh m = read_mesh(bytes(ply), "x.ply");
  EXPECT_EQ(m.triangle_count(), 1u);
}

TEST(Io, PlyAndOffRoundTripThroughEveryWriter) {
  const char* off = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  Mesh from_off = read_mesh(bytes(off), "t.off");
  Mesh from_ply = read_mesh(binary_ply(false), "t.ply");
  for (const Mesh* m : {&from_off, &from_ply})
    for (MeshFormat f : {MeshFormat::glb, MeshFormat::gltf, MeshFormat::obj, MeshFormat::stl}) {
      const std::string name = std::string("back.") + format_name(f);
      Mesh back = read_mesh(write_mesh(*m, f), name);
      EXPECT_EQ(back.triangle_count(), 4u) << name;
      EXPECT_EQ(back.vertex_count(), 4u) << name;
      EXPECT_TRUE(BoundsNear(bounds(back), bounds(*m), 1e-7)) << name;
      EXPECT_TRUE(validate(back).oriented) << name;
    }
}

TEST(Io, StlAsciiBinaryRoundTripWeldsCorners) {
  Mesh t = tetrahedron();
  std::vector<uint8_t> bin = write_mesh(t, MeshFormat::stl);
  EXPECT_EQ(bin.size(), 84u + 4 * 50);
  Mesh back = read_mesh(bin, "t.stl");
  EXPECT_EQ(back.vertex_count(), 4u);  // 12 corners welded to 4 vertices
  EXPECT_TRUE(IsClosedManifold(back));
  std::string ascii = "solid t\n";
  for (size_t f = 0; f < 4; ++f) {
    ascii += "facet normal 0 0 0\n outer loop\n";
    for (int i = 0; i < 3; ++i) {
      uint32_t v = t.triangles[3 * f + i];
      ascii += "  vertex " + std::to_string(t.positions[3 * v]) + " " + std::to_string(t.positions[3 * v + 1]) + " " +
               std::to_string(t.positions[3 * v + 2]) + "\n";
    }
    ascii += " endloop\nendfacet\n";
  }
  ascii += "endsolid t\n";
  Mesh a = read_mesh(bytes(ascii), "t.stl");
  EXPECT_EQ(a.vertex_count(), 4u);
  EXPECT_EQ(a.triangle_count(), 4u);
  EXPECT_TRUE(IsClosedManifold(a));
}

TEST(Io, OffReadsPolygonsAndComments) {
  const char* off = "OFF\n# a square pyramid\n5 5 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n"
                    "4 0 3 2 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n";
  Mesh m = read_mesh(bytes(off), "p.off");
  EXPECT_EQ(m.vertex_count(), 5u);
  EXPECT_EQ(m.triangle_count(), 6u);
  EXPECT_TRUE(IsClosedManifold(m));
  EXPECT_TRUE(validate(m).oriented);
}

TEST(Io, GlbRoundTripKeepsElementsMaterialsAndTextures) {
  Mesh tree = make_sample("tree");
  std::vector<uint8_t> glb = write_mesh(tree, MeshFormat::glb);
  ASSERT_GE(glb.size(), 12u);
  EXPECT_EQ(std::memcmp(glb.data(), "glTF", 4), 0);
  Mesh back = read_mesh(glb, "tree.glb");
  EXPECT_EQ(back.triangle_count(), tree.triangle_count());
  EXPECT_EQ(back.element_names, tree.element_names);
  EXPECT_EQ(back.element_ids, tree.element_ids);
  ASSERT_EQ(back.textures.size(), 1u);
  EXPECT_EQ(back.textures[0].rgba, tree.textures[0].rgba);  // PNG is lossless
  bool any_mask = false;
  for (const Material& m : back.materials) any_mask |= m.alpha_mask && m.base_color_texture == 0;
  EXPECT_TRUE(any_mask);
  EXPECT_TRUE(BoundsNear(bounds(back), bounds(tree), 1e-6));
  // The .gltf flavour (data URIs) reads back the same.
  Mesh text = read_mesh(write_mesh(tree, MeshFormat::gltf), "tree.gltf");
  EXPECT_EQ(text.element_names, tree.element_names);
}

TEST(Io, LodChainUsesMsftLodWithScreenCoverage) {
  Mesh fine = make_sample("torus"), coarse = make_torus(1.f, 0.35f, 8, 4);
  std::vector<uint8_t> glb = write_glb_lod_chain({fine, coarse}, {0.4, 0.1});
  uint32_t json_len;
  std::memcpy(&json_len, glb.data() + 12, 4);
  const std::string json(reinterpret_cast<const char*>(glb.data()) + 20, json_len);
  EXPECT_NE(json.find("\"MSFT_lod\""), std::string::npos);
  EXPECT_NE(json.find("\"MSFT_screencoverage\""), std::string::npos);
  EXPECT_NE(json.find("\"extensionsUsed\""), std::string::npos);
  // A reader without the extension sees the finest level.
  Mesh back = read_mesh(glb, "chain.glb");
  EXPECT_EQ(back.triangle_count(), fine.triangle_count());
  EXPECT_THROW(write_glb_lod_chain({fine, coarse}, {0.1, 0.4}), Error);
  EXPECT_THROW(write_glb_lod_chain({}, {}), Error);
}

TEST(Io, GltfNodeTransformsAreApplied) {
  Mesh m = read_mesh(bytes(gltf_with_transforms()), "nodes.gltf");
  ASSERT_EQ(m.element_names, (std::vector<std::string>{"moved", "child"}));
  Bounds b = bounds(m);
  // "moved" spans x in [10, 11]; "child" = translate(10) * scale(-1): x in [9, 10].
  EXPECT_FLOAT_EQ(float(b.min[0]), 9.f);
  EXPECT_FLOAT_EQ(float(b.max[0]), 11.f);
  // Both triangles face +z: the mirrored one had its winding flipped.
  for (size_t t = 0; t < 2; ++t) {
    const float* p0 = &m.positions[3 * m.triangles[3 * t]];
    const float* p1 = &m.positions[3 * m.triangles[3 * t + 1]];
    const float* p2 = &m.positions[3 * m.triangles[3 * t + 2]];
    float nz = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
    EXPECT_GT(nz, 0.f) << "triangle " << t;
  }
}

TEST(Io, FilesWithoutElementsAreSplitIntoConnectedComponents) {
  // Two separate triangles, no groups: two elements named after the file.
  const char* obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\nf 1 2 3\nf 4 5 6\n";
  Mesh m = read_mesh(bytes(obj), "dir/pair.obj");
  EXPECT_EQ(m.element_names, (std::vector<std::string>{"pair_0", "pair_1"}));
  EXPECT_EQ(m.element_ids, (std::vector<uint32_t>{0, 1}));
  // A single piece keeps the plain file name; STL soups are welded first, so a closed solid is one.
  Mesh t = read_mesh(write_mesh(tetrahedron(), MeshFormat::stl), "solid.stl");
  EXPECT_EQ(t.element_names, (std::vector<std::string>{"solid"}));
  // Named groups are kept as they are, even when a group has several pieces.
  Mesh g = read_mesh(bytes(std::string("g both\n") + obj), "g.obj");
  EXPECT_EQ(g.element_names, (std::vector<std::string>{"both"}));
}

TEST(Io, FormatFromExtension) {
  EXPECT_EQ(format_from_filename("a/B.GLB"), MeshFormat::glb);
  EXPECT_EQ(format_from_filename("x.obj"), MeshFormat::obj);
  EXPECT_THROW(format_from_filename("x.fbx"), Error);
  EXPECT_THROW(format_from_filename("noext"), Error);
}

TEST(Io, EmptyFilesAreRejectedInEveryFormat) {
  for (const char* name : {"e.obj", "e.ply", "e.stl", "e.off", "e.gltf", "e.glb"}) EXPECT_TRUE(RejectsWithError("", name)) << name;
}

TEST(Io, MalformedObjGivesErrors) {
  EXPECT_TRUE(RejectsWithError("v 0 0 0\nv 1 0 0\nf 1 2 3\n", "a.obj"));  // index out of range
  EXPECT_TRUE(RejectsWithError("v 0 zero 0\n", "a.obj"));
  EXPECT_TRUE(RejectsWithError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "a.obj"));
  EXPECT_TRUE(RejectsWithError("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "a.obj"));
  EXPECT_TRUE(RejectsWithError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x 2 3\n", "a.obj"));
  EXPECT_TRUE(RejectsWithError("v 0 0 0\n# no faces\n", "a.obj"));
  EXPECT_TRUE(RejectsWithError(std::string("\x00\x01\x02garbage", 10), "a.obj"));
  EXPECT_TRUE(RejectsWithError("v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "a.obj"));  // overflow to inf
}

TEST(Io, MalformedPlyGivesErrors) {
  EXPECT_TRUE(RejectsWithError("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n0\n1\n2\n", "a.ply"));
  EXPECT_TRUE(RejectsWithError("ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
                               "property float z\nend_header\n0 0 0\n", "a.ply"));
  EXPECT_TRUE(RejectsWithError("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "a.ply"));
  EXPECT_TRUE(RejectsWithError("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                               "property float z\nend_header\n\x01\x02", "a.ply"));
  EXPECT_TRUE(RejectsWithError("ply\nformat ascii 1.0\nelement vertex 3\n", "a.ply"));  // no end_header
  EXPECT_TRUE(RejectsWithError("not a ply", "a.ply"));
  std::vector<uint8_t> truncated = binary_ply(false);
  truncated.resize(truncated.size() - 5);
  EXPECT_THROW(read_mesh(truncated, "t.ply"), Error);
}

// Found by fuzz_ply: a float list count of NaN was converted to an integer (undefined behaviour).
TEST(Io, PlyNanListCountIsRejected) {
  std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list float int vertex_indices\nend_header\n";
  std::vector<uint8_t> b(header.begin(), header.end());
  float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint8_t* vp = reinterpret_cast<const uint8_t*>(v);
  b.insert(b.end(), vp, vp + sizeof(v));
  float nan = std::nanf("");
  const uint8_t* np = reinterpret_cast<const uint8_t*>(&nan);
  b.insert(b.end(), np, np + 4);
  b.insert(b.end(), 12, 0);
  EXPECT_THROW(read_mesh(b, "nan.ply"), Error);
}

// Found by fuzz_ply: an element with no properties and a count of 9e18 looped for minutes.
TEST(Io, PlyHugeCountWithoutPropertiesIsQuick) {
  EXPECT_TRUE(RejectsWithError("ply\nformat ascii 1.0\nelement junk 9000000000000000000\nend_header\n", "a.ply"));
  EXPECT_TRUE(RejectsWithError("ply\nformat ascii 1.0\nelement junk 555555555555555555555\nend_header\n", "a.ply"));
}

TEST(Io, MalformedStlOffGltfGiveErrors) {
  EXPECT_TRUE(RejectsWithError("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n", "a.stl"));
  EXPECT_TRUE(RejectsWithError(std::string(84, '\0'), "a.stl"));  // binary, zero triangles
  EXPECT_TRUE(RejectsWithError(std::string(200, 'x'), "a.stl"));  // size does not match the count
  EXPECT_TRUE(RejectsWithError("OFF\n3 1 0\n0 0 0\n1 0 0\n", "a.off"));
  EXPECT_TRUE(RejectsWithError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "a.off"));
  EXPECT_TRUE(RejectsWithError("OFF\n99999999 1 0\n", "a.off"));
  EXPECT_TRUE(RejectsWithError("{\"asset\": ", "a.gltf"));
  EXPECT_TRUE(RejectsWithError(R"({"asset":{"version":"2.0"},"nodes":[{"mesh":3}],"scenes":[{"nodes":[0]}]})", "a.gltf"));
  EXPECT_TRUE(RejectsWithError("glTF garbage garbage garbage", "a.glb"));
  EXPECT_TRUE(RejectsWithError("not glb at all", "a.glb"));
  // An accessor that reads beyond its buffer.
  std::string g = gltf_with_transforms();
  size_t at = g.find("\"count\":3,\"type\":\"VEC3\"");
  ASSERT_NE(at, std::string::npos);
  g.replace(at, 9, "\"count\":300");
  EXPECT_TRUE(RejectsWithError(g, "over.gltf"));
}

TEST(Io, AtomicWriteLeavesNoTemporaryFile) {
  const std::string path = ::testing::TempDir() + "atomic.obj";
  write_mesh_file(tetrahedron(), path);
  Mesh back = read_mesh_file(path);
  EXPECT_EQ(back.triangle_count(), 4u);
  EXPECT_THROW(read_file_bytes(path + ".tmp-formwerk"), Error);
  EXPECT_THROW(write_mesh_file(tetrahedron(), ::testing::TempDir() + "no/such/dir/x.obj"), Error);
}
