// Visibility of groups and elements (thesis Sec. 5.4): group dominance (Eq. 5.8-5.10) from
// Poisson-disk view directions, element visibility (Eq. 5.11), both measured with the core
// rasteriser's triangle-id buffers.
#pragma once
#include <array>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/gestalt/candidates.h"
#include "formwerk/gestalt/elements.h"

namespace formwerk::gestalt {

struct VisibilityOptions {
  int views = 48;         // the first N Poisson-disk directions (min. geodesic distance 0.1) on the sphere
  int resolution = 256;   // pixels per side of a view framing the scene's bounding sphere
  // View-dependent visibility (thesis Sec. 5.7.3): measure from these cameras (any projection;
  // rendered at resolution x resolution) instead of the directions. Empty = the directions.
  std::vector<Camera> cameras;
};

struct Visibility {
  // A(p) in [0, 1], Eq. 5.11: over the view directions, the fraction of the element's projected area
  // that other elements leave visible (self-occlusion does not count). With cameras, parts outside
  // the view count as hidden, and an element no camera sees at all has 0.
  std::vector<double> element;
  // tau-bar in [0, 1] per candidate, Eq. 5.10: the mean over views of rho x sigma, where rho (Eq. 5.8)
  // is the group's projected area over the sum of its elements' projected areas and sigma (Eq. 5.9)
  // the part of the group's projected area the rest of the scene leaves visible.
  std::vector<double> dominance;
};

// The scene's renders, done once: what each element shows per view. Dominance of any number of
// candidate sets is then measured against them (a sketch or a restart brings new candidates).
class VisibilityMeter {
 public:
  // Throws formwerk::Error for absurd options or elements that do not belong to the scene. The
  // elements must outlive the meter (the scene is read only while it is made).
  VisibilityMeter(const Mesh& scene, const std::vector<Element>& elements, const VisibilityOptions& options = {});
  const std::vector<double>& element_visibility() const { return element_; }
  // tau-bar per candidate from the scene's renders alone (rho x sigma = the pixels where a member
  // is in front over the sum of the members' projected areas; see measure_visibility).
  std::vector<double> dominance(const std::vector<Candidate>& candidates) const;
  size_t views() const { return cameras_.size(); }
  // In view v: the pixels where element e is front-most, and its projected area alone (pixels;
  // half its faces' for a closed element). No range check.
  double shown_pixels(size_t view, uint32_t element) const { return visible_[view * elements_.size() + element]; }
  double alone_pixels(size_t view, uint32_t element) const { return alone_[view * elements_.size() + element]; }

 private:
  const std::vector<Element>& elements_;
  VisibilityOptions options_;
  std::vector<Camera> cameras_;  // one per view
  bool fitted_ = true;            // orthographic views framing the scene's bounding sphere
  std::vector<double> visible_, alone_;  // views x elements, pixels
  std::vector<double> element_;
  double radius_ = 1, pixel_ = 1;
  Bounds bounds_;
};

// Elements' projected areas come from their faces (half the sum of |area x normal . view| for a
// closed element, the full sum for an open one); what is visible from one render of the whole scene
// per view. The group's own projected area cancels in rho x sigma (Eq. 5.8 x 5.9), so it is not
// rendered: tau = visible group pixels / sum of the members' projected areas.
// Throws formwerk::Error for absurd options or elements that do not belong to the scene.
Visibility measure_visibility(const Mesh& scene, const std::vector<Element>& elements,
                              const std::vector<Candidate>& candidates, const VisibilityOptions& options = {});

}  // namespace formwerk::gestalt
