// The readers on real models (tests/data/real/manifest.json): files from Debian packages that
// scripts/setup fetches, and the variants tests/data/real/prepare.mjs derives from them. Every
// expected count in the manifest was taken from the files themselves, not from Formwerk.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/describe.h"
#include "formwerk/core/error.h"
#include "formwerk/core/io.h"
#include "formwerk/core/repair.h"

using namespace formwerk;

namespace {

const std::string kTop = FORMWERK_SOURCE_DIR;

nlohmann::json manifest() {
  std::ifstream in(kTop + "/tests/data/real/manifest.json");
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

std::string path_of(const std::string& relative) { return kTop + "/" + relative; }

bool exists(const std::string& path) { return std::ifstream(path).good(); }

// Triangles with an area above 1e-10 of the squared diagonal: compressors drop degenerate ones.
size_t proper_triangles(const Mesh& m) {
  const double d = bounds(m).diagonal();
  size_t n = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) n += triangle_area(m, t) > 1e-10 * d * d;
  return n;
}

double total_area(const Mesh& m) {
  double a = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) a += triangle_area(m, t);
  return a;
}

// The largest distance from a vertex of `a` (used by a triangle) to the surface of `b`.
double one_sided_distance(const Mesh& a, const Mesh& b) {
  AabbTree tree(b);
  double worst = 0;
  std::vector<bool> used(a.vertex_count(), false);
  for (uint32_t v : a.triangles) used[v] = true;
  for (size_t v = 0; v < a.vertex_count(); ++v)
    if (used[v]) worst = std::max(worst, tree.closest_point({a.positions[3 * v], a.positions[3 * v + 1], a.positions[3 * v + 2]}).distance);
  return worst;
}

class RealModels : public ::testing::Test {
 protected:
  void SetUp() override {
    m_ = manifest();
    for (const auto& model : m_["models"])
      ASSERT_TRUE(exists(path_of(model["file"]))) << model["file"] << " is missing: run scripts/setup, then node tests/data/real/prepare.mjs";
  }
  nlohmann::json m_;
};

TEST_F(RealModels, ElementAndTriangleCountsAreWhatTheFilesHold) {
  ASSERT_GE(m_["models"].size(), 12u);
  std::set<std::string> sources;
  for (const auto& model : m_["models"]) {
    SCOPED_TRACE(model["id"].get<std::string>());
    sources.insert(model["source"].get<std::string>());
    ReadReport report;
    const Mesh mesh = read_mesh_file(path_of(model["file"]), {}, &report);
    EXPECT_EQ(mesh.element_count(), model["elements"].get<size_t>());
    EXPECT_EQ(mesh.triangle_count(), model["triangles"].get<size_t>());
    EXPECT_EQ(report.element_paths.size(), mesh.element_count());
    if (model.contains("primitives")) {
      ReadOptions per_primitive;
      per_primitive.elements = ElementMode::primitive;
      EXPECT_EQ(read_mesh_file(path_of(model["file"]), per_primitive).element_count(), model["primitives"].get<size_t>());
    }
    if (model.contains("materials_with_texture")) {
      size_t textured = 0;
      for (const Material& mat : mesh.materials) textured += mat.base_color_texture >= 0;
      EXPECT_EQ(textured, model["materials_with_texture"].get<size_t>());
    }
  }
  EXPECT_GE(sources.size(), 4u);
}

TEST_F(RealModels, GlbRoundTripKeepsTheElements) {
  for (const auto& model : m_["models"]) {
    SCOPED_TRACE(model["id"].get<std::string>());
    const Mesh mesh = read_mesh_file(path_of(model["file"]));
    const Mesh back = read_mesh(write_mesh(mesh, MeshFormat::glb), "back.glb");
    EXPECT_EQ(back.element_count(), mesh.element_count());
    EXPECT_EQ(back.element_names, mesh.element_names);
    EXPECT_EQ(back.triangle_count(), mesh.triangle_count());
    // A mesh without materials is written with glTF's default one.
    EXPECT_EQ(back.materials.size(), std::max<size_t>(1, mesh.materials.size()));
  }
}

TEST_F(RealModels, CompressedVariantsReadToTheSameTriangles) {
  size_t variants = 0;
  for (const auto& model : m_["models"]) {
    const Mesh original = read_mesh_file(path_of(model["file"]));
    const double diagonal = bounds(original).diagonal();
    std::vector<std::pair<std::string, std::string>> files;
    for (const auto& v : model.value("variants", nlohmann::json::array()))
      files.emplace_back(v.get<std::string>(), "build/corpus/" + model["id"].get<std::string>() + "." + v.get<std::string>() + ".glb");
    for (const auto& [variant, file] : files) {
      SCOPED_TRACE(model["id"].get<std::string>() + " " + variant);
      ASSERT_TRUE(exists(path_of(file))) << file << " is missing: run node tests/data/real/prepare.mjs";
      const Mesh compressed = read_mesh_file(path_of(file));
      ++variants;
      EXPECT_EQ(compressed.element_count(), original.element_count());
      // The same objects; compressors may reorder nodes (quantization adds child nodes).
      std::multiset<std::string> a(compressed.element_names.begin(), compressed.element_names.end());
      std::multiset<std::string> b(original.element_names.begin(), original.element_names.end());
      EXPECT_EQ(a, b);
      // meshopt and quantization keep every triangle (a twig tip thinner than the quantisation
      // step may become degenerate); Draco drops the degenerate ones of the original.
      if (variant != "draco") {
        EXPECT_EQ(compressed.triangle_count(), original.triangle_count());
      } else {
        const double proper = double(proper_triangles(original));
        EXPECT_NEAR(double(proper_triangles(compressed)), proper, 0.002 * proper + 1);
      }
      EXPECT_NEAR(total_area(compressed), total_area(original), 0.002 * total_area(original));
      // Within quantisation (14 bits over the extent) of each other, both ways.
      EXPECT_LT(one_sided_distance(compressed, original), 2e-4 * diagonal);
      EXPECT_LT(one_sided_distance(original, compressed), 2e-4 * diagonal);
    }
  }
  EXPECT_GE(variants, 15u);
}

TEST_F(RealModels, DracoStripsAndFansReadAsTheirPlainTwins) {
  for (const auto& model : m_["models"]) {
    if (!model.contains("same_as")) continue;
    SCOPED_TRACE(model["id"].get<std::string>());
    const Mesh a = read_mesh_file(path_of(model["file"]));
    const Mesh b = read_mesh_file(path_of(model["same_as"]));
    EXPECT_EQ(a.triangle_count(), b.triangle_count());
    EXPECT_NEAR(total_area(a), total_area(b), 1e-4 * total_area(b));
    EXPECT_LT(one_sided_distance(a, b), 1e-4 * bounds(b).diagonal());
    EXPECT_LT(one_sided_distance(b, a), 1e-4 * bounds(b).diagonal());
    // Same winding: the area-weighted normals (open surfaces) and the signed volumes (closed
    // ones) agree.
    std::array<double, 4> sa{0, 0, 0, 0}, sb{0, 0, 0, 0};
    for (const Mesh* m : {&a, &b})
      for (size_t t = 0; t < m->triangle_count(); ++t) {
        auto p = [&](int i) { return m->vertex(m->triangles[3 * t + size_t(i)]); };
        const auto p0 = p(0), p1 = p(1), p2 = p(2);
        const double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]}, w[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        auto& s = m == &a ? sa : sb;
        for (int k = 0; k < 3; ++k) s[size_t(k)] += n[k];
        s[3] += (p0[0] * n[0] + p0[1] * n[1] + p0[2] * n[2]) / 6;
      }
    const double la = std::hypot(sa[0], sa[1], sa[2]), lb = std::hypot(sb[0], sb[1], sb[2]);
    if (lb > 1e-9) {
      EXPECT_GT(sa[0] * sb[0] + sa[1] * sb[1] + sa[2] * sb[2], 0.99 * la * lb);
    }
    EXPECT_NEAR(sa[3], sb[3], 1e-4 * std::abs(sb[3]) + 1e-12);
    EXPECT_GT(lb + std::abs(sb[3]), 0.0);
  }
}

TEST_F(RealModels, TheHouseIsItsIfcObjects) {
  ReadReport report;
  const Mesh house = read_mesh_file(path_of("build/corpus/fzk-haus.glb"), {}, &report);
  ASSERT_EQ(house.element_count(), 110u);
  // IFC names stay whole; the node path says where the object sits in the building. Counting the
  // nearest IFC product on each element's path (an IfcMappedItem is a product's geometry) gives
  // what a person counts in the house.
  std::map<std::string, std::set<std::string>> products;
  for (size_t e = 0; e < house.element_count(); ++e) {
    std::string product, segment;
    std::stringstream path(report.element_paths[e]);
    while (std::getline(path, segment, '/'))
      if (segment.rfind("Ifc", 0) == 0 && segment.rfind("IfcMappedItem", 0) != 0 && segment.rfind("IfcBuilding", 0) != 0)
        product = segment;
    products[product.substr(0, product.find('_'))].insert(product);
  }
  EXPECT_EQ(products["IfcWallStandardCase"].size(), 13u);
  EXPECT_EQ(products["IfcWindow"].size(), 11u);
  EXPECT_EQ(products["IfcDoor"].size(), 5u);
  const std::string door = "IfcDoor_Haustuer_2jTRqchjf7oB0yhQ6462T0";
  auto it = std::find(house.element_names.begin(), house.element_names.end(), door);
  ASSERT_NE(it, house.element_names.end());
  const size_t id = size_t(it - house.element_names.begin());
  EXPECT_NE(report.element_paths[id].find("IfcBuildingStorey_0.Erdgeschoss"), std::string::npos);
  EXPECT_EQ(report.element_paths[id].substr(report.element_paths[id].rfind('/') + 1), door);
  // A door has several materials (frame, leaf, handle) and is still one element.
  std::set<uint32_t> door_materials;
  for (size_t t = 0; t < house.triangle_count(); ++t)
    if (house.element_of(t) == id) door_materials.insert(house.material_of(t));
  EXPECT_GE(door_materials.size(), 2u);
  const nlohmann::json info = nlohmann::json::parse(mesh_info_json(house, -1, &report));
  EXPECT_EQ(info["elements"][id]["path"], report.element_paths[id]);
  EXPECT_GE(info["elements"][id]["materials"].size(), 2u);
  // Connected components split the objects further.
  ReadOptions components;
  components.elements = ElementMode::component;
  EXPECT_GT(read_mesh_file(path_of("build/corpus/fzk-haus.glb"), components).element_count(), 294u);
}

TEST_F(RealModels, ObjMaterialLibrariesGiveColoursAndTextures) {
  ReadReport report;
  const Mesh spider = read_mesh_file(path_of(".deps/assimp-src/test/models/OBJ/spider.obj"), {}, &report);
  ASSERT_FALSE(spider.materials.empty());
  bool skin = false;
  for (const Material& m : spider.materials)
    if (m.name == "Skin") {
      skin = true;
      EXPECT_NEAR(m.base_color[0], 0.827451f, 1e-6);  // Kd 0.827451 0.792157 0.772549
      EXPECT_NEAR(m.base_color[2], 0.772549f, 1e-6);
      ASSERT_GE(m.base_color_texture, 0);  // map_Kd .\wal67ar_small.jpg
      EXPECT_GT(spider.textures[size_t(m.base_color_texture)].width, 0);
    }
  EXPECT_TRUE(skin);
  EXPECT_EQ(report.element_paths.front().rfind("g ", 0), 0u);
  // Without its folder the materials keep their names, with a warning.
  const std::vector<uint8_t> bytes = read_file_bytes(path_of(".deps/assimp-src/test/models/OBJ/spider.obj"));
  ReadReport alone;
  const Mesh bare = read_mesh(bytes, "spider.obj", {}, &alone);
  EXPECT_EQ(bare.materials.size(), spider.materials.size());
  EXPECT_TRUE(bare.textures.empty());
  ASSERT_FALSE(alone.warnings.empty());
  EXPECT_NE(alone.warnings[0].find("spider.mtl"), std::string::npos);
}

}  // namespace

namespace {

TEST_F(RealModels, SparseValuesAndTextureTransformsAreApplied) {
  // SimpleSparseAccessor: its base grid lies in y <= 1; the sparse values move vertices 8, 10 and
  // 12 to (1, 2), (3, 3) and (5, 4).
  const Mesh sparse = read_mesh_file(path_of(".deps/draco-src/testdata/KhronosSampleModels/SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf"));
  EXPECT_FLOAT_EQ(float(bounds(sparse).max[1]), 4.f);
  std::set<std::pair<float, float>> lifted;
  for (size_t v = 0; v < sparse.vertex_count(); ++v)
    if (sparse.positions[3 * v + 1] > 1.5f) lifted.insert({sparse.positions[3 * v], sparse.positions[3 * v + 1]});
  EXPECT_EQ(lifted, (std::set<std::pair<float, float>>{{1.f, 2.f}, {3.f, 3.f}, {5.f, 4.f}}));
  // TextureTransformTest, against the same file with the transforms taken out: "Offset U" reads its
  // texture shifted by 0.5 in u (v unchanged), "Scale" scaled 1.5x.
  const std::string dir = ".deps/draco-src/testdata/KhronosSampleModels/TextureTransformTest/glTF/";
  const Mesh tt = read_mesh_file(path_of(dir + "TextureTransformTest.gltf"));
  nlohmann::json plain_json = nlohmann::json::parse(read_file_bytes(path_of(dir + "TextureTransformTest.gltf")));
  for (auto& m : plain_json["materials"]) m["pbrMetallicRoughness"]["baseColorTexture"].erase("extensions");
  ReadOptions with_bin;
  with_bin.side_files["TextureTransformTest.bin"] = read_file_bytes(path_of(dir + "TextureTransformTest.bin"));
  const std::string text = plain_json.dump();
  const Mesh raw = read_mesh(std::vector<uint8_t>(text.begin(), text.end()), "plain.gltf", with_bin);
  auto uv_range = [](const Mesh& m, const std::string& material) {
    float lo[2] = {1e9f, 1e9f}, hi[2] = {-1e9f, -1e9f};
    for (size_t t = 0; t < m.triangle_count(); ++t) {
      if (m.materials[m.material_of(t)].name != material) continue;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 2; ++k) {
          const float u = m.uvs[2 * m.triangles[3 * t + size_t(i)] + size_t(k)];
          lo[k] = std::min(lo[k], u), hi[k] = std::max(hi[k], u);
        }
    }
    return std::array<float, 4>{lo[0], lo[1], hi[0], hi[1]};
  };
  const auto offset = uv_range(tt, "Offset U"), offset_raw = uv_range(raw, "Offset U");
  EXPECT_NEAR(offset[0] - offset_raw[0], 0.5f, 1e-5);
  EXPECT_NEAR(offset[2] - offset_raw[2], 0.5f, 1e-5);
  EXPECT_NEAR(offset[1] - offset_raw[1], 0.f, 1e-5);
  const auto scale = uv_range(tt, "Scale"), scale_raw = uv_range(raw, "Scale");
  EXPECT_NEAR((scale[2] - scale[0]) / (scale_raw[2] - scale_raw[0]), 1.5f, 1e-4);
  EXPECT_NEAR((scale[3] - scale[1]) / (scale_raw[3] - scale_raw[1]), 1.5f, 1e-4);
}

}  // namespace
