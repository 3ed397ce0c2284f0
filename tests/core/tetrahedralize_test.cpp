#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/tetrahedralize.h"
#include "test_util.h"

using namespace formwerk;
using namespace formwerk::test;

namespace {
void expect_valid(const TetMesh& t) {
  for (size_t i = 0; i < t.tet_count(); ++i) {
    const double* p[4];
    for (int k = 0; k < 4; ++k) {
      ASSERT_LT(t.tets[4 * i + k], t.point_count());
      p[k] = &t.points[3 * t.tets[4 * i + k]];
    }
    double u[3], v[3], w[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = p[1][k] - p[0][k];
      v[k] = p[2][k] - p[0][k];
      w[k] = p[3][k] - p[0][k];
    }
    double vol = (u[1] * v[2] - u[2] * v[1]) * w[0] + (u[2] * v[0] - u[0] * v[2]) * w[1] + (u[0] * v[1] - u[1] * v[0]) * w[2];
    ASSERT_GT(vol, 0) << "tet " << i << " is inverted or flat";
  }
}
}  // namespace

TEST(Tetrahedralize, CubeVolumeAndBoundary) {
  Mesh cube = make_box({0, 0, 0}, {1, 1, 1});
  TetrahedralizeOptions o;
  o.quality = 1.414;
  o.max_volume = 0.001;
  TetMesh t = tetrahedralize(cube, o);
  expect_valid(t);
  TetQuality q = tet_quality(t);
  EXPECT_NEAR(q.total_volume, 1.0, 1e-9);
  EXPECT_GT(t.tet_count(), 1000u);  // max volume 0.001 needs at least 1000 tets
  EXPECT_LE(q.min_volume, 0.001 * (1 + 1e-9));
  EXPECT_GT(q.min_dihedral_deg, 0.0);
  Mesh surface = boundary_mesh(t);
  EXPECT_TRUE(IsClosedManifold(surface));
  EXPECT_TRUE(validate(surface).oriented);
  EXPECT_TRUE(BoundsNear(bounds(surface), bounds(cube), 1e-9));
}

TEST(Tetrahedralize, SphereVolumeApproachesFourThirdsPi) {
  Mesh sphere = make_uv_sphere(1.f, 32, 16);
  TetMesh t = tetrahedralize(sphere);
  expect_valid(t);
  const double v = tet_quality(t).total_volume;
  EXPECT_LT(v, 4.0 / 3.0 * 3.14159265);  // inscribed polyhedron
  EXPECT_GT(v, 0.97 * 4.0 / 3.0 * 3.14159265);
  // Quality refinement may split surface triangles, never drop them.
  EXPECT_GE(t.boundary_faces.size() / 3, sphere.triangle_count());
  TetrahedralizeOptions plain;
  plain.quality = 0;
  EXPECT_EQ(tetrahedralize(sphere, plain).boundary_faces.size() / 3, sphere.triangle_count());
}

TEST(Tetrahedralize, QualityRefinementAddsPointsAndKeepsTheVolume) {
  Mesh torus = make_torus(1.f, 0.35f, 32, 16);
  TetrahedralizeOptions loose;
  loose.quality = 0;
  TetrahedralizeOptions tight;
  tight.quality = 1.2;
  TetMesh a = tetrahedralize(torus, loose), b = tetrahedralize(torus, tight);
  EXPECT_GT(b.point_count(), a.point_count());  // refinement adds Steiner points
  EXPECT_NEAR(tet_quality(a).total_volume, tet_quality(b).total_volume, 1e-6);
}

TEST(Tetrahedralize, RejectsOpenSelfIntersectingAndAbsurdInput) {
  try {
    tetrahedralize(unit_square());
    FAIL() << "open mesh accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
  Mesh two = make_box({0, 0, 0}, {1, 1, 1});
  append(two, make_box({0.5f, 0.5f, 0.5f}, {1.5f, 1.5f, 1.5f}));  // overlapping boxes
  try {
    tetrahedralize(two);
    FAIL() << "self-intersecting mesh accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("intersects itself"), std::string::npos) << e.what();
  }
  Mesh empty;
  EXPECT_THROW(tetrahedralize(empty), Error);
  TetrahedralizeOptions bad;
  bad.quality = 0.5;
  EXPECT_THROW(tetrahedralize(tetrahedron(), bad), Error);
  bad.quality = 2;
  bad.max_volume = 1e-12;  // would need ~1e11 tets
  EXPECT_THROW(tetrahedralize(make_box({0, 0, 0}, {1, 1, 1}), bad), Error);
}
