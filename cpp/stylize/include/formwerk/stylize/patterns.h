// Fill patterns (thesis Sec. 4.2, Fig. 4.4, and Sec. 4.5): primitives placed along a segment's main
// axes and clipped against its volume, so the stylized part keeps the segment's silhouette. Built
// so far: the plane patterns (slabs cut by two planes each), tubes and spheres (one corefinement
// of all primitives with the solid), rings (bands cut from a shell).
#pragma once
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
// Whether apply_pattern builds this pattern yet (the others are on the way; see README).
bool pattern_available(PatternKind kind);

struct PatternOptions {
  int count = 0;          // primitives per family; 0 = the analysis's proposal for that axis
  double spacing = 0;     // distance between primitives' centres, mesh units; > 0 overrides count
  double thickness = 0.03;// fraction of the segment's bounding-box diagonal: a slab's thickness
                          // (planes; a ring's width and its shell's thickness at the widest), a
                          // tube's radius; spheres are 0.9 of their spacing across
  double orientation = 0; // rotation of the families about the main axis, radians
  uint64_t seed = 1;      // for the random patterns
};

// The pattern's parts inside the segment: closed meshes (one element each, named
// "<segment>_<pattern>_<i>"), every vertex on the segment's surface or inside it. The solid must
// be closed and outward (Segment::solid); the analysis is that of the same solid. Throws
// formwerk::Error for absurd options (count above 256, negative or zero spacing or thickness), a
// pattern that is not built yet, or a segment the pattern leaves empty.
Mesh apply_pattern(const Mesh& solid, const SegmentAnalysis& analysis, PatternKind kind, const PatternOptions& options = {},
                   const std::string& name = "segment");

}  // namespace formwerk::stylize
