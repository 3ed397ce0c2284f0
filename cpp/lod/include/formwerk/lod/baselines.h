// Impostors that web developers use today, built with the same texture baking as the billboard
// clouds so that the benchmark compares like with like: crossed quads (with an optional top card)
// and a k-means billboard cloud after Behrendt et al. 2005 (thesis Sec. 2 and Fig. 3.6).
#pragma once
#include <cstddef>
#include <cstdint>

#include "formwerk/core/mesh.h"

namespace formwerk::lod {

struct CrossedQuadsOptions {
  int quads = 2;                    // vertical quads through the vertical axis, 1..16, evenly rotated
  bool top_card = false;            // plus one horizontal quad at the crown's mid height
  size_t atlas_texels = 1 << 20;    // texel budget of the atlas (default 1 megapixel)
  double bake_view_spread = 45;     // degrees, as LodOptions::bake_view_spread (the same baking)
};

// Quads spanning the whole model (+y up), each baked from the whole model. Element "billboards".
// Throws formwerk::Error for an empty model or options out of range.
Mesh crossed_quads(const Mesh& tree, const CrossedQuadsOptions& options = {});

struct KMeansCloudOptions {
  size_t triangle_budget = 1600;    // at most this many triangles: budget / 2 clusters, one quad each
  int iterations = 12;              // Lloyd iterations after k-means++ seeding
  uint64_t seed = 1;                // k-means++ seeding
  size_t atlas_texels = 1 << 20;
  double bake_view_spread = 45;     // degrees, as LodOptions::bake_view_spread
};

// k-means clustering of the triangle centroids (Behrendt et al. cluster the model's vertices), one
// least-squares plane quad per cluster bounding its triangles, baked from them. Wood and leaves alike.
Mesh kmeans_billboard_cloud(const Mesh& tree, const KMeansCloudOptions& options = {});

}  // namespace formwerk::lod
