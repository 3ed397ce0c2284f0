// The proximity graph G of the thesis (Sec. 5.3.1): each element joined to its k nearest
// neighbours, edges weighted by the symmetric Hausdorff distance of Eq. 5.1.
#pragma once
#include <cstdint>
#include <vector>

#include "formwerk/gestalt/elements.h"

namespace formwerk::gestalt {

struct ProximityOptions {
  int neighbours = 6;  // k in [1, 64]: each element's nearest neighbours by gap (the graph keeps the union)
};

struct ProximityEdge {
  uint32_t a = 0, b = 0;  // element ids, a < b
  double gap = 0;         // smallest distance between their surfaces (samples), mesh units
  double hausdorff = 0;   // symmetric Hausdorff distance, Eq. 5.1, mesh units
  double length = 0;      // distance between the elements' centroids, mesh units
};

struct ProximityGraph {
  std::vector<ProximityEdge> edges;                // sorted by (a, b)
  std::vector<std::vector<uint32_t>> incident;     // per element: indices into `edges`
};

// Neighbours are chosen by gap, not by Hausdorff distance (which size dominates: a wall beside a
// window). Candidates are pre-selected by bounding-box gap. Deterministic. Throws
// formwerk::Error for k outside [1, 64].
ProximityGraph proximity_graph(const std::vector<Element>& elements, const ProximityOptions& options = {});

}  // namespace formwerk::gestalt
