// A model's stylization as the user builds it (thesis Sec. 4.3, Fig. 4.5): its segments are made
// once, each segment's analysis on first use, and fill patterns are applied to chosen segments as
// often as the user changes them.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/stylize/analysis.h"
#include "formwerk/stylize/patterns.h"
#include "formwerk/stylize/segments.h"

namespace formwerk::stylize {

struct SegmentStyle {
  uint32_t segment = 0;  // index into Stylizer::segments()
  PatternKind pattern = PatternKind::parallel_planes;
  PatternOptions options;
};

class Stylizer {
 public:
  // Throws formwerk::Error for an empty model or absurd options. The model is copied.
  explicit Stylizer(const Mesh& model, const SegmentOptions& segments = {}, const AnalysisOptions& analysis = {});
  const std::vector<Segment>& segments() const { return segments_; }
  // Throws formwerk::Error for a segment out of range.
  const SegmentAnalysis& analysis(size_t segment);
  // Per model triangle: its segment, -1 for triangles without area.
  std::vector<int32_t> triangle_segments() const;
  // The model with each styled segment replaced by its pattern's parts and every other segment as
  // it was (one element per segment or part). Throws formwerk::Error for a segment out of range or
  // styled twice, or anything apply_pattern refuses.
  Mesh apply(const std::vector<SegmentStyle>& styles);
  // Every segment's first suggestion that apply_pattern builds (segments without one are left out).
  std::vector<SegmentStyle> automatic_styles();

 private:
  Mesh model_;
  AnalysisOptions analysis_options_;
  std::vector<Segment> segments_;
  std::vector<std::unique_ptr<SegmentAnalysis>> analyses_;
};

// The analyses of the given segments as JSON: {"segments": [{id, name, triangles, wrapped,
// primitive, fits, pca, extent, diagonal, counts, suggestions, available}]}.
std::string segments_json(Stylizer& stylizer, const std::vector<size_t>& segments, int indent = -1);

}  // namespace formwerk::stylize
