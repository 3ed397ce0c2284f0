// Billboard texture baking (thesis Sec. 3.2.3): every quad gets the colour and alpha of the
// geometry it replaces, rendered orthographically onto the quad's plane with the core rasteriser
// (leaf textures alpha-tested), packed into one power-of-two atlas within a texel budget.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/lod/billboard.h"

namespace formwerk::lod {

// Quads and the triangles of the source mesh whose appearance they carry.
struct BillboardGroup {
  std::vector<Billboard> quads;
  std::vector<uint32_t> source_triangles;
};

struct AtlasInfo {
  int width = 0, height = 0;  // texels
  size_t quads = 0;
};

// Appends every group's quads to `out` as two triangles each, element `element`, with one new
// double-sided, alpha-masked (cutoff 0.5) material "billboards" whose base-colour texture is the
// atlas. Texels go to quads in proportion to their area.
// view_spread_deg > 0: a texel's alpha is the larger of its coverage along the quad's normal and
// the mean coverage over that view and four directions tilted by this angle (oblique projections
// onto the quad, one sample per texel). A billboard is seen from a range of directions, and a thick
// cluster covers more of the screen from an oblique view than along the normal: gaps that most
// views see covered close; nothing the normal view covers is lost. 0 = along the normal only.
// The oblique views are rendered without colour at 1 / oblique_step of the tile's resolution per
// axis and count by what they cover beyond a front view sampled at the same points (so a flat
// cluster, which every tilt sees alike, gains nothing); texels they close take the colour of the
// nearest covered front texel. oblique_step 2 takes about a quarter of the time of 1.
// Throws formwerk::Error for a texel budget outside [1024, 64M], a spread outside [0, 80) or a
// group without source triangles.
AtlasInfo bake_billboards(const Mesh& source, const std::vector<BillboardGroup>& groups, size_t atlas_texels,
                          Mesh& out, uint32_t element, double view_spread_deg = 0, int oblique_step = 1);

}  // namespace formwerk::lod
