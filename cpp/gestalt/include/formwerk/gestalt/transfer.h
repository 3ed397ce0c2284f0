// Transfer of an abstraction to similar structures (thesis Sec. 5.5.2, after Xing et al.): the
// abstracted group's part of the proximity graph is matched against the whole graph by subgraph
// isomorphism (Boost's VF2, vf2_subgraph_mono), with elements labelled by their similarity class
// and edges by their quantised direction; each isomorphism is then checked geometrically (a rigid
// fit of the centroids, Umeyama, and similar shapes pair by pair).
#pragma once
#include <cstdint>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/gestalt/candidates.h"
#include "formwerk/gestalt/elements.h"
#include "formwerk/gestalt/operators.h"
#include "formwerk/gestalt/proximity_graph.h"

namespace formwerk::gestalt {

struct TransferOptions {
  double similarity_threshold = 0.06;  // ts: elements of one class have a shape distance below it
  size_t max_isomorphisms = 20000;     // VF2 stops after this many (the worst case is exponential)
  size_t max_matches = 256;            // copies reported at most
  // Rigid fit: the root-mean-square distance of the mapped centroids after the best rotation and
  // translation, at most this fraction of the source's size (its centroids' largest spread).
  double fit_tolerance = 0.05;
  bool quantise_directions = true;     // edges labelled by direction (copies keep the orientation)
};

struct TransferMatch {
  std::vector<uint32_t> members;  // element ids, in the order of the source's members
  double rms = 0;                 // of the rigid fit, mesh units
};

// Copies of the source structure (its members, any order) elsewhere in the scene: disjoint from
// the source and from each other (earlier, better-fitting matches win), best fit first. A
// single-element source matches every similar element. Throws formwerk::Error for an empty or
// out-of-range source or absurd options.
std::vector<TransferMatch> find_transfers(const std::vector<Element>& elements, const ProximityGraph& graph,
                                          const std::vector<uint32_t>& source, const TransferOptions& options = {});

// How an abstraction was made, to make it again on copies.
struct OperatorSettings {
  AbstractionOperator op = AbstractionOperator::embrace;
  EmbraceShape embrace_shape = EmbraceShape::convex_hull;
  SummarizeOptions summarize;
  BaseShapeOptions base_shape;
};

struct TransferredAbstraction {
  Mesh mesh;                           // the scene with the source and every copy abstracted
  std::vector<TransferMatch> matches;  // the copies abstracted (those the operator could take)
};

// Abstracts the group (a candidate: its members, and for summarisation its path) and every copy
// find_transfers finds, with the same operator and settings, merged at once. A copy of a regular
// path is summarised along its mapped path. Throws formwerk::Error when the operator cannot
// abstract the group itself.
TransferredAbstraction abstract_with_transfer(const Mesh& scene, const std::vector<Element>& elements, const ProximityGraph& graph,
                                              const Candidate& group, const OperatorSettings& settings,
                                              const TransferOptions& options = {});

}  // namespace formwerk::gestalt
