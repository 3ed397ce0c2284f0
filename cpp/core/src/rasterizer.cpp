// Scan-conversion by edge functions over each triangle's bounding box (Pineda 1988), homogeneous
// near-plane clipping, perspective-correct texture coordinates, per-sample depth buffering.
#include "formwerk/core/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formwerk/core/error.h"

namespace formwerk {

namespace {
Vec3 camera_axis(const Vec3& a) {
  double n = std::sqrt(dot(a, a));
  if (!(n > 0)) throw Error("camera vectors must be non-zero");
  return {a[0] / n, a[1] / n, a[2] / n};
}
}  // namespace

Camera Camera::look_at(const Vec3& eye, const Vec3& target, const Vec3& up) {
  Vec3 f = camera_axis(sub(target, eye));
  Vec3 s = cross(f, up);
  if (dot(s, s) < 1e-24) throw Error("camera up vector is parallel to the view direction");
  s = camera_axis(s);
  Vec3 u = cross(s, f);
  Camera c;
  c.view = {s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0,
            -dot(s, eye), -dot(u, eye), dot(f, eye), 1};
  c.set_orthographic(-1, 1, -1, 1, 0.01, 100);
  return c;
}

Camera& Camera::set_orthographic(double l, double r, double b, double t, double n, double f) {
  if (!(r > l && t > b && f > n)) throw Error("orthographic camera needs right > left, top > bottom, far > near");
  projection = {2 / (r - l), 0, 0, 0, 0, 2 / (t - b), 0, 0, 0, 0, -2 / (f - n), 0,
                -(r + l) / (r - l), -(t + b) / (t - b), -(f + n) / (f - n), 1};
  orthographic = true;
  return *this;
}

Camera& Camera::set_perspective(double fovy_deg, double aspect, double n, double f) {
  if (!(fovy_deg > 0 && fovy_deg < 180 && aspect > 0 && n > 0 && f > n))
    throw Error("perspective camera needs 0 < fov < 180 degrees, aspect > 0, 0 < near < far");
  double t = 1.0 / std::tan(fovy_deg * kPi / 360.0);
  projection = {t / aspect, 0, 0, 0, 0, t, 0, 0, 0, 0, (f + n) / (n - f), -1, 0, 0, 2 * f * n / (n - f), 0};
  orthographic = false;
  return *this;
}

Camera Camera::orthographic_fit(const Bounds& bounds, const Vec3& toward_eye, double aspect) {
  if (bounds.empty) throw Error("cannot frame an empty mesh");
  Vec3 d = camera_axis(toward_eye);
  Vec3 c = bounds.center();
  double r = std::max(bounds.diagonal() / 2, 1e-12);
  Vec3 eye{c[0] + 2 * r * d[0], c[1] + 2 * r * d[1], c[2] + 2 * r * d[2]};
  Vec3 up = std::fabs(d[1]) > 0.999 ? Vec3{0, 0, -1} : Vec3{0, 1, 0};
  Camera cam = look_at(eye, c, up);
  double w = aspect >= 1 ? r * aspect : r, h = aspect >= 1 ? r : r / aspect;
  cam.set_orthographic(-w, w, -h, h, r * 0.5, r * 3.5);
  return cam;
}

size_t RasterResult::covered_pixels() const {
  return size_t(std::count_if(coverage.begin(), coverage.end(), [](float c) { return c > 0; }));
}
double RasterResult::covered_area() const {
  double s = 0;
  for (float c : coverage) s += c;
  return s;
}

namespace {

struct ClipVertex {
  double x, y, z, w;  // clip space
  double u, v;        // texture coordinates
};

// Window-space vertex with perspective-correct attribute terms.
struct ScreenVertex {
  double x, y, z;   // window x, y (y down) and NDC depth
  double inv_w;     // 1 / w_clip (1 for orthographic)
  double u_w, v_w;  // u / w, v / w
};

// Bilinear, repeat wrap; v = 0 at the image top. Only channels [first, 4) are filled (alpha alone
// suffices for the alpha test).
void sample_texture(const Texture& t, double u, double v, float out[4], int first = 0) {
  const double x = (u - std::floor(u)) * t.width - 0.5, y = (v - std::floor(v)) * t.height - 0.5;
  const int xf = int(std::floor(x)), yf = int(std::floor(y));
  const double fx = x - xf, fy = y - yf;
  auto wrap = [](int i, int n) { return i < 0 ? i + n : (i >= n ? i - n : i); };
  const size_t x0 = size_t(wrap(xf, t.width)), x1 = size_t(wrap(xf + 1, t.width));
  const size_t y0 = size_t(wrap(yf, t.height)), y1 = size_t(wrap(yf + 1, t.height));
  const uint8_t* r0 = &t.rgba[y0 * size_t(t.width) * 4];
  const uint8_t* r1 = &t.rgba[y1 * size_t(t.width) * 4];
  const double w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
  for (int c = first; c < 4; ++c)
    out[c] = float((w00 * r0[x0 * 4 + c] + w10 * r0[x1 * 4 + c] + w01 * r1[x0 * 4 + c] + w11 * r1[x1 * 4 + c]) / 255.0);
}

}  // namespace

RasterResult rasterize(const Mesh& mesh, const Camera& camera, const RasterOptions& o) {
  if (o.width <= 0 || o.height <= 0 || o.width > 16384 || o.height > 16384)
    throw Error("raster size must be between 1 and 16384 pixels per side");
  if (o.samples_per_axis < 1 || o.samples_per_axis > 64) throw Error("samples per axis must be between 1 and 64");
  const int n = o.samples_per_axis;
  const size_t W = size_t(o.width), H = size_t(o.height), S = size_t(n) * n;
  if (W * H * S > (size_t(1) << 28)) throw Error("raster too large (width x height x samples above 268M)");
  check_consistent(mesh);

  const Mat4 pv = multiply(camera.projection, camera.view);
  const size_t nv = mesh.vertex_count();
  std::vector<ClipVertex> clip(nv);
  for (size_t v = 0; v < nv; ++v) {
    auto c = transform(pv, {mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2], 1.0});
    clip[v] = {c[0], c[1], c[2], c[3], mesh.uvs.empty() ? 0.0 : mesh.uvs[2 * v], mesh.uvs.empty() ? 0.0 : mesh.uvs[2 * v + 1]};
  }

  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> sdepth(W * H * S, inf);
  std::vector<int32_t> stri(W * H * S, -1);
  std::vector<float> scolor(o.shade_color ? W * H * S * 4 : 0, 0.f);

  // Coarse depth per 8x8-pixel block: once every sample of a block is covered, the largest depth
  // in it bounds what a later fragment must beat there; a triangle whose nearest depth is farther
  // than that bound in every block it touches cannot change any sample and is skipped (exact).
  constexpr size_t kBlock = 8;
  const size_t BW = (W + kBlock - 1) / kBlock, BH = (H + kBlock - 1) / kBlock;
  std::vector<uint32_t> block_covered(BW * BH, 0);
  std::vector<float> block_max(BW * BH, inf);
  auto block_samples = [&](size_t bx, size_t by) {
    return uint32_t((std::min(W, (bx + 1) * kBlock) - bx * kBlock) * (std::min(H, (by + 1) * kBlock) - by * kBlock) * S);
  };
  auto block_depth_max = [&](size_t bx, size_t by) {
    float m = -inf;
    for (size_t y = by * kBlock; y < std::min(H, (by + 1) * kBlock); ++y)
      for (size_t x = bx * kBlock; x < std::min(W, (bx + 1) * kBlock); ++x)
        for (size_t k = 0; k < S; ++k) m = std::max(m, sdepth[(y * W + x) * S + k]);
    return m;
  };

  auto to_screen = [&](const ClipVertex& c) {
    double iw = 1.0 / c.w;
    return ScreenVertex{(c.x * iw + 1) * 0.5 * double(W), (1 - c.y * iw) * 0.5 * double(H), c.z * iw, iw, c.u * iw, c.v * iw};
  };

  // Front to back (by the centroid's depth), so that the depth test rejects most hidden samples
  // before their texture is read. Depth ties still go to the lower triangle index.
  std::vector<double> sample_offset(static_cast<size_t>(n));  // sample positions within a pixel, per axis
  for (int i = 0; i < n; ++i) sample_offset[size_t(i)] = (i + 0.5) / n;

  std::vector<uint32_t> order(mesh.triangle_count());
  if (o.coverage_only) {
    for (size_t t = 0; t < order.size(); ++t) order[t] = uint32_t(t);  // any order covers the same samples
  } else {
    std::vector<std::pair<double, uint32_t>> keyed(order.size());
    for (size_t t = 0; t < order.size(); ++t) {
      double z = 0;
      for (int i = 0; i < 3; ++i) {
        const ClipVertex& c = clip[mesh.triangles[3 * t + i]];
        z += c.w > 1e-12 ? c.z / c.w : -1.0;
      }
      keyed[t] = {z, uint32_t(t)};
    }
    std::sort(keyed.begin(), keyed.end());
    for (size_t i = 0; i < order.size(); ++i) order[i] = keyed[i].second;
  }
  for (const uint32_t t : order) {
    const Material* mat = mesh.materials.empty() ? nullptr : &mesh.materials[mesh.material_of(t)];
    const Texture* tex = (mat && mat->base_color_texture >= 0 && !mesh.uvs.empty()) ? &mesh.textures[mat->base_color_texture] : nullptr;
    const bool alpha_test = o.alpha_test && mat && mat->alpha_mask;

    // Clip against the near plane (z >= -w) and w > 0 (Sutherland-Hodgman in clip space).
    ClipVertex poly[4];
    int count = 0;
    ClipVertex in[3] = {clip[mesh.triangles[3 * t]], clip[mesh.triangles[3 * t + 1]], clip[mesh.triangles[3 * t + 2]]};
    for (int i = 0; i < 3; ++i) {
      const ClipVertex& a = in[i];
      const ClipVertex& b = in[(i + 1) % 3];
      double da = a.z + a.w, db = b.z + b.w;
      if (da >= 0) poly[count++] = a;
      if ((da >= 0) != (db >= 0)) {
        double s = da / (da - db);
        poly[count++] = {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.z + s * (b.z - a.z), a.w + s * (b.w - a.w),
                         a.u + s * (b.u - a.u), a.v + s * (b.v - a.v)};
      }
    }
    if (count < 3) continue;
    bool behind = false;
    for (int i = 0; i < count; ++i) behind |= !(poly[i].w > 1e-12);
    if (behind) continue;

    for (int fan = 1; fan + 1 < count; ++fan) {
      ScreenVertex v0 = to_screen(poly[0]), v1 = to_screen(poly[fan]), v2 = to_screen(poly[fan + 1]);
      // Signed area in window space (y down): negative means counter-clockwise in NDC = front.
      double area = (v1.x - v0.x) * (v2.y - v0.y) - (v1.y - v0.y) * (v2.x - v0.x);
      if (area == 0 || !std::isfinite(area)) continue;
      if (o.cull_back_faces && area > 0) continue;
      if (area < 0) {
        std::swap(v1, v2);
        area = -area;
      }
      const ScreenVertex* V[3] = {&v0, &v1, &v2};
      double minx = std::min({v0.x, v1.x, v2.x}), maxx = std::max({v0.x, v1.x, v2.x});
      double miny = std::min({v0.y, v1.y, v2.y}), maxy = std::max({v0.y, v1.y, v2.y});
      long x0 = std::max(0L, long(std::floor(minx))), x1 = std::min(long(W) - 1, long(std::floor(maxx)));
      long y0 = std::max(0L, long(std::floor(miny))), y1 = std::min(long(H) - 1, long(std::floor(maxy)));
      if (x0 > x1 || y0 > y1) continue;
      if (o.coverage_only) {
        bool covered = true;  // every block it touches is full already
        for (size_t by = size_t(y0) / kBlock; covered && by <= size_t(y1) / kBlock; ++by)
          for (size_t bx = size_t(x0) / kBlock; covered && bx <= size_t(x1) / kBlock; ++bx)
            covered = block_covered[by * BW + bx] == block_samples(bx, by);
        if (covered) continue;
      } else {
        const double zmin = std::min({v0.z, v1.z, v2.z});
        bool hidden = true;
        for (size_t by = size_t(y0) / kBlock; hidden && by <= size_t(y1) / kBlock; ++by)
          for (size_t bx = size_t(x0) / kBlock; hidden && bx <= size_t(x1) / kBlock; ++bx)
            hidden = double(block_max[by * BW + bx]) < zmin;
        if (hidden) continue;
      }
      // Edge i is opposite vertex i: from V[(i+1)%3] to V[(i+2)%3].
      // Each edge function is evaluated from the edge's lexicographically smaller end, so the two
      // triangles sharing an edge compute bitwise-opposite values and a sample on the edge can never
      // be lost to rounding by both: e(s) = sign * (dx * (s.y - base.y) - dy * (s.x - base.x)).
      double ex[3], ey[3], bx[3], by[3], sign[3];
      bool owns_tie[3];
      for (int i = 0; i < 3; ++i) {
        const ScreenVertex& a = *V[(i + 1) % 3];
        const ScreenVertex& b = *V[(i + 2) % 3];
        const double dx = b.x - a.x, dy = b.y - a.y;
        // Antisymmetric in the edge direction: of two triangles sharing an edge, exactly one owns it.
        owns_tie[i] = dy > 0 || (dy == 0 && dx < 0);
        const bool from_a = a.x < b.x || (a.x == b.x && a.y < b.y);
        ex[i] = from_a ? dx : -dx;
        ey[i] = from_a ? dy : -dy;
        bx[i] = from_a ? a.x : b.x;
        by[i] = from_a ? a.y : b.y;
        sign[i] = from_a ? 1.0 : -1.0;
      }
      const double inv_area = 1.0 / area;
      const double sey[3] = {sign[0] * ey[0], sign[1] * ey[1], sign[2] * ey[2]};
      const double dz02 = v0.z - v2.z, dz12 = v1.z - v2.z;
      const double zdx = -(sey[0] * dz02 + sey[1] * dz12) * inv_area;
      for (long py = y0; py <= y1; ++py)
        for (int sj = 0; sj < n; ++sj) {
          const double sy = double(py) + sample_offset[size_t(sj)];
          // Span of this sample row inside all three half-planes, widened by far more than the
          // rounding of either formula (a margin relative to the terms' magnitude); edges nearly
          // parallel to the row do not narrow it. The exact test below decides every sample, so
          // the span only saves work (thin triangles have large bounding boxes).
          double lo = double(x0), hi = double(x1) + 1;
          for (int i = 0; i < 3; ++i) {
            const double slope = -sign[i] * ey[i];  // de/dsx
            const double at0 = sign[i] * (ex[i] * (sy - by[i]) + ey[i] * bx[i]);  // e at sx = 0
            const double scale = std::fabs(ex[i] * (sy - by[i])) + std::fabs(ey[i]) * (std::fabs(bx[i]) + 2.0 * double(W) + 2.0);
            if (std::fabs(slope) > 1e-6) {
              const double cross_at = -at0 / slope, margin = 1e-9 * scale / std::fabs(slope) + 1e-9;
              if (slope > 0) lo = std::max(lo, cross_at - margin);
              else hi = std::min(hi, cross_at + margin);
            } else if (slope == 0 && at0 < -1e-9 * scale) {
              hi = lo - 1;  // parallel edge with the row outside
            }
          }
          if (!(hi >= lo)) continue;
          // Sample columns c (at x = (c + 0.5) / n) within [lo, hi].
          const long c_first = long(x0) * n, c_last = (long(x1) + 1) * n - 1;
          const long c0 = std::max(c_first, long(std::ceil(lo * n - 0.5))), c1 = std::min(c_last, long(std::floor(hi * n - 0.5)));
          if (c0 > c1) continue;
          // The row's part of each edge function, hoisted: e = sign * (row - ey * (sx - bx)).
          // sign * (r - ey * (sx - bx)) == (sign * r) - (sign * ey) * (sx - bx) exactly (sign is +-1).
          const double row[3] = {sign[0] * (ex[0] * (sy - by[0])), sign[1] * (ex[1] * (sy - by[1])), sign[2] * (ex[2] * (sy - by[2]))};
          // Depth along the row as a linear function of sx (the barycentric interpolation, expanded).
          const double zrow = v2.z + ((row[0] + sey[0] * bx[0]) * dz02 + (row[1] + sey[1] * bx[1]) * dz12) * inv_area;
          long px = c0 / n;
          int si = int(c0 - px * n);
          for (long col = c0; col <= c1; ++col, (++si == n ? (si = 0, ++px) : 0)) {
              const double sx = double(px) + sample_offset[size_t(si)];
              const double b[3] = {row[0] - sey[0] * (sx - bx[0]), row[1] - sey[1] * (sx - bx[1]), row[2] - sey[2] * (sx - bx[2])};
              if (b[0] < 0 || b[1] < 0 || b[2] < 0) continue;
              if ((b[0] == 0 && !owns_tie[0]) || (b[1] == 0 && !owns_tie[1]) || (b[2] == 0 && !owns_tie[2])) continue;
              const double z = zrow + zdx * sx;
              if (z < -1.0 - 1e-12 || z > 1.0) continue;  // outside the near/far range
              const size_t idx = ((py * W + size_t(px)) * S) + size_t(sj) * n + size_t(si);
              if (o.coverage_only && stri[idx] >= 0) continue;  // covered already
              if (o.coverage_only && !alpha_test) {
                stri[idx] = int32_t(t);
                ++block_covered[size_t(py) / kBlock * BW + size_t(px) / kBlock];
                continue;
              }
              if (!(z < sdepth[idx]) && !(z == sdepth[idx] && t < uint32_t(stri[idx]))) continue;
              const double l0 = b[0] * inv_area, l1 = b[1] * inv_area, l2 = 1.0 - l0 - l1;
              float rgba[4] = {1, 1, 1, 1};
              if (mat)
                for (int c = 0; c < 4; ++c) rgba[c] = mat->base_color[c];
              if (tex) {
                const double iw = l0 * v0.inv_w + l1 * v1.inv_w + l2 * v2.inv_w;
                const double u = (l0 * v0.u_w + l1 * v1.u_w + l2 * v2.u_w) / iw;
                const double v = (l0 * v0.v_w + l1 * v1.v_w + l2 * v2.v_w) / iw;
                float texel[4] = {1, 1, 1, 1};
                const int first = o.shade_color ? 0 : 3;
                sample_texture(*tex, u, v, texel, first);
                for (int c = first; c < 4; ++c) rgba[c] *= texel[c];
              }
              if (alpha_test && rgba[3] < mat->alpha_cutoff) continue;
              if (o.coverage_only) {
                const size_t qx = size_t(px) / kBlock, qy = size_t(py) / kBlock;
                stri[idx] = int32_t(t);
                ++block_covered[qy * BW + qx];
                continue;
              }
              if (sdepth[idx] == inf) {
                const size_t qx = size_t(px) / kBlock, qy = size_t(py) / kBlock;
                sdepth[idx] = float(z);
                if (++block_covered[qy * BW + qx] == block_samples(qx, qy)) block_max[qy * BW + qx] = block_depth_max(qx, qy);
              }
              sdepth[idx] = float(z);
              stri[idx] = int32_t(t);
              if (o.shade_color)
                for (int c = 0; c < 4; ++c) scolor[idx * 4 + c] = c == 3 ? 1.f : rgba[c];
            }
        }
    }
  }

  RasterResult r;
  r.width = o.width;
  r.height = o.height;
  if (o.coverage_only) {
    r.coverage.assign(W * H, 0.f);
    for (size_t p = 0; p < W * H; ++p) {
      size_t covered = 0;
      for (size_t s = 0; s < S; ++s) covered += stri[p * S + s] >= 0;
      r.coverage[p] = float(double(covered) / double(S));
    }
    return r;
  }
  r.depth.assign(W * H, inf);
  r.element_id.assign(W * H, -1);
  r.triangle_id.assign(W * H, -1);
  r.coverage.assign(W * H, 0.f);
  if (o.shade_color) r.color.assign(W * H * 4, 0);
  for (size_t p = 0; p < W * H; ++p) {
    size_t covered = 0;
    float best = inf;
    int32_t best_tri = -1;
    double col[4] = {0, 0, 0, 0};
    for (size_t s = 0; s < S; ++s) {
      size_t idx = p * S + s;
      if (stri[idx] < 0) continue;
      ++covered;
      if (sdepth[idx] < best) {
        best = sdepth[idx];
        best_tri = stri[idx];
      }
      if (o.shade_color)
        for (int c = 0; c < 4; ++c) col[c] += scolor[idx * 4 + c];
    }
    if (!covered) continue;
    r.depth[p] = best;
    r.triangle_id[p] = best_tri;
    r.element_id[p] = int32_t(mesh.element_of(size_t(best_tri)));
    r.coverage[p] = float(double(covered) / double(S));
    if (o.shade_color)
      for (int c = 0; c < 4; ++c) r.color[p * 4 + c] = uint8_t(std::lround(std::clamp(col[c] / double(S), 0.0, 1.0) * 255));
  }
  return r;
}

}  // namespace formwerk
