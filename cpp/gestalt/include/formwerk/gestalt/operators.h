// Abstraction operators on Gestalt groups (thesis Sec. 5.5.1). Each returns a new scene mesh in
// which the group's elements are replaced; every other element is kept as it was (same order),
// and the replacement is appended as one new element.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/gestalt/candidates.h"
#include "formwerk/gestalt/elements.h"

namespace formwerk::gestalt {

// The three abstraction operators of Sec. 5.5.1.
enum class AbstractionOperator { embrace, summarize, base_shape };
const char* abstraction_operator_name(AbstractionOperator op);

enum class EmbraceShape {
  box,          // the members' bounding box along their common PCA axes
  convex_hull,  // the convex hull of the members
  alpha_shape,  // the (regularized) alpha shape of the members' hull points and surface samples
};

// Embracing object: one closed shape around the members. alpha (alpha shapes only): the radius of
// the empty balls that carve the shape, mesh units; 0 = the smallest radius that makes one solid
// shape of all the points (CGAL's optimal alpha for one component). Throws formwerk::Error for an
// empty or out-of-range member list, or members without volume (all coplanar: no hull).
Mesh embrace(const Mesh& scene, const std::vector<Element>& elements, const std::vector<uint32_t>& members,
             EmbraceShape shape, const std::string& name = "embraced", double alpha = 0);
const char* embrace_shape_name(EmbraceShape shape);  // "box", "hull", "alpha"
// The shape of a name embrace_shape_name gives; throws formwerk::Error for any other.
EmbraceShape embrace_shape_from_name(const std::string& name);

struct BaseShapeOptions {
  double relief = 0.3;     // the members keep this fraction of their depth above the plate (0, 1]
  double thickness = 0;    // of the plate, mesh units; 0 = 4% of the plate's smaller in-plane extent
  double margin = 0;       // the plate reaches this far beyond the members' hull, mesh units
  // Unit direction towards the viewer (e.g. a sketch's camera): the plate goes behind the members.
  // Zero = away from the rest of the scene (behind a facade's windows is the wall), or below.
  Point3 toward_viewer{0, 0, 0};
};

// Base-shape substitution (Fig. 5.8 c): the plane of least spread of the members carries a plate
// over their convex hull; the members are merged into it as a bas-relief (their depth above the
// plate's front scaled by `relief`). The result is one element: the plate and every member as
// closed shells where the members were closed. Throws formwerk::Error for an empty or
// out-of-range member list, fewer than 2 members, absurd options, or members without extent.
Mesh substitute_base_shape(const Mesh& scene, const std::vector<Element>& elements, const std::vector<uint32_t>& members,
                           const BaseShapeOptions& options = {}, const std::string& name = "base_shape");

struct SummarizeOptions {
  size_t count = 0;          // exemplars to keep; 0 = half of the group (at least 2)
  double min_feature = 0;    // mesh units: the gap between exemplars never falls below this
                             // (fewer exemplars are used instead), e.g. a printable feature size
  double exemplar_scale = 0; // the exemplars' width along the path relative to a member's (a sketch
                             // gives it); 0 = as wide as keeps the group's extent (count / size)
};

// Visual summarization of a regularity group: fewer exemplars spaced evenly along the group's
// path, each a copy of the member nearest to its place, scaled along the path direction so the
// group keeps its extent (or by exemplar_scale, spread over the same extent). A grid has each run
// of a row without holes (3 or more members one lattice step apart) summarised so, with `count`
// exemplars per run (at most its length - 1); shorter runs stay. Throws formwerk::Error for a
// group that is not a regularity group with a path of at least 3 elements or a grid with such a
// run, or a count not below the path's size.
Mesh summarize(const Mesh& scene, const std::vector<Element>& elements, const Candidate& group,
               const SummarizeOptions& options = {});

// What an operator puts in place of a group, before it is merged into the scene: the operators
// above are apply_replacements of one of these. Several replacements of disjoint groups can be
// merged at once (a transfer of one abstraction to all copies of a structure).
struct Replacement {
  std::vector<uint32_t> removed;  // element ids replaced
  struct Part {
    std::string name;
    uint32_t material = 0;
    std::vector<Point3> corners;  // 3 per triangle, counter-clockwise seen from outside
  };
  std::vector<Part> parts;        // one new element each
};
Replacement embrace_replacement(const Mesh& scene, const std::vector<Element>& elements, const std::vector<uint32_t>& members,
                                EmbraceShape shape, const std::string& name = "embraced", double alpha = 0);
Replacement summarize_replacement(const Mesh& scene, const std::vector<Element>& elements, const Candidate& group,
                                  const SummarizeOptions& options = {});
Replacement base_shape_replacement(const Mesh& scene, const std::vector<Element>& elements, const std::vector<uint32_t>& members,
                                   const BaseShapeOptions& options = {}, const std::string& name = "base_shape");
// The scene without every replaced element (the rest in order), then each replacement's parts in
// order. Throws formwerk::Error when two replacements share an element or one is out of range.
Mesh apply_replacements(const Mesh& scene, const std::vector<Element>& elements, const std::vector<Replacement>& replacements);

}  // namespace formwerk::gestalt
