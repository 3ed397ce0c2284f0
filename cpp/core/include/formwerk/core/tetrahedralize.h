// Tetrahedralisation of a closed triangle mesh with TetGen 1.5 (Si 2015).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk {

struct TetrahedralizeOptions {
  double quality = 2.0;      // radius-edge ratio bound (TetGen -q); 0 = no quality refinement;
                             // values below 1.0 are rejected (TetGen would not terminate)
  double max_volume = 0.0;   // largest tet volume (TetGen -a), mesh units cubed; 0 = unbounded
  bool check_self_intersections = true;  // reject self-intersecting input (CGAL PMP) before TetGen
  size_t max_tets = 20000000;  // refuse to produce more (absurd parameters) with a clear error
};

struct TetMesh {
  std::vector<double> points;         // 3 per point; the input vertices come first, in order
  std::vector<uint32_t> tets;         // 4 point indices per tet, positive orientation
  std::vector<uint32_t> boundary_faces;  // 3 point indices per boundary face, outward-facing
  size_t tet_count() const { return tets.size() / 4; }
  size_t point_count() const { return points.size() / 3; }
};

struct TetQuality {
  double min_dihedral_deg = 0;
  double max_dihedral_deg = 0;
  double min_volume = 0;
  double total_volume = 0;
};

// Throws formwerk::Error when the input is empty, open, non-manifold or self-intersecting, or when
// TetGen fails.
TetMesh tetrahedralize(const Mesh& mesh, const TetrahedralizeOptions& options = {});
TetQuality tet_quality(const TetMesh& tets);

// The boundary faces as a triangle mesh (for viewing and export).
Mesh boundary_mesh(const TetMesh& tets);

}  // namespace formwerk
