// Normalisation into the unit cube: the thesis states parameters (epsilon, influence radius,
// band widths) in unit-cube units.
#pragma once
#include <array>

#include "formwerk/core/mesh.h"

namespace formwerk {

// p_unit = (p - offset) * scale; the inverse is p = p_unit / scale + offset.
struct UnitCubeTransform {
  std::array<double, 3> offset{0, 0, 0};
  double scale = 1.0;
};

// Uniformly scales and translates the mesh so that its longest bounding-box side spans [0, 1] and
// the box is centred in the unit cube [0,1]^3. Normals are unchanged (uniform scale).
// An empty or zero-size mesh throws formwerk::Error.
UnitCubeTransform normalize_to_unit_cube(Mesh& mesh);
void apply_inverse(Mesh& mesh, const UnitCubeTransform& transform);

}  // namespace formwerk
