#include "distance_field.h"

#include <algorithm>
#include <cmath>

#include "formwerk/core/vec.h"

namespace formwerk::stylize {

namespace {

Vec3 vertex(const Mesh& m, uint32_t i) { return {m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]}; }

}  // namespace

DistanceField::DistanceField(const Mesh& solid) : solid_(solid), tree_(solid) {
  normals_.resize(solid.triangle_count());
  for (size_t t = 0; t < solid.triangle_count(); ++t) {
    const Vec3 a = vertex(solid, solid.triangles[3 * t]), b = vertex(solid, solid.triangles[3 * t + 1]),
               c = vertex(solid, solid.triangles[3 * t + 2]);
    normals_[t] = normalized(cross(sub(b, a), sub(c, a)));
  }
}

double DistanceField::depth(const Vec3& p) const {
  const ClosestPoint c = tree_.closest_point(p);
  if (c.distance <= 0) return 0;
  // The side from the nearest triangle's normal where the nearest point lies inside that triangle;
  // near its edges and corners (where a face normal can point the wrong way) by ray parity.
  const size_t t = c.triangle;
  const Vec3 a = vertex(solid_, solid_.triangles[3 * t]), b = vertex(solid_, solid_.triangles[3 * t + 1]),
             d = vertex(solid_, solid_.triangles[3 * t + 2]);
  const Vec3 n = cross(sub(b, a), sub(d, a));
  const double area2 = dot(n, n);
  bool interior = false;
  if (area2 > 0) {
    const Vec3 q = c.point;
    const double u = dot(cross(sub(b, q), sub(d, q)), n) / area2, v = dot(cross(sub(d, q), sub(a, q)), n) / area2;
    interior = std::min({u, v, 1 - u - v}) > 1e-3;
  }
  bool inside;
  if (interior)
    inside = dot(sub(p, c.point), normals_[t]) < 0;
  else
    inside = tree_.inside(p);
  return inside ? c.distance : -c.distance;
}

Vec3 DistanceField::push_inside(const Vec3& p, double d) const {
  Vec3 x = p, best = p;
  double best_depth = depth(p);
  if (best_depth >= d) return p;
  for (int step = 0; step < 6; ++step) {
    const ClosestPoint c = tree_.closest_point(x);
    const double s = depth(x);
    // Inward: away from the nearest point when inside, towards it (and beyond) when outside; on the
    // surface (where that direction is rounding noise) against the face's normal.
    Vec3 in = s > 0 ? normalized(sub(x, c.point)) : normalized(sub(c.point, x));
    if (c.distance <= 1e-9 * d) in = scale(normals_[c.triangle], -1);
    x = add(c.point, scale(in, d * 1.02));
    const double now = depth(x);
    if (now > best_depth) best_depth = now, best = x;
    if (now >= d) return x;
  }
  return best;
}

bool DistanceField::crossing(const Vec3& a, const Vec3& b, Vec3& hit) const {
  const Vec3 dir = sub(b, a);
  const double len = norm(dir);
  if (!(len > 0)) return false;
  const auto h = tree_.first_hit(a, scale(dir, 1 / len));
  if (!h || h->distance > len) return false;
  hit = h->point;
  return true;
}

std::vector<Vec3> catmull_rom(const std::vector<Vec3>& controls, double step) {
  std::vector<Vec3> out;
  if (controls.size() < 2) return controls;
  auto at = [&](long i) { return controls[size_t(std::clamp(i, 0L, long(controls.size()) - 1))]; };
  for (size_t i = 0; i + 1 < controls.size(); ++i) {
    // Centripetal parameterisation (alpha = 1/2): no cusps or self-intersections within a segment.
    Vec3 p0 = at(long(i) - 1), p1 = at(long(i)), p2 = at(long(i) + 1), p3 = at(long(i) + 2);
    if (i == 0) p0 = sub(scale(p1, 2), p2);                     // mirrored ends
    if (i + 2 >= controls.size()) p3 = sub(scale(p2, 2), p1);
    const double t0 = 0, t1 = t0 + std::sqrt(std::max(norm(sub(p1, p0)), 1e-12)),
                 t2 = t1 + std::sqrt(std::max(norm(sub(p2, p1)), 1e-12)), t3 = t2 + std::sqrt(std::max(norm(sub(p3, p2)), 1e-12));
    const int n = std::max(1, int(std::ceil(norm(sub(p2, p1)) / step)));
    for (int k = 0; k < n; ++k) {
      const double t = t1 + (t2 - t1) * k / n;
      auto lerp = [](const Vec3& a, const Vec3& b, double ta, double tb, double s) {
        return add(scale(a, (tb - s) / (tb - ta)), scale(b, (s - ta) / (tb - ta)));
      };
      const Vec3 a1 = lerp(p0, p1, t0, t1, t), a2 = lerp(p1, p2, t1, t2, t), a3 = lerp(p2, p3, t2, t3, t);
      const Vec3 b1 = lerp(a1, a2, t0, t2, t), b2 = lerp(a2, a3, t1, t3, t);
      out.push_back(lerp(b1, b2, t1, t2, t));
    }
  }
  out.push_back(controls.back());
  return out;
}

Mesh sweep_tube(const std::vector<Vec3>& in_centres, const std::vector<double>& in_radii, int sides) {
  std::vector<Vec3> c;
  std::vector<double> r;
  for (size_t i = 0; i < in_centres.size(); ++i) {
    // Rings closer than a twentieth of the radius would round onto each other in float.
    if (!c.empty() && norm(sub(in_centres[i], c.back())) < 0.05 * in_radii[i]) continue;
    c.push_back(in_centres[i]);
    r.push_back(in_radii[i]);
  }
  Mesh m;
  if (c.size() < 2 || sides < 3) return m;
  // Tangents: central differences; the first frame from the axis least aligned with the tangent,
  // then each frame is the previous one rotated onto the next tangent (parallel transport).
  std::vector<Vec3> tangent(c.size());
  for (size_t i = 0; i < c.size(); ++i)
    tangent[i] = normalized(sub(c[std::min(i + 1, c.size() - 1)], c[i ? i - 1 : 0]));
  Vec3 t0 = tangent[0];
  Vec3 helper = std::fabs(t0[0]) < 0.6 ? Vec3{1, 0, 0} : std::fabs(t0[1]) < 0.6 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
  Vec3 normal = normalized(cross(t0, helper));
  for (size_t i = 0; i < c.size(); ++i) {
    if (i > 0) {
      const Vec3 axis = cross(tangent[i - 1], tangent[i]);
      const double s = norm(axis), co = dot(tangent[i - 1], tangent[i]);
      if (s > 1e-12) {  // Rodrigues rotation of the normal about axis by the angle between tangents
        const Vec3 k = scale(axis, 1 / s);
        const double angle = std::atan2(s, co);
        normal = add(add(scale(normal, std::cos(angle)), scale(cross(k, normal), std::sin(angle))),
                     scale(k, dot(k, normal) * (1 - std::cos(angle))));
      }
      normal = normalized(sub(normal, scale(tangent[i], dot(normal, tangent[i]))));  // against drift
    }
    const Vec3 binormal = cross(tangent[i], normal);
    for (int s = 0; s < sides; ++s) {
      const double ph = 2 * kPi * s / sides;
      const Vec3 p = add(c[i], scale(add(scale(normal, std::cos(ph)), scale(binormal, std::sin(ph))), r[i]));
      m.positions.insert(m.positions.end(), {float(p[0]), float(p[1]), float(p[2])});
    }
  }
  const uint32_t n = uint32_t(sides);
  for (uint32_t i = 0; i + 1 < c.size(); ++i)
    for (uint32_t s = 0; s < n; ++s) {
      const uint32_t a = i * n + s, b = i * n + (s + 1) % n, a2 = a + n, b2 = b + n;
      m.triangles.insert(m.triangles.end(), {a, b, b2, a, b2, a2});
    }
  // Caps: a centre vertex per end, fanned.
  const uint32_t first = uint32_t(m.vertex_count()), last = first + 1, top = uint32_t(c.size() - 1) * n;
  for (const Vec3& p : {c.front(), c.back()}) m.positions.insert(m.positions.end(), {float(p[0]), float(p[1]), float(p[2])});
  for (uint32_t s = 0; s < n; ++s) {
    m.triangles.insert(m.triangles.end(), {first, (s + 1) % n, s});
    m.triangles.insert(m.triangles.end(), {last, top + s, top + (s + 1) % n});
  }
  return m;
}

}  // namespace formwerk::stylize
