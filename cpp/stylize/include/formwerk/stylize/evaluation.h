// Fidelity of a stylized segment (the targets for thesis chapter 4): how closely the
// pattern's parts keep the segment's silhouette, and whether they stay inside it.
#pragma once
#include "formwerk/core/mesh.h"

namespace formwerk::stylize {

struct StylizationFidelity {
  double silhouette_f1 = 0;      // mean over the views of the F1 of covered pixels, parts vs segment
  double silhouette_f1_min = 0;  // the worst view's
  double outside = 0;            // the largest distance of a part's vertex outside the segment,
                                 // fraction of its bounding-box diagonal (0 = all inside)
};

// Orthographic views along the first `views` Poisson-disk directions (minimum distance 0.1 on the
// sphere) framing the segment, at resolution x resolution. The solid must be closed. Throws
// formwerk::Error for empty meshes or absurd options.
StylizationFidelity stylization_fidelity(const Mesh& solid, const Mesh& parts, int views = 24, int resolution = 256);

}  // namespace formwerk::stylize
