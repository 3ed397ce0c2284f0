// Billboard generators (Kratt et al. 2014 / thesis Sec. 3.2.3: basic 2-cross, plane fit, plane-fit
// strip) and the quality measure (Sec. 3.3): coverage after Decoret et al. 2003 extended by invalid
// faces (Eq. 3.1), metaball occlusion after Luft et al. 2008 (Eq. 3.2-3.3), quality (Eq. 3.4).
#include "formwerk/lod/billboard.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "formwerk/core/error.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/repair.h"

namespace formwerk::lod {

namespace {

using V3 = Eigen::Vector3d;
V3 ev(const Point3& p) { return V3(p[0], p[1], p[2]); }
Point3 pt(const V3& v) { return {v.x(), v.y(), v.z()}; }

std::vector<V3> vertices_of(const Mesh& m, const std::vector<uint32_t>& tris) {
  const std::vector<uint32_t> ids = triangle_vertices(m, tris);
  std::vector<V3> out;
  out.reserve(ids.size());
  for (uint32_t v : ids) out.emplace_back(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
  if (out.empty()) throw Error("a billboard needs geometry to approximate");
  return out;
}

// Principal axes (descending variance) of a point set.
void principal_axes(const std::vector<V3>& pts, V3& mean, V3 axes[3]) {
  mean = V3::Zero();
  for (const V3& p : pts) mean += p;
  mean /= double(pts.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const V3& p : pts) c += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c);
  for (int i = 0; i < 3; ++i) axes[i] = es.eigenvectors().col(2 - i);
}

V3 perpendicular(const V3& d) {
  V3 h = std::fabs(d.y()) < 0.9 ? V3(0, 1, 0) : V3(1, 0, 0);
  return d.cross(h).normalized();
}

// The tightest rectangle in the plane (origin o, orthonormal a, b) containing the points' projections.
Billboard bounding_quad(const std::vector<V3>& pts, const V3& o, const V3& a, const V3& b) {
  double amin = std::numeric_limits<double>::max(), amax = -amin, bmin = amin, bmax = -amin;
  for (const V3& p : pts) {
    const double s = (p - o).dot(a), t = (p - o).dot(b);
    amin = std::min(amin, s);
    amax = std::max(amax, s);
    bmin = std::min(bmin, t);
    bmax = std::max(bmax, t);
  }
  // A degenerate extent (points on a line) still gives a usable, thin quad.
  const double pad = 1e-9 * std::max({1.0, amax - amin, bmax - bmin});
  if (amax - amin < pad) amax = amin + pad;
  if (bmax - bmin < pad) bmax = bmin + pad;
  Billboard q;
  q.corner = pt(o + amin * a + bmin * b);
  q.u = pt((amax - amin) * a);
  q.v = pt((bmax - bmin) * b);
  return q;
}

// Main axis from the connector: the mean of the vectors from the connector to the vertices
// (thesis Sec. 3.2.3); falls back to the first principal axis when that mean vanishes.
V3 main_axis(const std::vector<V3>& pts, const V3& connector) {
  V3 m = V3::Zero();
  for (const V3& p : pts) m += p - connector;
  if (m.norm() > 1e-12 * (1 + connector.norm())) return m.normalized();
  V3 mean, ax[3];
  principal_axes(pts, mean, ax);
  return ax[0];
}

// Unit directions across the axis, by decreasing spread of the vertices around it: [0] the widest.
std::array<V3, 2> cross_axis_directions(const std::vector<V3>& pts, const V3& c, const V3& axis) {
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const V3& p : pts) {
    V3 q = (p - c) - (p - c).dot(axis) * axis;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  std::array<V3, 2> out;
  for (int i = 0; i < 2; ++i) {
    V3 d = es.eigenvectors().col(2 - i);
    d = d - d.dot(axis) * axis;
    out[size_t(i)] = d.norm() > 1e-9 ? d.normalized() : (i == 0 ? perpendicular(axis) : axis.cross(perpendicular(axis)));
  }
  return out;
}

}  // namespace

Point3 Billboard::normal() const { return pt(ev(u).cross(ev(v)).normalized()); }
double Billboard::area() const { return ev(u).cross(ev(v)).norm(); }

double Billboard::distance(const Point3& p) const {
  const V3 d = ev(p) - ev(corner), U = ev(u), Vv = ev(v);
  const double uu = U.squaredNorm(), vv = Vv.squaredNorm();
  const double s = uu > 0 ? std::clamp(d.dot(U) / uu, 0.0, 1.0) : 0.0;
  const double t = vv > 0 ? std::clamp(d.dot(Vv) / vv, 0.0, 1.0) : 0.0;
  return (d - s * U - t * Vv).norm();
}

const char* generator_name(BillboardGenerator g) {
  switch (g) {
    case BillboardGenerator::basic_cross: return "basic_cross";
    case BillboardGenerator::plane_fit: return "plane_fit";
    case BillboardGenerator::plane_fit_strip: return "plane_fit_strip";
  }
  return "?";
}

namespace {
BillboardSet basic_cross_of(const std::vector<V3>& pts, const Point3& connector) {
  const V3 c = ev(connector);
  const V3 axis = main_axis(pts, c);
  // The second direction: the principal spread of the vertices across the axis.
  const V3 d2 = cross_axis_directions(pts, c, axis)[0];
  const V3 d3 = axis.cross(d2).normalized();
  BillboardSet s;
  s.generator = BillboardGenerator::basic_cross;
  s.quads = {bounding_quad(pts, c, axis, d2), bounding_quad(pts, c, axis, d3)};
  return s;
}
}  // namespace

BillboardSet basic_cross(const Mesh& m, const std::vector<uint32_t>& tris, const Point3& connector) {
  return basic_cross_of(vertices_of(m, tris), connector);
}

namespace {
BillboardSet plane_fit_of(const std::vector<V3>& pts) {
  V3 mean, ax[3];
  principal_axes(pts, mean, ax);
  BillboardSet s;
  s.generator = BillboardGenerator::plane_fit;
  s.quads = {bounding_quad(pts, mean, ax[0], ax[1].normalized())};
  return s;
}
}  // namespace

BillboardSet plane_fit(const Mesh& m, const std::vector<uint32_t>& tris) { return plane_fit_of(vertices_of(m, tris)); }

namespace {

// One strip for a given width direction w (perpendicular to the axis). Returns the quads and, in
// `residual`, the sum of squared distances of the vertices to their sections' planes.
std::vector<Billboard> strip_along(const std::vector<V3>& pts, const V3& c, const V3& axis, const V3& w, int sections,
                                   double& residual) {
  double tmin = std::numeric_limits<double>::max(), tmax = -tmin, wmin = tmin, wmax = -tmin;
  for (const V3& p : pts) {
    tmin = std::min(tmin, (p - c).dot(axis));
    tmax = std::max(tmax, (p - c).dot(axis));
    wmin = std::min(wmin, (p - c).dot(w));
    wmax = std::max(wmax, (p - c).dot(w));
  }
  const double tstart = std::min(0.0, tmin);
  const double step = (tmax - tstart) / sections;
  if (!(step > 0)) throw Error("a billboard strip needs geometry that extends along its axis");
  std::vector<Billboard> quads;
  residual = 0;
  // The strip's current end line: points P + x w. Each section's plane contains it; its direction d
  // (perpendicular to w) is fitted to the section's vertices by least squares in the plane
  // orthogonal to w, then the quad runs from the line to the section's farthest projection.
  V3 P = c + tstart * axis + wmin * w;
  V3 dir = axis;
  for (int k = 0; k < sections; ++k) {
    const double lo = tstart + k * step, hi = tstart + (k + 1) * step;
    std::vector<V3> sec;
    for (const V3& p : pts) {
      const double t = (p - c).dot(axis);
      if (t >= lo && (t < hi || k + 1 == sections)) sec.push_back(p);
    }
    if (sec.size() >= 2) {
      Eigen::Matrix3d sc = Eigen::Matrix3d::Zero();
      for (const V3& p : sec) {
        V3 q = (p - P) - (p - P).dot(w) * w;
        sc += q * q.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e2(sc);
      V3 d = e2.eigenvectors().col(2);
      d = d - d.dot(w) * w;
      if (d.norm() > 1e-9) {
        d.normalize();
        if (d.dot(dir) < 0) d = -d;  // keep growing away from the connector
        dir = d;
      }
    }
    const V3 n = w.cross(dir).normalized();
    double reach = 0;
    for (const V3& p : sec) {
      reach = std::max(reach, (p - P).dot(dir));
      residual += std::pow((p - P).dot(n), 2);
    }
    if (!(reach > 0)) reach = step;
    Billboard q;
    q.corner = pt(P);
    q.u = pt(std::max(wmax - wmin, 1e-9) * w);
    q.v = pt(reach * dir);
    quads.push_back(q);
    P = P + reach * dir;  // the next section starts at this quad's far edge
  }
  return quads;
}

}  // namespace

namespace {
BillboardSet plane_fit_strip_of(const std::vector<V3>& pts, const Point3& connector, int sections) {
  if (sections < 1 || sections > 64) throw Error("a billboard strip needs 1 to 64 sections");
  const V3 c = ev(connector);
  const V3 axis = main_axis(pts, c);
  // Width direction candidates: the two principal directions of the spread across the axis. A
  // straight, wide frond spreads most along its width; a curved one spreads most along its bend.
  // The candidate whose sections fit their planes better wins.
  const std::array<V3, 2> widths = cross_axis_directions(pts, c, axis);
  BillboardSet s;
  s.generator = BillboardGenerator::plane_fit_strip;
  double best = std::numeric_limits<double>::max();
  for (const V3& w : widths) {
    double residual = 0;
    std::vector<Billboard> quads = strip_along(pts, c, axis, w, sections, residual);
    if (residual < best) {
      best = residual;
      s.quads = std::move(quads);
    }
  }
  return s;
}
}  // namespace

BillboardSet plane_fit_strip(const Mesh& m, const std::vector<uint32_t>& tris, const Point3& connector, int sections) {
  if (sections < 1 || sections > 64) throw Error("a billboard strip needs 1 to 64 sections");
  return plane_fit_strip_of(vertices_of(m, tris), connector, sections);
}

std::array<BillboardSet, 3> all_generators(const Mesh& m, const std::vector<uint32_t>& tris, const Point3& connector,
                                           int sections) {
  if (sections < 1 || sections > 64) throw Error("a billboard strip needs 1 to 64 sections");
  const std::vector<V3> pts = vertices_of(m, tris);
  return {plane_fit_of(pts), basic_cross_of(pts, connector), plane_fit_strip_of(pts, connector, sections)};
}

double coverage(const Mesh& m, const std::vector<uint32_t>& tris, const BillboardSet& b, double epsilon) {
  return coverage(m, tris, std::vector<const BillboardSet*>{&b}, epsilon)[0];
}

std::vector<double> coverage(const Mesh& m, const std::vector<uint32_t>& tris, const std::vector<const BillboardSet*>& sets,
                             double epsilon) {
  if (!(epsilon >= 0) || !std::isfinite(epsilon)) throw Error("epsilon must be a finite number >= 0");
  // Distinct vertices (a vertex's distance to a quad is computed once however many faces share
  // it), each face's corners as indices into them, and each face's area vector (area x normal).
  const std::vector<uint32_t> ids = triangle_vertices(m, tris);
  std::vector<V3> verts;
  verts.reserve(ids.size());
  for (uint32_t v : ids) verts.emplace_back(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
  std::vector<std::array<uint32_t, 3>> corners(tris.size());
  std::vector<V3> area_vector(tris.size());
  // Mesh vertex -> index into `ids`: a table over the id range when that is compact, else a search.
  const uint32_t lo = ids.empty() ? 0 : ids.front();
  const size_t range = ids.empty() ? 0 : size_t(ids.back() - lo) + 1;
  std::vector<uint32_t> table;
  if (range <= std::max<size_t>(4096, 16 * ids.size())) {
    table.assign(range, 0);
    for (size_t i = 0; i < ids.size(); ++i) table[ids[i] - lo] = uint32_t(i);
  }
  auto local = [&](uint32_t v) {
    return table.empty() ? uint32_t(std::lower_bound(ids.begin(), ids.end(), v) - ids.begin()) : table[v - lo];
  };
  for (size_t i = 0; i < tris.size(); ++i) {
    for (int k = 0; k < 3; ++k) corners[i][k] = local(m.triangles[3 * size_t(tris[i]) + k]);
    const V3 &p0 = verts[corners[i][0]], &p1 = verts[corners[i][1]], &p2 = verts[corners[i][2]];
    area_vector[i] = 0.5 * (p1 - p0).cross(p2 - p0);
  }
  // Per quad, what Billboard::distance and normal() compute, once.
  struct Prepared {
    V3 corner, u, v, n;
    double uu, vv;
  };
  auto distance = [](const Prepared& q, const V3& x) {
    const V3 d = x - q.corner;
    const double s = q.uu > 0 ? std::clamp(d.dot(q.u) / q.uu, 0.0, 1.0) : 0.0;
    const double t = q.vv > 0 ? std::clamp(d.dot(q.v) / q.vv, 0.0, 1.0) : 0.0;
    return (d - s * q.u - t * q.v).norm();
  };
  std::vector<double> out;
  std::vector<double> dist;  // vertex x quad
  for (const BillboardSet* b : sets) {
    if (b->quads.empty()) {
      out.push_back(0);
      continue;
    }
    std::vector<Prepared> qs;
    for (const Billboard& q : b->quads) {
      const V3 U = ev(q.u), Vv = ev(q.v);
      qs.push_back({ev(q.corner), U, Vv, ev(q.normal()), U.squaredNorm(), Vv.squaredNorm()});
    }
    const size_t nq = qs.size();
    dist.resize(verts.size() * nq);
    for (size_t v = 0; v < verts.size(); ++v)
      for (size_t q = 0; q < nq; ++q) dist[v * nq + q] = distance(qs[q], verts[v]);
    double valid = 0, total = 0;
    for (size_t i = 0; i < tris.size(); ++i) {
      // Nearest quad: the smallest largest-vertex distance.
      size_t best = 0;
      double best_d = std::numeric_limits<double>::max();
      for (size_t q = 0; q < nq; ++q) {
        const double d = std::max({dist[corners[i][0] * nq + q], dist[corners[i][1] * nq + q], dist[corners[i][2] * nq + q]});
        if (d < best_d) {
          best_d = d;
          best = q;
        }
      }
      const double projected = std::fabs(area_vector[i].dot(qs[best].n));
      total += projected;
      if (best_d <= epsilon) valid += projected;
    }
    out.push_back(total > 0 ? valid / total : 0);
  }
  return out;
}

OcclusionField::OcclusionField(std::vector<Point3> generators, double r) : points_(std::move(generators)), radius_(r) {
  if (!(r > 0) || !std::isfinite(r)) throw Error("the occlusion influence radius must be a positive number");
  if (points_.empty()) return;
  std::array<double, 3> hi{};
  for (int k = 0; k < 3; ++k) {
    origin_[k] = hi[k] = points_[0][k];
    for (const Point3& p : points_) {
      origin_[k] = std::min(origin_[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
    dims_[k] = std::max(1, std::min(256, int((hi[k] - origin_[k]) / r) + 1));
    // At least the radius wide, so the 27 cells around a query hold every generator in reach.
    cell_size_[k] = std::max(r, (hi[k] - origin_[k]) / dims_[k] * (1 + 1e-12));
  }
  cells_.assign(size_t(dims_[0]) * dims_[1] * dims_[2], {});
  for (uint32_t i = 0; i < points_.size(); ++i)
    cells_[(size_t(cell_of(points_[i][0], 0)) * dims_[1] + cell_of(points_[i][1], 1)) * dims_[2] + cell_of(points_[i][2], 2)]
        .push_back(i);
  if (points_.size() > kExactGenerators) {
    // Splat every generator's kernel onto a grid spanning the generators' bounds plus r.
    const double step = r / 6;
    size_t voxels = 1;
    for (int k = 0; k < 3; ++k) {
      g_origin_[k] = origin_[k] - r;
      g_dims_[k] = int(std::ceil((hi[k] - origin_[k] + 2 * r) / step)) + 1;
      voxels *= size_t(g_dims_[k]);
    }
    if (voxels <= (size_t(1) << 22)) {  // 16 MB of floats at most; otherwise stay exact
      g_step_ = step;
      grid_.assign(voxels, 0.f);
      const int reach = 6;
      const double r2 = r * r;
      for (const Point3& p : points_) {
        int c[3];
        for (int k = 0; k < 3; ++k) c[k] = int(std::lround((p[k] - g_origin_[k]) / step));
        for (int x = std::max(0, c[0] - reach); x <= std::min(g_dims_[0] - 1, c[0] + reach); ++x)
          for (int y = std::max(0, c[1] - reach); y <= std::min(g_dims_[1] - 1, c[1] + reach); ++y)
            for (int z = std::max(0, c[2] - reach); z <= std::min(g_dims_[2] - 1, c[2] + reach); ++z) {
              const double dx = g_origin_[0] + x * step - p[0], dy = g_origin_[1] + y * step - p[1],
                           dz = g_origin_[2] + z * step - p[2];
              const double d2 = dx * dx + dy * dy + dz * dz;
              if (d2 < r2) {
                const double f = 1 - d2 / r2;
                grid_[(size_t(x) * g_dims_[1] + y) * g_dims_[2] + z] += float(f * f);
              }
            }
      }
    }
  }
  for (const Point3& p : points_) d_max_ = std::max(d_max_, field_value(p));
}

double OcclusionField::field_value(const Point3& q) const {
  if (grid_.empty()) return density(q);
  int i[3];
  double f[3];
  for (int k = 0; k < 3; ++k) {
    const double x = (q[k] - g_origin_[k]) / g_step_;
    if (!(x >= 0) || x >= g_dims_[k] - 1) return 0;  // outside the splatted bounds: no generator in reach
    i[k] = int(x);
    f[k] = x - i[k];
  }
  double sum = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const double w = (a ? f[0] : 1 - f[0]) * (b ? f[1] : 1 - f[1]) * (c ? f[2] : 1 - f[2]);
        sum += w * grid_[(size_t(i[0] + a) * g_dims_[1] + (i[1] + b)) * g_dims_[2] + (i[2] + c)];
      }
  return sum;
}

int OcclusionField::cell_of(double x, int axis) const {
  int c = int(std::floor((x - origin_[axis]) / cell_size_[axis]));
  return std::min(dims_[axis] - 1, std::max(0, c));
}

double OcclusionField::density(const Point3& q) const {
  if (points_.empty()) return 0;
  const int cx = cell_of(q[0], 0), cy = cell_of(q[1], 1), cz = cell_of(q[2], 2);
  const double r2 = radius_ * radius_;
  double sum = 0;
  for (int x = std::max(0, cx - 1); x <= std::min(dims_[0] - 1, cx + 1); ++x)
    for (int y = std::max(0, cy - 1); y <= std::min(dims_[1] - 1, cy + 1); ++y)
      for (int z = std::max(0, cz - 1); z <= std::min(dims_[2] - 1, cz + 1); ++z)
        for (uint32_t i : cells_[(size_t(x) * dims_[1] + y) * dims_[2] + z]) {
          const Point3& p = points_[i];
          const double d2 = (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]);
          if (d2 < r2) {
            const double f = 1 - d2 / r2;
            sum += f * f;
          }
        }
  return sum;
}

double OcclusionField::occlusion(const Point3& q) const {
  if (d_max_ <= 0) return 0;
  const double d = field_value(q);
  return d <= 0 ? 0 : (d >= d_max_ ? 1 : d / d_max_);
}

double OcclusionField::mean_occlusion(const Mesh& m, const std::vector<uint32_t>& tris) const {
  if (tris.empty()) throw Error("mean occlusion of no geometry");
  double s = 0;
  for (uint32_t t : tris) {
    Point3 c{0, 0, 0};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) c[k] += m.positions[3 * m.triangles[3 * size_t(t) + i] + k] / 3.0;
    s += occlusion(c);
  }
  return s / double(tris.size());
}

std::vector<double> OcclusionField::triangle_occlusion(const Mesh& m) const {
  std::vector<double> out(m.triangle_count());
  constexpr size_t kChunk = 4096;
  parallel_for((out.size() + kChunk - 1) / kChunk, [&](size_t chunk) {
    for (size_t t = chunk * kChunk; t < std::min(out.size(), (chunk + 1) * kChunk); ++t) {
      Point3 c{0, 0, 0};
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) c[k] += m.positions[3 * m.triangles[3 * t + i] + k] / 3.0;
      out[t] = occlusion(c);
    }
  });
  return out;
}

double quality(const Mesh& m, const std::vector<uint32_t>& tris, const BillboardSet& b, double epsilon,
               const std::vector<double>* sigma) {
  const double c = coverage(m, tris, b, epsilon);
  if (!sigma) return c;
  if (tris.empty()) throw Error("mean occlusion of no geometry");
  double s = 0;
  for (uint32_t t : tris) s += (*sigma)[t];
  return c * s / double(tris.size());
}

double quality(const Mesh& m, const std::vector<uint32_t>& tris, const BillboardSet& b, double epsilon,
               const OcclusionField* field) {
  const double c = coverage(m, tris, b, epsilon);
  return field ? field->mean_occlusion(m, tris) * c : c;
}

}  // namespace formwerk::lod
