// CPU rasteriser: depth, element id, triangle id, coverage and colour buffers, for visibility,
// projected areas, texture baking and silhouette precision/recall in later modules.
// Conventions: pixel (x, y) covers [x, x+1] x [y, y+1] in window coordinates with y = 0 at the top
// row; pixel centres are at (x + 0.5, y + 0.5). A sample is inside a triangle when it lies in its
// interior, or exactly on an edge that a direction-dependent tie-break (a top-left style fill rule)
// assigns to it, so two triangles sharing an edge never both cover a sample on it.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/core/transform.h"

namespace formwerk {

struct Camera {
  Mat4 view{};        // world -> eye (camera looks down -z)
  Mat4 projection{};  // eye -> clip
  bool orthographic = true;

  // Eye at `eye` looking at `target`; `up` must not be parallel to the view direction.
  static Camera look_at(const Vec3& eye, const Vec3& target, const Vec3& up);
  // Orthographic box [left, right] x [bottom, top] in eye space, near/far distances in front of the eye.
  Camera& set_orthographic(double left, double right, double bottom, double top, double near_dist,
                           double far_dist);
  // Vertical field of view in degrees, aspect = width / height.
  Camera& set_perspective(double fovy_deg, double aspect, double near_dist, double far_dist);
  // An orthographic camera placed on the side `toward_eye` points to (a unit direction from the
  // model's centre to the eye), framing the bounds' circumscribed sphere on the image's shorter
  // side. Used for view-direction sampling.
  static Camera orthographic_fit(const Bounds& bounds, const Vec3& toward_eye, double aspect = 1.0);
};

struct RasterOptions {
  int width = 256;              // pixels
  int height = 256;             // pixels
  int samples_per_axis = 1;     // coverage: n x n samples per pixel (1 = binary coverage)
  bool cull_back_faces = false;
  bool alpha_test = true;       // discard texels of alpha-masked materials below their cutoff
  bool shade_color = false;     // fill the colour buffer (base colour x texture, unlit)
  // Only `coverage` is filled (depth, ids and colour stay empty) and no depth test is made: the
  // same covered samples, sooner (projected areas; a triangle over fully covered blocks is skipped).
  bool coverage_only = false;
};

struct RasterResult {
  int width = 0;
  int height = 0;
  std::vector<float> depth;          // per pixel: NDC depth in [-1, 1] of the nearest sample, +inf = empty
  std::vector<int32_t> element_id;   // per pixel: element of the front-most covered sample, -1 = none
  std::vector<int32_t> triangle_id;  // per pixel: triangle of the front-most covered sample, -1 = none
  std::vector<float> coverage;       // per pixel: fraction of samples covered, in [0, 1]
  std::vector<uint8_t> color;        // RGBA8 per pixel when shade_color (premultiplied by coverage alpha)

  size_t covered_pixels() const;  // pixels with coverage > 0
  double covered_area() const;    // sum of coverage, in pixels
};

// Projects and rasterises all triangles. Throws formwerk::Error for non-positive or absurd sizes
// (more than 16384 per side or 64 samples per axis).
RasterResult rasterize(const Mesh& mesh, const Camera& camera, const RasterOptions& options = {});

}  // namespace formwerk
