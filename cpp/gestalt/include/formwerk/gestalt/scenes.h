// Built-in test scenes with ground-truth groups (the fixtures and the benchmark of the Gestalt
// grouping): procedural architecture whose generator knows which elements belong together.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk::gestalt {

struct SceneOptions {
  uint64_t seed = 1;   // for jitter and dropping
  double jitter = 0;   // each repeated element moved by up to this fraction of its pattern's pitch
  double drop = 0;     // this fraction of repeated elements removed (at random; at least 2 stay per group)
};

struct GestaltScene {
  Mesh mesh;                                   // one named element per scene element
  std::vector<std::vector<uint32_t>> truth;    // ground-truth groups (element ids), singletons included
  std::vector<std::string> truth_names;        // one per truth group
};

// "facade": a wall with a 6 x 4 window grid whose bottom row two doors break, and a cornice.
// "temple": three stylobate plates, a peristyle of 8 x 4 columns, cella walls hiding a row of four
// inner columns, a roof. "spiral_stair": 24 wedge steps turning 20 degrees and rising 0.2 each,
// a baluster on each, a central post. "city": a 6 x 6 grid of blocks alternating towers and houses
// on a ground plate. "truss_bridge": two Warren trusses with verticals (chords, 9 verticals and 8
// mirrored diagonals each), 24 deck planks, three piers. "japanese_house": about 750 elements -
// plinth, floor boards, a 7 x 4 post grid, beams, shoji panels (frames with lattice bars) in the
// outer walls, rafters on both roof slopes, a ridge, veranda boards and posts.
std::vector<std::string> gestalt_scene_names();

// Throws formwerk::Error for an unknown name or jitter / drop outside [0, 0.5].
GestaltScene gestalt_scene(const std::string& name, const SceneOptions& options = {});

}  // namespace formwerk::gestalt
