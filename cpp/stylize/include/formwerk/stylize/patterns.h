// Fill patterns (thesis Sec. 4.2, Fig. 4.4, and Sec. 4.5): primitives placed along a segment's main
// axes and clipped against its volume, so the stylized part keeps the segment's silhouette: the
// plane patterns (slabs cut by two planes each), tubes and spheres (one corefinement of all
// primitives with the solid), rings (bands cut from a shell); and growth patterns built inside the
// volume from its distance field (spirals, random splines, space colonization, Voronoi struts).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk::stylize {

struct SegmentAnalysis;

// The thesis's ten patterns: eight clipping patterns and two growth patterns.
enum class PatternKind {
  parallel_planes,     // slabs across the main axis (floors of a tower)
  crossed_planes,      // two slab families, across the first and the second axis
  orthogonal_planes,   // three slab families, across every axis
  tubes,               // cylinders along the main axis
  rings,               // thin shells cut into bands across the main axis
  spheres,             // spheres on a lattice, clipped (hemispheres at the surface)
  spirals,             // a helical band around the main axis
  random_splines,      // generalised cylinders through points near the surface
  space_colonization,  // branching structure grown towards attractors near the surface
  voronoi              // struts along the edges of Voronoi cells of seeds near the surface
};
const char* pattern_name(PatternKind kind);
// Throws formwerk::Error naming the patterns for an unknown name.
PatternKind pattern_from_name(const std::string& name);
// Spirals, random splines, space colonization and Voronoi: built inside the volume from its
// distance field (Sec. 4.5.1-4.5.2) rather than clipped.
bool is_growth_pattern(PatternKind kind);

// A plane family aligned to a semantic feature (Sec. 4.4.2; a Repetition's axis, origin and spacing).
struct PlaneFamily {
  std::array<double, 3> normal{0, 1, 0};  // the slabs lie across it (normalised on use)
  double origin = 0;                      // normal . x of one slab's middle, mesh units
  double spacing = 0;                     // between slabs, mesh units; 0 = the one slab at origin
};

struct PatternOptions {
  // Primitives per family; 0 = the analysis's proposal for that axis. For the growth patterns:
  // random_splines: strands (0 = the proposal along the main axis, at least 3); spirals: turns
  // (0 = the proposal along the main axis); space_colonization: attractors (0 = 600);
  // voronoi: seeds (0 = one per spacing^2 of surface, spacing 0 = a tenth of the diagonal).
  int count = 0;
  double spacing = 0;     // distance between primitives' centres, mesh units; > 0 overrides count
                          // (spirals: the distance between turns; voronoi: the cell size)
  double thickness = 0.03;// fraction of the segment's bounding-box diagonal: a slab's thickness
                          // (planes; a ring's width and its shell's thickness at the widest), a
                          // tube's radius; spheres are 0.9 of their spacing across; the growth
                          // patterns' strand diameter (space_colonization: at the root)
  double orientation = 0; // rotation of the families about the main axis, radians (spirals: the
                          // start angle)
  uint64_t seed = 1;      // for the random patterns
  // Growth patterns (Sec. 4.5.1-4.5.2): seeds, attractors and spline points lie inside the segment
  // within this band below the strands' surface (the thesis's epsilon; fraction of the segment's
  // largest bounding-box side, as the thesis normalises models to the unit cube).
  double band = 0.01;
  // Space colonization (Runions et al. 2007), fractions of the bounding-box diagonal.
  double growth_step = 0.015;     // length of a new branch node
  double influence_radius = 0.2;  // attractors farther from every node do not pull
  double kill_distance = 0.03;    // attractors this close to a node are reached and removed
  // Plane patterns only: families aligned to repetitions the user stroked (floors, window
  // columns). The i-th replaces the pattern's i-th family (its axis, count and spacing): slabs at
  // origin + k spacing over the segment's extent. Families the pattern has beyond these follow
  // the analysis's axes, made orthogonal to the aligned ones. Extra families are ignored.
  std::vector<PlaneFamily> families;
};

// The pattern's parts inside the segment: closed meshes (one element each, named
// "<segment>_<pattern>_<i>"), every vertex on the segment's surface or inside it. The solid must
// be closed and outward (Segment::solid); the analysis is that of the same solid. Throws
// formwerk::Error for absurd options (count above 256, or 4096 for space colonization and Voronoi;
// negative spacing; zero thickness), or a segment the pattern leaves empty or that is too thin.
Mesh apply_pattern(const Mesh& solid, const SegmentAnalysis& analysis, PatternKind kind, const PatternOptions& options = {},
                   const std::string& name = "segment");

}  // namespace formwerk::stylize
