#include "formwerk/core/normalize.h"

#include <algorithm>

#include "formwerk/core/error.h"

namespace formwerk {

UnitCubeTransform normalize_to_unit_cube(Mesh& mesh) {
  Bounds b = bounds(mesh);
  if (b.empty) throw Error("cannot normalise an empty mesh");
  auto e = b.extent();
  double longest = std::max({e[0], e[1], e[2]});
  if (!(longest > 0)) throw Error("cannot normalise a mesh of zero size");
  UnitCubeTransform tr;
  tr.scale = 1.0 / longest;
  // Centre the box in [0,1]^3: p_unit = (p - offset) * scale with offset = centre - 0.5 / scale.
  auto c = b.center();
  for (int k = 0; k < 3; ++k) tr.offset[k] = c[k] - 0.5 * longest;
  for (size_t v = 0; v < mesh.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k)
      mesh.positions[3 * v + k] = float((mesh.positions[3 * v + k] - tr.offset[k]) * tr.scale);
  return tr;
}

void apply_inverse(Mesh& mesh, const UnitCubeTransform& tr) {
  for (size_t v = 0; v < mesh.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k)
      mesh.positions[3 * v + k] = float(mesh.positions[3 * v + k] / tr.scale + tr.offset[k]);
}

}  // namespace formwerk
