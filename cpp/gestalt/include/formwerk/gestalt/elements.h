// Scene elements and their descriptors (thesis Sec. 5.3.1): the low-level parts that Gestalt groups
// are made of, the shape similarity between them, and the Hausdorff distance of Eq. 5.1.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk::gestalt {

using Point3 = std::array<double, 3>;

struct ElementOptions {
  size_t samples = 128;      // area-weighted surface samples per element (Hausdorff distances, gaps)
  size_t d2_samples = 256;   // samples for the D2 shape distribution
  size_t d2_pairs = 4096;    // random sample pairs for it
  double thickness = 0.002;  // an open element's volume is its area x this x the scene's diagonal
  uint64_t seed = 1;         // sampling is seeded: the same scene gives the same descriptors
};

struct Element {
  uint32_t id = 0;                      // index in the scene's element list
  std::string name;                     // the file's element name, or "component_N"
  std::vector<uint32_t> triangles;      // into the scene mesh
  Bounds bounds;
  Point3 centroid{};                    // area-weighted, mesh units
  std::array<Point3, 3> axes{};         // area-weighted PCA axes, by descending variance
  std::array<double, 3> extents{};      // vertex extent along each axis (full length, mesh units)
  std::array<double, 3> spread{};       // standard deviation of the surface along each axis (sqrt of
                                        // the PCA eigenvalues; stable where axes are degenerate)
  double area = 0;                      // mesh units^2
  double volume = 0;                    // enclosed (closed elements) or area x thickness, mesh units^3
  bool closed = false;                  // every edge shared by exactly two of its triangles
  std::vector<Point3> hull_points;      // the vertices of its convex hull (all its vertices when flat)
  std::vector<Point3> samples;          // surface samples
  std::vector<double> d2;               // 64 quantiles of the D2 distance distribution, mesh units
  // Elements with the same class are congruent copies (the same tessellation up to a rigid motion
  // or mirroring) and share their D2 distribution and spreads; classes number from 0 in order of
  // first appearance (scene_elements); an element made otherwise has none (-1) until given one.
  int32_t shape_class = -1;
};

// One element per named element of the mesh when it has several, else per connected component
// (vertices welded by position). Triangles without area are ignored; an element without area is
// dropped. Throws formwerk::Error for an empty mesh, absurd options, or a mesh without area.
std::vector<Element> scene_elements(const Mesh& scene, const ElementOptions& options = {});

// Shape distance in [0, 1], 0 for equal shapes: the larger of the relative difference of the PCA
// spreads (max_i |s_i - s'_i| / max(s_i, s'_i); the spreads, unlike vertex extents along the axes,
// do not depend on how degenerate axes are chosen) and the 1-D Wasserstein distance between the
// D2 distributions relative to their mean distance. Ignores position, rotation and mirroring; keeps
// scale.
double shape_distance(const Element& a, const Element& b);

// Symmetric Hausdorff distance between two elements' surface samples (Eq. 5.1), mesh units.
double hausdorff_distance(const Element& a, const Element& b);

// Smallest distance between the two elements' samples (0 when their boxes overlap and samples
// meet), mesh units: the gap by which neighbours are chosen.
double sample_gap(const Element& a, const Element& b);

}  // namespace formwerk::gestalt
