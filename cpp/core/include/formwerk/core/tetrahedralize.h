// Tetrahedralisation of a closed triangle mesh with TetGen 1.5 (Si 2015).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "formwerk/core/error.h"
#include "formwerk/core/mesh.h"

namespace formwerk {

// TetGen stopped on an internal inconsistency (one of its assertions; TetGen 1.5's boundary recovery
// reaches them on some inputs) rather than on a property of the input that an option names. A caller
// that can change the input a little (remeshing an obstacle) may try again.
class TetGenInternalError : public Error {
 public:
  explicit TetGenInternalError(const std::string& message) : Error(message) {}
};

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

// ---- A labelled domain: closed surfaces embedded in a padded box (the deformable complex's start) --
// One TetGen run over the surfaces and the box's faces, pre-triangulated at a coarser spacing (TetGen's
// -Y keeps every input face as a tet face, which largely disables -a next to them, so the box is meshed
// at about box_edge_factor x edge_length instead). Tets are labelled by flood fill across the faces that
// are not input faces: a tet behind an input face of surface k (against its outward normal) gets
// surfaces[k].label; the region touching the box is 0.
struct DomainSurface {
  Mesh mesh;          // closed, manifold, not self-intersecting; welded by exact position here
  uint8_t label = 1;  // label of the tets inside it (1..255; 0 is the outside)
};

struct DomainOptions {
  double padding = 0.3;         // box margin on each side, fraction of the surfaces' bounding-box diagonal
  double edge_length = 0;       // target edge length near the surfaces, mesh units; 0 = mean input edge length
  double box_edge_factor = 2.0; // box faces triangulated at this multiple of edge_length (at most 48 cells a side)
  double quality = 1.6;         // TetGen radius-edge bound (-q) for the Steiner points away from the surfaces
  double volume_factor = 0;     // > 0: no tet larger than a regular tet with edges of volume_factor x
                                // edge_length (or the box spacing); 0: sizes graded by -q from the
                                // surfaces out to the box's spacing (far fewer tets in the far field)
  size_t max_tets = 4000000;    // refuse larger domains with a clear error
};

struct TetDomain {
  TetMesh tets;                 // points: the surfaces' welded vertices (surface by surface), the box, Steiner points
  std::vector<uint8_t> labels;  // one per tet
  std::vector<std::vector<uint32_t>> vertex_map;  // per surface: its input vertex -> point index
  std::array<double, 3> box_min{0, 0, 0}, box_max{0, 0, 0};
  double edge_length = 0;       // the edge length used
};

// Throws formwerk::Error for an empty, open, non-manifold or self-intersecting surface, surfaces that
// intersect each other, label 0, or absurd options.
TetDomain tetrahedralize_domain(const std::vector<DomainSurface>& surfaces, const DomainOptions& options = {});

}  // namespace formwerk
