#include "formwerk/core/error.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/tetrahedralize.h"
#include "test_util.h"

using namespace formwerk;
using namespace formwerk::test;

namespace {
// Six times the signed volume (positive for an outward closed mesh).
double six_times_volume(const Mesh& m) {
  double vol6 = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const float* a = &m.positions[3 * m.triangles[3 * t]];
    const float* b = &m.positions[3 * m.triangles[3 * t + 1]];
    const float* c = &m.positions[3 * m.triangles[3 * t + 2]];
    vol6 += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return vol6;
}
}  // namespace

TEST(Samples, EverySampleIsConsistentAndNamed) {
  for (const std::string& name : sample_names()) {
    Mesh m = make_sample(name);
    EXPECT_NO_THROW(check_consistent(m)) << name;
    EXPECT_TRUE(HasNoDegenerateTriangles(m)) << name;
    EXPECT_GE(m.element_count(), 1u) << name;
    EXPECT_EQ(m.normals.size(), m.positions.size()) << name;
  }
  EXPECT_THROW(make_sample("castle"), Error);
}

TEST(Samples, PrimitivesAreClosedAndOutwardOriented) {
  for (const Mesh& m : {make_box({0, 0, 0}, {1, 2, 3}), make_uv_sphere(1, 12, 6), make_torus(1, 0.3f, 12, 8),
                        make_tube({0, 0, 0}, {0.3f, 1, 0.2f}, 0.2f, 0.1f, 9)}) {
    Mesh welded = m;
    RepairOptions o;
    o.keep_attribute_seams = false;
    repair(welded, o);
    EXPECT_TRUE(IsClosedManifold(welded));
    EXPECT_TRUE(validate(welded).oriented);
    // Outward: signed volume positive.
    EXPECT_GT(six_times_volume(welded), 0);
  }
}

TEST(Samples, GrowthSamplesAreClosedAndTheObstaclesStandBesideTheTrunk) {
  for (const char* name : {"trunk", "critter"}) {
    Mesh m = make_sample(name);
    ValidationReport v = validate(m);
    EXPECT_TRUE(v.closed && v.manifold && v.oriented) << name;
    EXPECT_GT(six_times_volume(m), 0) << name;
    EXPECT_EQ(m.uvs.size(), 2 * m.vertex_count()) << name;
  }
  // One labelled domain with the trunk and an obstacle: the surfaces must not intersect.
  for (const char* obstacle : {"sign", "fence"}) {
    TetDomain d = tetrahedralize_domain({{make_sample("trunk"), 1}, {make_sample(obstacle), 2}});
    size_t wood = 0, obst = 0;
    for (uint8_t l : d.labels) wood += l == 1, obst += l == 2;
    EXPECT_GT(wood, 100u) << obstacle;
    EXPECT_GT(obst, 5u) << obstacle;
  }
  // Sign and fence are several closed pieces each.
  EXPECT_TRUE(validate(make_sample("sign")).closed);
  EXPECT_TRUE(validate(make_sample("fence")).closed);
}

TEST(Samples, TreesHaveWoodAndAlphaTexturedLeaves) {
  for (const char* name : {"tree", "conifer"}) {
    Mesh tree = make_sample(name);
    EXPECT_EQ(tree.element_names, (std::vector<std::string>{"trunk", "branches", "leaves"})) << name;
    ASSERT_EQ(tree.textures.size(), 1u);
    EXPECT_TRUE(tree.materials.at(1).alpha_mask);
  }
}

TEST(Samples, FacadeHasAGridOfWindows) {
  Mesh f = make_sample("facade");
  size_t windows = 0;
  for (const auto& n : f.element_names) windows += n.rfind("window_", 0) == 0;
  EXPECT_EQ(windows, 24u);
  Mesh t = make_sample("temple");
  size_t columns = 0;
  for (const auto& n : t.element_names) columns += n.rfind("column_", 0) == 0;
  EXPECT_EQ(columns, 16u);
}

TEST(Samples, TheStylizationSamplesAreClosedOutwardParts) {
  // The vase, tower, house and toy: every element a closed, outward solid (segments to fill).
  for (const char* name : {"vase", "tower", "house", "toy"}) {
    const Mesh m = make_sample(name);
    EXPECT_GE(m.element_count(), std::string(name) == "vase" ? 1u : 6u) << name;
    for (uint32_t e = 0; e < m.element_names.size(); ++e) {
      Mesh part = extract_element(m, e);
      RepairOptions o;
      o.keep_attribute_seams = false;
      repair(part, o);
      EXPECT_TRUE(IsClosedManifold(part)) << name << " " << m.element_names[e];
      EXPECT_GT(six_times_volume(part), 0) << name << " " << m.element_names[e];
    }
  }
}
