// Texture baking for billboards: each quad is rendered from its normal side with an orthographic
// camera spanning the quad, so the atlas tile holds what the replaced geometry looks like there.
#include "formwerk/lod/billboard_atlas.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/core/transform.h"
#include "formwerk/core/vec.h"

namespace formwerk::lod {

namespace {


// The given triangles of `src` as a mesh of their own (materials and textures kept).
Mesh subset(const Mesh& src, const std::vector<uint32_t>& tris) {
  Mesh m;
  m.materials = src.materials;
  m.textures = src.textures;
  if (m.materials.empty()) m.materials.push_back(Material{"default"});
  std::vector<int64_t> remap(src.vertex_count(), -1);
  for (uint32_t t : tris) {
    for (int i = 0; i < 3; ++i) {
      const uint32_t v = src.triangles[3 * size_t(t) + i];
      if (remap[v] < 0) {
        remap[v] = int64_t(m.vertex_count());
        m.positions.insert(m.positions.end(), &src.positions[3 * v], &src.positions[3 * v] + 3);
        if (!src.uvs.empty()) m.uvs.insert(m.uvs.end(), &src.uvs[2 * v], &src.uvs[2 * v] + 2);
      }
      m.triangles.push_back(uint32_t(remap[v]));
    }
    m.material_ids.push_back(src.material_of(t));
  }
  return m;
}

}  // namespace

AtlasInfo bake_billboards(const Mesh& source, const std::vector<BillboardGroup>& groups, size_t atlas_texels,
                          Mesh& out, uint32_t element, double view_spread_deg, int oblique_step) {
  if (oblique_step < 1 || oblique_step > 4) throw Error("the oblique view step must be between 1 and 4");
  if (!(view_spread_deg >= 0 && view_spread_deg < 80)) throw Error("the baking view spread must be in [0, 80) degrees");
  if (atlas_texels < 1024 || atlas_texels > (size_t(1) << 26)) throw Error("the atlas texel budget must be between 1024 and 64M");
  for (const BillboardGroup& g : groups)
    if (g.source_triangles.empty() && !g.quads.empty()) throw Error("a billboard group has no geometry to bake");
  struct Tile {
    Billboard q;
    size_t group;
    int w = 0, h = 0, x = 0, y = 0;
  };
  std::vector<Tile> tiles;
  double total_area = 0;
  for (size_t i = 0; i < groups.size(); ++i)
    for (const Billboard& q : groups[i].quads) {
      tiles.push_back({q, i});
      total_area += q.area();
    }
  // Tiles sized by their share of the budget (packing loses some space), packed in shelves.
  const double usable = 0.85 * double(atlas_texels);
  for (Tile& t : tiles) {
    const double lu = norm(t.q.u), lv = norm(t.q.v);
    const double texels = std::max(16.0, usable * t.q.area() / std::max(total_area, 1e-300));
    t.w = std::clamp(int(std::sqrt(texels * lu / std::max(lv, 1e-300))), 2, 2048);
    t.h = std::clamp(int(texels / t.w), 2, 2048);
  }
  std::vector<size_t> by_height(tiles.size());
  for (size_t i = 0; i < tiles.size(); ++i) by_height[i] = i;
  auto sort_tiles = [&] {
    std::stable_sort(by_height.begin(), by_height.end(), [&](size_t a, size_t b) { return tiles[a].h > tiles[b].h; });
  };
  sort_tiles();
  // Square power-of-two atlas within the budget; tiles shrink until the shelves fit.
  int atlas_w = 32;
  while (size_t(atlas_w) * 2 * size_t(atlas_w) * 2 <= atlas_texels) atlas_w *= 2;
  const int atlas_h = atlas_w;
  for (int attempt = 0; attempt < 60; ++attempt) {
    int x = 1, y = 1, row_h = 0;
    for (size_t i : by_height) {
      Tile& t = tiles[i];
      t.w = std::min(t.w, atlas_w - 2);
      t.h = std::min(t.h, atlas_h - 2);
      if (x + t.w + 1 > atlas_w) {
        x = 1;
        y += row_h + 1;
        row_h = 0;
      }
      t.x = x;
      t.y = y;
      x += t.w + 1;
      row_h = std::max(row_h, t.h);
    }
    if (y + row_h + 1 <= atlas_h) break;
    if (attempt == 59) throw Error("the billboard atlas cannot hold " + std::to_string(tiles.size()) + " quads; raise the texel budget");
    for (Tile& t : tiles) {
      t.w = std::max(2, int(t.w * 0.92));
      t.h = std::max(2, int(t.h * 0.92));
    }
    sort_tiles();
  }
  Texture atlas;
  atlas.name = "billboard_atlas";
  atlas.width = atlas_w;
  atlas.height = atlas_h;
  atlas.rgba.assign(size_t(atlas_w) * atlas_h * 4, 0);
  std::vector<Mesh> sources(groups.size());
  std::vector<double> depth(groups.size(), 0);
  parallel_for(groups.size(), [&](size_t i) {
    if (!groups[i].quads.empty()) {
      sources[i] = subset(source, groups[i].source_triangles);
      depth[i] = bounds(sources[i]).diagonal() + 1e-9;
    }
  });
  // Tiles bake in parallel into disjoint atlas regions; colour sums per tile, added in order.
  std::vector<uint8_t> uncoloured(size_t(atlas_w) * atlas_h, 1);  // no front-view colour for the texel
  std::vector<std::array<double, 4>> tile_sums(tiles.size(), {0, 0, 0, 0});
  parallel_for(tiles.size(), [&](size_t ti) {
    const Tile& t = tiles[ti];
    double* mean_rgb = tile_sums[ti].data();
    double& opaque = tile_sums[ti][3];
    const Mesh& src = sources[t.group];
    const double d = depth[t.group];
    const Point3 n = t.q.normal();
    const Vec3 center{t.q.corner[0] + 0.5 * (t.q.u[0] + t.q.v[0]), t.q.corner[1] + 0.5 * (t.q.u[1] + t.q.v[1]),
                      t.q.corner[2] + 0.5 * (t.q.u[2] + t.q.v[2])};
    const Vec3 eye{center[0] + n[0] * 2 * d, center[1] + n[1] * 2 * d, center[2] + n[2] * 2 * d};
    const double lu = norm(t.q.u), lv = norm(t.q.v);
    Camera cam = Camera::look_at(eye, center, {t.q.v[0] / lv, t.q.v[1] / lv, t.q.v[2] / lv});
    cam.set_orthographic(-lu / 2, lu / 2, -lv / 2, lv / 2, 0.5 * d, 3.5 * d);
    RasterOptions ro;
    ro.width = t.w;
    ro.height = t.h;
    ro.samples_per_axis = 2;
    ro.shade_color = true;
    const RasterResult front = rasterize(src, cam, ro);
    // What the oblique views cover beyond the front view, measured at 1 / oblique_step of the
    // tile's resolution against a front view sampled at the same points (so a flat cluster, which
    // every tilt sees alike, gains nothing), without colour.
    std::vector<float> gain;  // per tile texel: mean oblique coverage minus the front's, >= 0
    if (view_spread_deg > 0) {
      // Oblique projections onto the quad's plane (a shear in eye space) from four directions
      // tilted by the spread towards +-u and +-v.
      const double k = std::tan(view_spread_deg * kPi / 180.0);
      const double z0 = -2 * d;  // the quad's plane in eye space
      const double shears[4][2] = {{k, 0}, {-k, 0}, {0, k}, {0, -k}};
      RasterOptions low;
      low.width = std::max(1, (t.w + oblique_step - 1) / oblique_step);
      low.height = std::max(1, (t.h + oblique_step - 1) / oblique_step);
      low.samples_per_axis = 1;
      low.coverage_only = true;  // the same covered samples as a depth-tested render, without sorting
      const RasterResult front_low = rasterize(src, cam, low);
      std::vector<double> mean(size_t(low.width) * low.height, 0.0);
      for (const auto& sh : shears) {
        Mat4 S = identity_matrix();
        S[8] = sh[0];
        S[12] = -sh[0] * z0;
        S[9] = sh[1];
        S[13] = -sh[1] * z0;
        Camera tilted = cam;
        tilted.projection = multiply(cam.projection, S);
        const RasterResult img = rasterize(src, tilted, low);
        for (size_t p = 0; p < mean.size(); ++p) mean[p] += 0.25 * img.coverage[p];
      }
      for (size_t p = 0; p < mean.size(); ++p) mean[p] = std::max(0.0, mean[p] - front_low.coverage[p]);
      // Bilinear upsampling to the tile (texel centres aligned).
      gain.assign(size_t(t.w) * t.h, 0.f);
      const double sx = double(low.width) / t.w, sy = double(low.height) / t.h;
      const auto g = [&](int x, int y) { return mean[size_t(y) * low.width + x]; };
      for (int yy = 0; yy < t.h; ++yy) {
        const double fy = std::clamp((yy + 0.5) * sy - 0.5, 0.0, double(low.height - 1));
        const int y0 = int(fy), y1 = std::min(y0 + 1, low.height - 1);
        const double wy = fy - y0;
        for (int xx = 0; xx < t.w; ++xx) {
          const double fx = std::clamp((xx + 0.5) * sx - 0.5, 0.0, double(low.width - 1));
          const int x0 = int(fx), x1 = std::min(x0 + 1, low.width - 1);
          const double wx = fx - x0;
          gain[size_t(yy) * t.w + xx] =
              float((1 - wy) * ((1 - wx) * g(x0, y0) + wx * g(x1, y0)) + wy * ((1 - wx) * g(x0, y1) + wx * g(x1, y1)));
        }
      }
    }
    // Colour: the front view's where it covers the texel; texels that only the oblique views close
    // take the colour of the nearest covered front texel (breadth-first dilation).
    const size_t tn = size_t(t.w) * t.h;
    std::vector<int32_t> source_texel(tn, -1);
    std::vector<size_t> queue;
    for (size_t p = 0; p < tn; ++p)
      if (front.color[p * 4 + 3] > 0) source_texel[p] = int32_t(p), queue.push_back(p);
    if (!gain.empty())
      for (size_t qi = 0; qi < queue.size(); ++qi) {
        const size_t p = queue[qi];
        const int x = int(p % size_t(t.w)), y = int(p / size_t(t.w));
        const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[1] < 0 || q[0] >= t.w || q[1] >= t.h) continue;
          const size_t np = size_t(q[1]) * t.w + q[0];
          if (source_texel[np] < 0) source_texel[np] = source_texel[p], queue.push_back(np);
        }
      }
    for (int yy = 0; yy < t.h; ++yy)
      for (int xx = 0; xx < t.w; ++xx) {
        const size_t p = size_t(yy) * t.w + xx;
        uint8_t* dst = &atlas.rgba[(size_t(t.y + yy) * atlas_w + t.x + xx) * 4];
        double a = front.color[p * 4 + 3] / 255.0;
        // 1 front view and 4 oblique ones: alpha is at least the mean over the five, with the
        // oblique coverage estimated as the front's plus the measured gain.
        if (!gain.empty()) a = std::min(1.0, a + 0.8 * gain[p]);
        if (source_texel[p] >= 0) {
          const uint8_t* s = &front.color[size_t(source_texel[p]) * 4];
          const double as = s[3] / 255.0;
          for (int k2 = 0; k2 < 3; ++k2) dst[k2] = uint8_t(std::min(255.0, s[k2] / as));
          uncoloured[size_t(t.y + yy) * atlas_w + t.x + xx] = 0;
        }
        dst[3] = uint8_t(std::lround(a * 255));
        if (a > 0.5 && source_texel[p] >= 0) {
          for (int k2 = 0; k2 < 3; ++k2) mean_rgb[k2] += dst[k2];
          opaque += 1;
        }
      }
  });
  double mean_rgb[3] = {0, 0, 0}, opaque = 0;
  for (const auto& ts : tile_sums) {
    for (int k = 0; k < 3; ++k) mean_rgb[k] += ts[k];
    opaque += ts[3];
  }
  // Texels without a colour of their own (empty space; a tile no front texel covers) take the mean
  // foliage colour, so that mip-mapping does not darken edges.
  if (opaque > 0)
    for (size_t p = 0; p < atlas.rgba.size(); p += 4)
      if (uncoloured[p / 4])
        for (int k = 0; k < 3; ++k) atlas.rgba[p + k] = uint8_t(mean_rgb[k] / opaque);
  if (out.materials.empty()) {
    out.materials.push_back(Material{"default"});
    out.material_ids.assign(out.triangle_count(), 0);
  }
  const uint32_t material = uint32_t(out.materials.size());
  Material bm{"billboards"};
  bm.base_color_texture = int(out.textures.size());
  bm.alpha_mask = true;
  bm.alpha_cutoff = 0.5f;
  bm.double_sided = true;
  out.materials.push_back(bm);
  out.textures.push_back(std::move(atlas));
  const bool had_normals = !out.normals.empty() || out.positions.empty();
  const bool had_uvs = !out.uvs.empty() || out.positions.empty();
  if (!had_normals) throw Error("bake_billboards needs an output mesh with normals (or an empty one)");
  if (!had_uvs) out.uvs.assign(out.vertex_count() * 2, 0.f);
  if (out.element_ids.size() < out.triangle_count()) out.element_ids.resize(out.triangle_count(), 0);
  while (out.element_names.size() <= element) out.element_names.push_back("billboards");
  for (const Tile& t : tiles) {
    const Point3 n = t.q.normal();
    const uint32_t base = uint32_t(out.vertex_count());
    const Point3& c = t.q.corner;
    const Point3 corners[4] = {c,
                               {c[0] + t.q.u[0], c[1] + t.q.u[1], c[2] + t.q.u[2]},
                               {c[0] + t.q.u[0] + t.q.v[0], c[1] + t.q.u[1] + t.q.v[1], c[2] + t.q.u[2] + t.q.v[2]},
                               {c[0] + t.q.v[0], c[1] + t.q.v[1], c[2] + t.q.v[2]}};
    // Image x runs along u, image rows from the v end (top) to the corner (bottom).
    const float u0 = float(t.x) / atlas_w, u1 = float(t.x + t.w) / atlas_w;
    const float v_top = float(t.y) / atlas_h, v_bottom = float(t.y + t.h) / atlas_h;
    const float uv[8] = {u0, v_bottom, u1, v_bottom, u1, v_top, u0, v_top};
    for (int k = 0; k < 4; ++k) {
      out.positions.insert(out.positions.end(), {float(corners[k][0]), float(corners[k][1]), float(corners[k][2])});
      out.normals.insert(out.normals.end(), {float(n[0]), float(n[1]), float(n[2])});
      out.uvs.insert(out.uvs.end(), {uv[2 * k], uv[2 * k + 1]});
    }
    out.triangles.insert(out.triangles.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    out.element_ids.insert(out.element_ids.end(), {element, element});
    out.material_ids.insert(out.material_ids.end(), {material, material});
  }
  AtlasInfo info;
  info.width = atlas_w;
  info.height = atlas_h;
  info.quads = tiles.size();
  return info;
}

}  // namespace formwerk::lod
