// Shape analysis and ranking (Kratt et al., "Non-realistic 3D object stylization", CAe 2017; thesis
// Sec. 4.4.1 and 4.4.3). RANSAC (Fischler and Bolles 1981) on area-weighted surface samples with
// their faces' normals: each hypothesis comes from a minimal sample, its consensus is the samples
// within the threshold, the largest consensus wins, and its mean squared error over all samples
// rates the primitive. Minimal samples:
// - box: a frame from two samples with near-orthogonal normals, then one sample on each of the six
//   faces (normals along +-each axis) gives the six face planes;
// - ellipsoid: in the PCA frame, six samples give x^2 A + y^2 B + z^2 C + x D + y E + z F = 1;
// - cone: three samples' tangent planes meet at the apex; the axis is the normal of the plane
//   through the unit directions from the apex (they make one angle with it).
#include "formwerk/core/vec.h"
#include "formwerk/stylize/analysis.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/surface_sampling.h"

namespace formwerk::stylize {

namespace {

using V3 = std::array<double, 3>;

struct Samples {
  std::vector<V3> p, n;
};

// Distance from x to each primitive's surface.
double box_distance(const PrimitiveFit& f, const V3& x) {
  const V3 d = sub(x, f.center);
  double outside = 0, inside = -1e300;
  for (int k = 0; k < 3; ++k) {
    const double q = std::fabs(dot(d, f.axes[size_t(k)])) - f.size[size_t(k)];
    outside += std::max(q, 0.0) * std::max(q, 0.0);
    inside = std::max(inside, q);
  }
  return outside > 0 ? std::sqrt(outside) : -inside;
}
double ellipsoid_distance(const PrimitiveFit& f, const V3& x) {
  const V3 d = sub(x, f.center);
  V3 q;
  double r2 = 0;
  for (int k = 0; k < 3; ++k) q[size_t(k)] = dot(d, f.axes[size_t(k)]), r2 += q[size_t(k)] * q[size_t(k)] / (f.size[size_t(k)] * f.size[size_t(k)]);
  const double r = std::sqrt(r2), l = norm(q);
  if (!(r > 0)) return std::min({f.size[0], f.size[1], f.size[2]});
  return l * std::fabs(1 - 1 / r);  // along the ray from the centre
}
// Distance from (x, y) to the segment from a to b, in a plane.
double segment_distance_2d(double x, double y, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((x - ax) * dx + (y - ay) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(x - ax - t * dx, y - ay - t * dy);
}
// A solid cone: the lateral surface from the apex to the base plane at height size[1] along the
// axis, and the base disc (rotationally symmetric, so distances in the (height, radius) plane).
// Without a base (size[1] = 0) the lateral surface runs on.
double cone_distance(const PrimitiveFit& f, const V3& x) {
  const V3 v = sub(x, f.center);
  const double h = dot(v, f.axes[0]);
  const double r = norm(sub(v, scale(f.axes[0], h)));
  const double a = f.size[0], H = f.size[1];
  if (!(H > 0)) {
    if (h * std::cos(a) + r * std::sin(a) < 0) return norm(v);  // beyond the apex
    return std::fabs(r * std::cos(a) - h * std::sin(a));
  }
  const double R = H * std::tan(a);
  return std::min(segment_distance_2d(h, r, 0, 0, H, R), segment_distance_2d(h, r, H, 0, H, R));
}
double distance(const PrimitiveFit& f, const V3& x) {
  switch (f.type) {
    case PrimitiveType::box: return box_distance(f, x);
    case PrimitiveType::ellipsoid: return ellipsoid_distance(f, x);
    case PrimitiveType::cone: return cone_distance(f, x);
    case PrimitiveType::none: break;
  }
  return 1e300;
}

// A sample whose normal is within `cos_limit` of `dir` (random tries, then none).
int64_t sample_along(const Samples& s, const V3& dir, double cos_limit, Random& rng) {
  for (int tries = 0; tries < 64; ++tries) {
    const size_t i = size_t(rng.below(s.p.size()));
    if (dot(s.n[i], dir) >= cos_limit) return int64_t(i);
  }
  return -1;
}

bool box_hypothesis(const Samples& s, Random& rng, PrimitiveFit& f) {
  const size_t i = size_t(rng.below(s.p.size()));
  const V3 e0 = s.n[i];
  int64_t j = -1;
  for (int tries = 0; tries < 64 && j < 0; ++tries) {
    const size_t c = size_t(rng.below(s.p.size()));
    if (std::fabs(dot(s.n[c], e0)) < 0.17) j = int64_t(c);  // within 10 degrees of orthogonal
  }
  if (j < 0) return false;
  const V3 e1 = normalized(sub(s.n[size_t(j)], scale(e0, dot(s.n[size_t(j)], e0))));
  const V3 e2 = cross(e0, e1);
  f.axes = {e0, e1, e2};
  V3 c{0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const int64_t hi = sample_along(s, f.axes[size_t(k)], 0.94, rng), lo = sample_along(s, scale(f.axes[size_t(k)], -1), 0.94, rng);
    if (hi < 0 || lo < 0) return false;
    const double a = dot(s.p[size_t(hi)], f.axes[size_t(k)]), b = dot(s.p[size_t(lo)], f.axes[size_t(k)]);
    if (!(a > b)) return false;
    f.size[size_t(k)] = (a - b) / 2;
    for (int d = 0; d < 3; ++d) c[size_t(d)] += f.axes[size_t(k)][size_t(d)] * (a + b) / 2;
  }
  f.center = c;
  return true;
}

bool ellipsoid_hypothesis(const Samples& s, const PcaResult& pca, Random& rng, PrimitiveFit& f) {
  Eigen::Matrix<double, 6, 6> M;
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Ones();
  for (int r = 0; r < 6; ++r) {
    const V3 d = sub(s.p[size_t(rng.below(s.p.size()))], pca.mean);
    const double x = dot(d, pca.axes[0]), y = dot(d, pca.axes[1]), z = dot(d, pca.axes[2]);
    M.row(r) << x * x, y * y, z * z, x, y, z;
  }
  Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(M);
  if (!lu.isInvertible()) return false;
  const Eigen::Matrix<double, 6, 1> q = lu.solve(rhs);
  if (!(q[0] > 0 && q[1] > 0 && q[2] > 0)) return false;
  const double cx = -q[3] / (2 * q[0]), cy = -q[4] / (2 * q[1]), cz = -q[5] / (2 * q[2]);
  const double g = 1 + q[0] * cx * cx + q[1] * cy * cy + q[2] * cz * cz;
  if (!(g > 0)) return false;
  f.axes = pca.axes;
  f.size = {std::sqrt(g / q[0]), std::sqrt(g / q[1]), std::sqrt(g / q[2])};
  f.center = pca.mean;
  for (int d = 0; d < 3; ++d) f.center[size_t(d)] += cx * pca.axes[0][size_t(d)] + cy * pca.axes[1][size_t(d)] + cz * pca.axes[2][size_t(d)];
  return std::isfinite(f.size[0] + f.size[1] + f.size[2]);
}

bool cone_hypothesis(const Samples& s, Random& rng, PrimitiveFit& f) {
  size_t i[3];
  for (size_t& k : i) k = size_t(rng.below(s.p.size()));
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  for (int r = 0; r < 3; ++r) {
    A.row(r) << s.n[i[r]][0], s.n[i[r]][1], s.n[i[r]][2];
    b[r] = dot(s.n[i[r]], s.p[i[r]]);
  }
  if (std::fabs(A.determinant()) < 1e-3) return false;  // near-parallel tangent planes
  const Eigen::Vector3d apex = A.partialPivLu().solve(b);
  f.center = {apex[0], apex[1], apex[2]};
  V3 u[3];
  for (int r = 0; r < 3; ++r) u[r] = normalized(sub(s.p[i[r]], f.center));
  V3 axis = normalized(cross(sub(u[1], u[0]), sub(u[2], u[0])));
  if (norm(axis) == 0) return false;
  if (dot(axis, u[0]) < 0) axis = scale(axis, -1);
  const double c = dot(axis, u[0]);
  if (!(c > std::cos(80 * kPi / 180) && c < std::cos(2 * kPi / 180))) return false;
  f.size = {std::acos(c), 0, 0};
  // The sampled normals must face away from the axis (an outward cone surface).
  for (int r = 0; r < 3; ++r) {
    const V3 v = sub(s.p[i[r]], f.center);
    const V3 radial = normalized(sub(v, scale(axis, dot(v, axis))));
    if (dot(radial, s.n[i[r]]) < 0.5) return false;
  }
  // The base: a sample whose normal runs along the axis gives the base plane's height.
  const int64_t base = sample_along(s, axis, 0.94, rng);
  if (base >= 0) {
    f.size[1] = dot(sub(s.p[size_t(base)], f.center), axis);
    if (!(f.size[1] > 0)) return false;
  }
  const V3 helper = std::fabs(axis[0]) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0};
  const V3 a1 = normalized(cross(axis, helper));
  f.axes = {axis, a1, cross(axis, a1)};
  return true;
}

PrimitiveFit ransac(PrimitiveType type, const Samples& s, const PcaResult& pca, const AnalysisOptions& o, double diag, Random& rng) {
  PrimitiveFit best;
  best.type = type;
  const double thr = o.threshold * diag;
  size_t best_count = 0;
  for (int it = 0; it < o.iterations; ++it) {
    PrimitiveFit f;
    f.type = type;
    const bool ok = type == PrimitiveType::box ? box_hypothesis(s, rng, f)
                    : type == PrimitiveType::ellipsoid ? ellipsoid_hypothesis(s, pca, rng, f)
                                                        : cone_hypothesis(s, rng, f);
    if (!ok) continue;
    size_t count = 0;
    for (const V3& p : s.p) count += distance(f, p) <= thr;
    if (count > best_count) best_count = count, best = f, best.found = true;
  }
  if (!best.found) return best;
  double se = 0;
  for (const V3& p : s.p) {
    const double d = distance(best, p);
    se += d * d;
  }
  best.inliers = double(best_count) / double(s.p.size());
  best.rms = std::sqrt(se / double(s.p.size())) / diag;
  return best;
}

}  // namespace

const char* primitive_name(PrimitiveType t) {
  switch (t) {
    case PrimitiveType::none: return "none";
    case PrimitiveType::box: return "box";
    case PrimitiveType::ellipsoid: return "ellipsoid";
    case PrimitiveType::cone: return "cone";
  }
  return "?";
}

SegmentAnalysis analyze_segment(const Mesh& solid, const AnalysisOptions& o) {
  if (o.samples < 32 || o.samples > 1000000) throw Error("analysis samples must be between 32 and 1M");
  if (o.iterations < 1 || o.iterations > 100000) throw Error("RANSAC iterations must be between 1 and 100000");
  if (!(o.threshold > 0 && o.threshold < 1) || !(o.max_rms > 0 && o.max_rms < 1) || !(o.min_inliers > 0 && o.min_inliers <= 1))
    throw Error("the RANSAC threshold, error bound and inlier share must be in (0, 1)");
  if (!(o.count_scale > 0 && o.count_scale <= 256)) throw Error("the count scale must be in (0, 256]");
  check_consistent(solid);
  SegmentAnalysis a;
  a.diagonal = bounds(solid).diagonal();
  if (solid.triangles.empty() || !(a.diagonal > 0)) throw Error("the segment is empty");
  a.pca = surface_pca(solid);
  Random rng(o.seed);
  Samples s;
  std::vector<uint32_t> tri;
  s.p = sample_surface(solid, {}, o.samples, rng, &tri);
  for (uint32_t t : tri) {
    const float* p0 = &solid.positions[3 * size_t(solid.triangles[3 * size_t(t)])];
    const float* p1 = &solid.positions[3 * size_t(solid.triangles[3 * size_t(t) + 1])];
    const float* p2 = &solid.positions[3 * size_t(solid.triangles[3 * size_t(t) + 2])];
    s.n.push_back(normalized(cross(V3{double(p1[0]) - p0[0], double(p1[1]) - p0[1], double(p1[2]) - p0[2]},
                             V3{double(p2[0]) - p0[0], double(p2[1]) - p0[1], double(p2[2]) - p0[2]})));
  }
  // Extents along the PCA axes, and the flatness check: a segment without thickness has no volume.
  for (int k = 0; k < 3; ++k) {
    double lo = 1e300, hi = -1e300;
    for (size_t v = 0; v < solid.vertex_count(); ++v) {
      const double x = dot(V3{solid.positions[3 * v], solid.positions[3 * v + 1], solid.positions[3 * v + 2]}, a.pca.axes[size_t(k)]);
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    a.extent[size_t(k)] = hi - lo;
  }
  if (a.extent[2] < 1e-6 * a.diagonal) throw Error("the segment is flat: it has no volume to fill");
  a.box = ransac(PrimitiveType::box, s, a.pca, o, a.diagonal, rng);
  a.ellipsoid = ransac(PrimitiveType::ellipsoid, s, a.pca, o, a.diagonal, rng);
  a.cone = ransac(PrimitiveType::cone, s, a.pca, o, a.diagonal, rng);
  double best = 1e300;
  for (const PrimitiveFit* f : {&a.box, &a.ellipsoid, &a.cone})
    if (f->found && f->inliers >= o.min_inliers && f->rms <= o.max_rms && f->rms < best) best = f->rms, a.best = f->type;
  for (int k = 0; k < 3; ++k) a.counts[size_t(k)] = std::clamp(int(std::lround(o.count_scale * a.extent[size_t(k)] / a.diagonal)), 1, 64);
  a.suggestions = rank_patterns(a);
  return a;
}

std::array<PatternKind, 3> rank_patterns(const SegmentAnalysis& a) {
  const double s0 = std::sqrt(std::max(0.0, a.pca.eigenvalues[0])), s1 = std::sqrt(std::max(0.0, a.pca.eigenvalues[1])),
               s2 = std::sqrt(std::max(0.0, a.pca.eigenvalues[2]));
  const bool similar = s2 >= 0.8 * s0;   // three similar spreads
  const bool dominant = s0 >= 1.5 * s1;  // one dominant spread
  switch (a.best) {
    case PrimitiveType::box:
      if (similar) return {PatternKind::crossed_planes, PatternKind::orthogonal_planes, PatternKind::parallel_planes};
      if (dominant) return {PatternKind::parallel_planes, PatternKind::tubes, PatternKind::crossed_planes};
      return {PatternKind::parallel_planes, PatternKind::crossed_planes, PatternKind::orthogonal_planes};
    case PrimitiveType::ellipsoid:
      if (similar) return {PatternKind::rings, PatternKind::spirals, PatternKind::spheres};
      return {PatternKind::rings, PatternKind::spirals, PatternKind::parallel_planes};
    case PrimitiveType::cone: return {PatternKind::spirals, PatternKind::rings, PatternKind::parallel_planes};
    case PrimitiveType::none: break;
  }
  return {PatternKind::random_splines, PatternKind::space_colonization, PatternKind::voronoi};
}

std::string analysis_json(const SegmentAnalysis& a, int indent) {
  auto fit = [](const PrimitiveFit& f) {
    nlohmann::ordered_json j = {{"found", f.found}, {"inliers", f.inliers}, {"rms", f.rms}};
    if (f.found) {
      j[f.type == PrimitiveType::cone ? "apex" : "center"] = f.center;
      j["axes"] = f.axes;
      if (f.type == PrimitiveType::cone) j["half_angle"] = f.size[0], j["base_height"] = f.size[1];
      else j[f.type == PrimitiveType::box ? "half_extents" : "radii"] = f.size;
    }
    return j;
  };
  nlohmann::ordered_json j;
  j["primitive"] = primitive_name(a.best);
  j["fits"] = {{"box", fit(a.box)}, {"ellipsoid", fit(a.ellipsoid)}, {"cone", fit(a.cone)}};
  j["pca"] = {{"mean", a.pca.mean}, {"axes", a.pca.axes}, {"eigenvalues", a.pca.eigenvalues}};
  j["extent"] = a.extent;
  j["diagonal"] = a.diagonal;
  j["counts"] = a.counts;
  j["suggestions"] = nlohmann::ordered_json::array();
  for (PatternKind k : a.suggestions) j["suggestions"].push_back(pattern_name(k));
  return j.dump(indent);
}

}  // namespace formwerk::stylize
