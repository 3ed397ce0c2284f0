// Baseline impostors for the level-of-detail benchmark: crossed quads and a k-means billboard cloud.
#include "formwerk/lod/baselines.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/transform.h"
#include "formwerk/core/vec.h"
#include "formwerk/lod/billboard.h"
#include "formwerk/lod/billboard_atlas.h"

namespace formwerk::lod {

namespace {

std::vector<uint32_t> all_triangles(const Mesh& m) {
  std::vector<uint32_t> t(m.triangle_count());
  for (size_t i = 0; i < t.size(); ++i) t[i] = uint32_t(i);
  return t;
}

Mesh empty_output() {
  Mesh m;
  m.element_names = {"billboards"};
  return m;
}

void check_tree(const Mesh& tree) {
  check_consistent(tree);
  if (tree.triangles.empty()) throw Error("the model is empty");
  if (!(bounds(tree).diagonal() > 0)) throw Error("the model has no extent");
}

}  // namespace

Mesh crossed_quads(const Mesh& tree, const CrossedQuadsOptions& o) {
  if (o.quads < 1 || o.quads > 16) throw Error("crossed quads: between 1 and 16 quads");
  check_tree(tree);
  const std::vector<uint32_t> tris = all_triangles(tree);
  const Bounds b = bounds(tree);
  const Vec3 c = b.center();
  BillboardGroup g;
  g.source_triangles = tris;
  for (int k = 0; k < o.quads; ++k) {
    const double th = kPi * k / o.quads;
    const double a[3] = {std::cos(th), 0, std::sin(th)};
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (size_t v = 0; v < tree.vertex_count(); ++v) {
      const double s = (tree.positions[3 * v] - c[0]) * a[0] + (tree.positions[3 * v + 2] - c[2]) * a[2];
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    Billboard q;
    q.corner = {c[0] + lo * a[0], b.min[1], c[2] + lo * a[2]};
    q.u = {(hi - lo) * a[0], 0, (hi - lo) * a[2]};
    q.v = {0, b.max[1] - b.min[1], 0};
    g.quads.push_back(q);
  }
  if (o.top_card) {
    // At the mid height of the crown: the upper two thirds of the model's height.
    const double y = b.min[1] + (b.max[1] - b.min[1]) * (2.0 / 3.0);
    Billboard q;
    q.corner = {b.min[0], y, b.max[2]};
    q.u = {b.max[0] - b.min[0], 0, 0};
    q.v = {0, 0, -(b.max[2] - b.min[2])};  // u x v points up
    g.quads.push_back(q);
  }
  Mesh out = empty_output();
  bake_billboards(tree, {g}, o.atlas_texels, out, 0, o.bake_view_spread);
  return out;
}

Mesh kmeans_billboard_cloud(const Mesh& tree, const KMeansCloudOptions& o) {
  if (o.triangle_budget < 2) throw Error("k-means billboard cloud: the budget must allow one quad (2 triangles)");
  if (o.iterations < 0 || o.iterations > 1000) throw Error("k-means billboard cloud: iterations must be in [0, 1000]");
  check_tree(tree);
  const size_t n = tree.triangle_count();
  std::vector<float> pts(3 * n);
  for (size_t t = 0; t < n; ++t)
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) pts[3 * t + k] += tree.positions[3 * tree.triangles[3 * t + i] + k] / 3.f;
  const size_t k = std::min(n, o.triangle_budget / 2);
  // k-means++ seeding.
  Random rng(o.seed);
  std::vector<float> centers;
  std::vector<float> d2(n, std::numeric_limits<float>::max());
  size_t first = size_t(rng.below(n));
  centers.insert(centers.end(), &pts[3 * first], &pts[3 * first] + 3);
  auto update = [&](const float* cc) {
    double total = 0;
    for (size_t t = 0; t < n; ++t) {
      const float dx = pts[3 * t] - cc[0], dy = pts[3 * t + 1] - cc[1], dz = pts[3 * t + 2] - cc[2];
      d2[t] = std::min(d2[t], dx * dx + dy * dy + dz * dz);
      total += d2[t];
    }
    return total;
  };
  double total = update(&centers[0]);
  while (centers.size() / 3 < k && total > 0) {
    double r = rng.uniform() * total;
    size_t pick = n - 1;
    for (size_t t = 0; t < n; ++t) {
      r -= d2[t];
      if (r <= 0) {
        pick = t;
        break;
      }
    }
    centers.insert(centers.end(), &pts[3 * pick], &pts[3 * pick] + 3);
    total = update(&centers[centers.size() - 3]);
  }
  const size_t kk = centers.size() / 3;
  std::vector<uint32_t> label(n, 0);
  for (int it = 0; it <= o.iterations; ++it) {
    for (size_t t = 0; t < n; ++t) {
      float best = std::numeric_limits<float>::max();
      for (size_t c = 0; c < kk; ++c) {
        const float dx = pts[3 * t] - centers[3 * c], dy = pts[3 * t + 1] - centers[3 * c + 1],
                    dz = pts[3 * t + 2] - centers[3 * c + 2];
        const float d = dx * dx + dy * dy + dz * dz;
        if (d < best) best = d, label[t] = uint32_t(c);
      }
    }
    if (it == o.iterations) break;
    std::vector<double> sum(3 * kk, 0);
    std::vector<size_t> count(kk, 0);
    for (size_t t = 0; t < n; ++t) {
      ++count[label[t]];
      for (int a = 0; a < 3; ++a) sum[3 * label[t] + a] += pts[3 * t + a];
    }
    for (size_t c = 0; c < kk; ++c)
      if (count[c])
        for (int a = 0; a < 3; ++a) centers[3 * c + a] = float(sum[3 * c + a] / double(count[c]));
  }
  std::vector<BillboardGroup> groups(kk);
  for (size_t t = 0; t < n; ++t) groups[label[t]].source_triangles.push_back(uint32_t(t));
  std::vector<BillboardGroup> kept;
  for (BillboardGroup& g : groups) {
    if (g.source_triangles.empty()) continue;
    try {
      g.quads = plane_fit(tree, g.source_triangles).quads;
    } catch (const Error&) {
      continue;  // a cluster without extent
    }
    kept.push_back(std::move(g));
  }
  Mesh out = empty_output();
  bake_billboards(tree, kept, o.atlas_texels, out, 0, o.bake_view_spread);
  return out;
}

}  // namespace formwerk::lod
