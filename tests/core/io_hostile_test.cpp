// Hostile and unusual glTF/GLB input: every case is a regression test for a crash, a read outside
// the file's folder, or a misleading message that real or mutated files caused. Each must end in
// formwerk::Error with a message that names the problem.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "formwerk/core/error.h"
#include "formwerk/core/io.h"
#include "formwerk/core/samples.h"
#include "test_util.h"

using namespace formwerk;
using namespace formwerk::test;

namespace {

// A GLB container around the given JSON and binary chunk (built byte by byte: GCC 12 warns about
// vector range inserts at -O3).
std::vector<uint8_t> glb(std::string json, std::vector<uint8_t> bin) {
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin.push_back(0);
  std::vector<uint8_t> out;
  auto put = [&](uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(uint8_t(v >> (8 * k)));
  };
  auto append = [&](const auto& bytes) {
    for (auto c : bytes) out.push_back(uint8_t(c));
  };
  append(std::string("glTF"));
  put(2);
  put(uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
  put(uint32_t(json.size()));
  append(std::string("JSON"));
  append(json);
  if (!bin.empty()) {
    put(uint32_t(bin.size()));
    append(std::string("BIN", 4));
    append(bin);
  }
  return out;
}

// One triangle: 3 float positions (36 bytes) and, from byte 36, `image` bytes.
std::vector<uint8_t> triangle_bin(const std::vector<uint8_t>& image = {}) {
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<uint8_t> bin;
  for (size_t i = 0; i < sizeof p; ++i) bin.push_back(reinterpret_cast<const uint8_t*>(p)[i]);
  for (uint8_t c : image) bin.push_back(c);
  return bin;
}

std::string triangle_json(const std::string& buffers, const std::string& extra_views = "", const std::string& extra = "") {
  return R"({"asset":{"version":"2.0"},"buffers":)" + buffers +
         R"(,"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36})" + extra_views +
         R"(],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0,"name":"tri"}],)"
         R"("scenes":[{"nodes":[0]}],"scene":0)" + extra + "}";
}

std::string message_of(const std::vector<uint8_t>& data, const std::string& name, const ReadOptions& options = {}) {
  try {
    read_mesh(data, name, options);
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("WRONG TYPE: ") + e.what();
  }
  return "ACCEPTED";
}

// A PNG signature and IHDR chunk that claim the given size (no image data follows).
std::vector<uint8_t> png_header(uint32_t w, uint32_t h) {
  std::vector<uint8_t> p = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  for (uint32_t v : {w, h})
    for (int k = 3; k >= 0; --k) p.push_back(uint8_t(v >> (8 * k)));
  p.insert(p.end(), {8, 6, 0, 0, 0, 0, 0, 0, 0});
  return p;
}

TEST(IoHostile, TheTriangleHelperMakesAReadableGlb) {
  const Mesh m = read_mesh(glb(triangle_json(R"([{"byteLength":36}])"), triangle_bin()), "t.glb");
  EXPECT_EQ(m.triangle_count(), 1u);
  EXPECT_EQ(m.element_names, (std::vector<std::string>{"tri"}));
}

// Found by mutating real GLBs: an image whose buffer view lies outside the buffer was decoded
// anyway, and stb_image read past the end (segmentation fault).
TEST(IoHostile, AnImageOutsideItsBufferIsRefusedBeforeDecoding) {
  const std::vector<uint8_t> png = png_header(4, 4);
  const std::string images = R"(,"images":[{"bufferView":1,"mimeType":"image/png"}],"textures":[{"source":0}])";
  const std::string far = R"(,{"buffer":0,"byteOffset":2147483647,"byteLength":16})";
  std::string msg = message_of(glb(triangle_json(R"([{"byteLength":60}])", far, images), triangle_bin(png)), "far.glb");
  EXPECT_NE(msg.find("buffer view 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lies outside buffer 0"), std::string::npos) << msg;
  // The buffer's byteLength shrunk below the image's end.
  const std::string past = R"(,{"buffer":0,"byteOffset":36,"byteLength":25})";
  msg = message_of(glb(triangle_json(R"([{"byteLength":40}])", past, images), triangle_bin(png)), "shrunk.glb");
  EXPECT_NE(msg.find("lies outside buffer 0"), std::string::npos) << msg;
}

// Was "internal error: vector::_M_range_check" with exit code 1.
TEST(IoHostile, ABufferOfZeroBytesIsNamed) {
  const std::string msg = message_of(glb(triangle_json(R"([{"byteLength":0}])"), triangle_bin()), "zero.glb");
  EXPECT_NE(msg.find("buffer 0 has a byteLength of 0"), std::string::npos) << msg;
}

TEST(IoHostile, ContainerSizesAreCheckedAgainstTheFile) {
  std::vector<uint8_t> g = glb(triangle_json(R"([{"byteLength":36}])"), triangle_bin());
  std::vector<uint8_t> cut(g.begin(), g.end() - 10);
  EXPECT_NE(message_of(cut, "cut.glb").find("cut short"), std::string::npos);
  std::vector<uint8_t> big = g;
  const uint32_t huge = 0x7fffffff;
  std::memcpy(&big[12], &huge, 4);  // JSON chunk length
  EXPECT_NE(message_of(big, "json.glb").find("JSON chunk claims"), std::string::npos);
  const std::string msg = message_of(glb(triangle_json(R"([{"byteLength":4000}])"), triangle_bin()), "bin.glb");
  EXPECT_NE(msg.find("BIN chunk has"), std::string::npos) << msg;
  EXPECT_TRUE(RejectsWithError("glTF\x02\0\0\0", "short.glb"));
  EXPECT_NE(message_of(bytes("{\"asset\": "), "broken.gltf").find("malformed"), std::string::npos);
}

TEST(IoHostile, AccessorsThatReadPastTheirViewAreRefused) {
  std::string json = triangle_json(R"([{"byteLength":36}])");
  const size_t at = json.find("\"count\":3");
  json.replace(at, 9, "\"count\":300000000");
  const std::string msg = message_of(glb(json, triangle_bin()), "count.glb");
  EXPECT_NE(msg.find("reads beyond its buffer view"), std::string::npos) << msg;
}

TEST(IoHostile, AnIndexOutOfRangeIsAnInteger) {
  std::vector<uint8_t> bin = triangle_bin();
  const uint32_t idx[3] = {0, 1, 99999999};
  for (size_t i = 0; i < sizeof idx; ++i) bin.push_back(reinterpret_cast<const uint8_t*>(idx)[i]);
  const std::string json =
      R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":48}],)"
      R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":12}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},)"
      R"({"bufferView":1,"componentType":5125,"count":3,"type":"SCALAR"}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]})";
  const std::string msg = message_of(glb(json, bin), "index.glb");
  EXPECT_NE(msg.find("index 99999999 is out of range (3 vertices)"), std::string::npos) << msg;
}

TEST(IoHostile, DeepAndExplodingNodeHierarchiesAreRefused) {
  // A chain of 300 nodes.
  std::string nodes = R"([{"mesh":0})";
  for (int i = 1; i < 300; ++i) nodes += ",{\"children\":[" + std::to_string(i - 1) + "]}";
  nodes += "]";
  std::string json = triangle_json(R"([{"byteLength":36}])");
  json.replace(json.find(R"([{"mesh":0,"name":"tri"}])"), 25, nodes);
  json.replace(json.find(R"("nodes":[0]})"), 12, R"("nodes":[299]})");
  EXPECT_NE(message_of(glb(json, triangle_bin()), "deep.glb").find("deeper than 256"), std::string::npos);
  // 40 nodes, each listing the next twice: 2^40 paths to the mesh.
  nodes = R"([{"mesh":0})";
  for (int i = 1; i < 40; ++i) nodes += ",{\"children\":[" + std::to_string(i - 1) + "," + std::to_string(i - 1) + "]}";
  nodes += "]";
  json = triangle_json(R"([{"byteLength":36}])");
  json.replace(json.find(R"([{"mesh":0,"name":"tri"}])"), 25, nodes);
  json.replace(json.find(R"("nodes":[0]})"), 12, R"("nodes":[39]})");
  EXPECT_NE(message_of(glb(json, triangle_bin()), "dag.glb").find("node instances"), std::string::npos);
}

TEST(IoHostile, AnImageThatClaimsGigapixelsIsRefused) {
  const std::vector<uint8_t> png = png_header(16000, 16000);  // under stb_image's own 1 GiB limit
  const std::string images = R"(,"images":[{"bufferView":1,"mimeType":"image/png"}],"textures":[{"source":0}],)"
                             R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}])";
  std::string json = triangle_json(R"([{"byteLength":61}])", R"(,{"buffer":0,"byteOffset":36,"byteLength":25})", images);
  json.replace(json.find("{\"POSITION\":0}"), 14, R"({"POSITION":0},"material":0)");
  const std::string msg = message_of(glb(json, triangle_bin(png)), "huge.glb");
  EXPECT_NE(msg.find("16000 x 16000 pixels"), std::string::npos) << msg;
}

TEST(IoHostile, UndecodableImagesDropTheTextureWithAWarning) {
  std::vector<uint8_t> webp = {'R', 'I', 'F', 'F', 0, 0, 0, 0, 'W', 'E', 'B', 'P', 'V', 'P', '8', ' '};
  const std::string images = R"(,"images":[{"bufferView":1,"mimeType":"image/webp"}],"textures":[{"source":0}],)"
                             R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}])";
  std::string json = triangle_json(R"([{"byteLength":52}])", R"(,{"buffer":0,"byteOffset":36,"byteLength":16})", images);
  json.replace(json.find("{\"POSITION\":0}"), 14, R"({"POSITION":0},"material":0)");
  ReadReport report;
  const Mesh m = read_mesh(glb(json, triangle_bin(webp)), "webp.glb", {}, &report);
  EXPECT_EQ(m.triangle_count(), 1u);
  EXPECT_TRUE(m.textures.empty());
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("EXT_texture_webp"), std::string::npos) << report.warnings[0];
}

TEST(IoHostile, ReferencesStayInsideTheModelsFolder) {
  char tmpl[] = "/tmp/formwerk-refs-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  std::ofstream(dir + "/tri.bin", std::ios::binary).write(reinterpret_cast<const char*>(triangle_bin().data()), 36);
  ASSERT_EQ(symlink("/etc/hostname", (dir + "/link.bin").c_str()), 0);
  auto gltf = [&](const std::string& uri) {
    const std::string path = dir + "/model.gltf";
    std::ofstream(path) << triangle_json(R"([{"byteLength":36,"uri":")" + uri + R"("}])");
    try {
      read_mesh_file(path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("ACCEPTED");
  };
  EXPECT_EQ(gltf("tri.bin"), "ACCEPTED");
  EXPECT_EQ(gltf("./sub/../tri.bin"), "ACCEPTED");
  for (const char* bad : {"../../../../etc/passwd", "/etc/passwd", "..%2F..%2Fetc%2Fpasswd"}) {
    const std::string msg = gltf(bad);
    EXPECT_NE(msg.find("is not a relative path inside the model's folder"), std::string::npos) << bad << ": " << msg;
  }
  EXPECT_NE(gltf("link.bin").find("leads outside the model's folder"), std::string::npos);
  EXPECT_NE(gltf("missing.bin").find("was not found beside the model"), std::string::npos);
  // Bytes handed over with the model (a browser's dropped files) need no folder at all.
  ReadOptions given;
  given.side_files["tri.bin"] = triangle_bin();
  const Mesh m = read_mesh(bytes(triangle_json(R"([{"byteLength":36,"uri":"tri.bin"}])")), "m.gltf", given);
  EXPECT_EQ(m.triangle_count(), 1u);
  EXPECT_NE(message_of(bytes(triangle_json(R"([{"byteLength":36,"uri":"tri.bin"}])")), "m.gltf").find("was not given with the model"),
            std::string::npos);
  std::remove((dir + "/tri.bin").c_str());
  std::remove((dir + "/link.bin").c_str());
  std::remove((dir + "/model.gltf").c_str());
  rmdir(dir.c_str());
}

TEST(IoHostile, AMalformedMeshoptStreamIsAnError) {
  // 3 positions "compressed" in buffer 0 (garbage), decoded into fallback buffer 1.
  const std::string json =
      R"({"asset":{"version":"2.0"},"extensionsUsed":["EXT_meshopt_compression"],"extensionsRequired":["EXT_meshopt_compression"],)"
      R"("buffers":[{"byteLength":36},{"byteLength":36,"extensions":{"EXT_meshopt_compression":{"fallback":true}}}],)"
      R"("bufferViews":[{"buffer":1,"byteOffset":0,"byteLength":36,"byteStride":12,"extensions":{"EXT_meshopt_compression":)"
      R"({"buffer":0,"byteOffset":0,"byteLength":36,"byteStride":12,"count":3,"mode":"ATTRIBUTES"}}}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]})";
  const std::string msg = message_of(glb(json, std::vector<uint8_t>(36, 0x55)), "meshopt.glb");
  EXPECT_NE(msg.find("meshopt buffer view 0 is malformed"), std::string::npos) << msg;
  // A fallback buffer that claims more than the file could expand to.
  std::string greedy = json;
  greedy.replace(greedy.find(R"({"byteLength":36,"extensions")"), 16, R"({"byteLength":4000000000)");
  EXPECT_NE(message_of(glb(greedy, std::vector<uint8_t>(36, 0x55)), "greedy.glb").find("once decoded"), std::string::npos);
}

TEST(IoHostile, MessagesNameTheFileAndTheLine) {
  std::string msg = message_of(bytes("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n"), "nan.obj");
  EXPECT_NE(msg.find("nan.obj:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not a finite number"), std::string::npos) << msg;
  // Binary formats: the file and the vertex.
  Mesh t = tetrahedron();
  t.positions[4] = std::numeric_limits<float>::quiet_NaN();
  std::vector<uint8_t> stl = write_stl(t);
  msg = message_of(stl, "nan.stl");
  EXPECT_EQ(msg.rfind("nan.stl: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
  char tmpl[] = "/tmp/formwerk-folder-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string glb_folder = std::string(tmpl) + "/models.glb";
  ASSERT_EQ(mkdir(glb_folder.c_str(), 0755), 0);
  for (const std::string& folder : {std::string(tmpl), glb_folder}) {
    try {
      read_mesh_file(folder);
      ADD_FAILURE() << "a folder was read";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("is a folder, not a file"), std::string::npos) << e.what();
    }
  }
  rmdir(glb_folder.c_str());
  rmdir(tmpl);
}

TEST(IoHostile, RequiredGeometryExtensionsWeCannotReadAreNamed) {
  std::string json = triangle_json(R"([{"byteLength":36}])", "", R"(,"extensionsRequired":["EXT_mesh_unknown"])");
  EXPECT_NE(message_of(glb(json, triangle_bin()), "ext.glb").find("EXT_mesh_unknown"), std::string::npos);
}

}  // namespace
