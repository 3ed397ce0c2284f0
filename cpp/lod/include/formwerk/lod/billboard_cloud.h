// Adaptive billboard clouds for botanical trees (thesis chapter 3): the iterative optimisation that
// replaces sub-graphs of the tree's skeleton by billboards until each meets the quality threshold,
// under a maximum error (epsilon) and/or a triangle budget, with textures baked from the original.
#pragma once
#include <array>
#include <cstddef>
#include <memory>
#include <string>

#include "formwerk/core/mesh.h"

namespace formwerk::lod {

struct LodOptions {
  double epsilon = 0.01;            // epsilon, unit-cube units: faces within it of a billboard are valid
                                    // (thesis LoD 1/2/3: 0.01, 0.025, 0.035)
  double quality_threshold = 0.7;   // quality a sub-graph needs to become billboards, (0, 1]: Eq. 3.4
                                    // divided by the whole tree's mean occlusion (capped at 1), so an
                                    // averagely occluded sub-graph needs this coverage, a more occluded
                                    // one less; without occlusion it is the coverage C(B) itself
  size_t triangle_budget = 0;       // 0 = none; otherwise at most this many triangles (a quad counts 2),
                                    // filled by top-down refinement of the sub-graphs with the largest
                                    // error (epsilon and the threshold are not used then)
  bool occlusion = true;            // weight quality by metaball occlusion (Sec. 3.3.1); off = coverage only
  double influence_radius = 0.01;   // metaball influence radius r, unit-cube units (thesis: 0.01); at
                                    // least twice the median leaf size is used, so leaves overlap
  double initial_size = 0.3;        // initial sub-graph bounding-box diagonal, unit-cube units (Sec. 3.2.2)
  int strip_sections = 3;           // sections of the plane-fit strip generator
  size_t atlas_texels = 1 << 20;    // texel budget of the billboard atlas (default 1 megapixel)
  double keep_wood_radius = 0.004;  // wood thicker than this (unit-cube units) stays polygonal; thinner
                                    // twigs inside billboarded sub-graphs are baked into the billboards
                                    // (under a budget: the thickest wood within a tenth of the budget)
  double wood_error = 0.5;          // the kept wood is simplified by edge collapse within this
                                    // fraction of epsilon (quadric distance, Garland-Heckbert; half,
                                    // as its opaque outline is seen from every side where the
                                    // billboards' error hides in the foliage); 0 = kept as it is.
                                    // Not under a budget, where the kept wood is a tenth of it
  double bake_view_spread = 45;     // degrees: billboard alpha is at least the mean coverage over the
                                    // quad's normal and four views tilted by this much, so gaps that
                                    // most views see covered close (0 = along the normal only)
};

struct LodStats {
  size_t triangles = 0;              // all triangles of the result (a billboard quad is 2)
  size_t billboards = 0;             // quads
  std::array<size_t, 3> by_generator{0, 0, 0};  // sub-graphs per generator: basic cross, plane fit, strip
  size_t wood_triangles = 0;         // polygonal wood kept
  size_t leaf_triangles = 0;         // polygonal foliage kept (sub-graphs no billboard set could represent)
  size_t subgraphs = 0;              // billboarded sub-graphs
  size_t leaves = 0;                 // leaves of the input (disconnected leaf geometry)
  size_t leaf_prototypes = 0;        // distinct leaf shapes among them (the rest are rigid copies)
  int atlas_width = 0, atlas_height = 0;
  double epsilon = 0;                // epsilon used, unit-cube units (under a budget: the floor of the
                                     // per-sub-graph epsilon, 0.12 x its extent)
  double quality_threshold = 0;      // threshold used (0 under a budget, where none applies)
  double mean_quality = 0;           // over billboarded sub-graphs
  double seconds = 0;                // whole build of this level
  double bake_seconds = 0;           // of which texture baking
};

struct LodResult {
  Mesh mesh;  // elements "wood", "leaves", "billboards"; billboards use one alpha-masked atlas material
  LodStats stats;
};

// Throws formwerk::Error for an empty model, a model without foliage, or absurd options.
LodResult build_billboard_cloud(const Mesh& tree, const LodOptions& options = {});

// The same for several levels of one tree: the analysis (wood/leaf split, skeleton graph, leaf
// occlusion) is done once, in the constructor, and shared by every build(). The tree must outlive
// the builder. The constructor throws formwerk::Error for an empty model or one without foliage.
class BillboardCloudBuilder {
 public:
  explicit BillboardCloudBuilder(const Mesh& tree);
  ~BillboardCloudBuilder();
  BillboardCloudBuilder(const BillboardCloudBuilder&) = delete;
  BillboardCloudBuilder& operator=(const BillboardCloudBuilder&) = delete;
  LodResult build(const LodOptions& options);  // throws formwerk::Error for absurd options

 private:
  struct Analysis;
  std::unique_ptr<Analysis> a_;
};

// JSON object of the statistics (the per-level entry of the CLI's report.json).
std::string lod_stats_json(const LodStats& stats, int indent = 2);

}  // namespace formwerk::lod
