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
#include "formwerk/stylize/printing.h"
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
  const Mesh& model() const { return model_; }
  // Throws formwerk::Error for a segment out of range.
  const SegmentAnalysis& analysis(size_t segment);
  // A user's selection of several segments as one (Sec. 4.3): the merged segment takes the place
  // of the first of them (named after them, "a+b+..."), the others go, and the segments after
  // them move up; returns the merged segment's index. Styles refer to the new indices. Throws
  // formwerk::Error for fewer than two distinct segments or one out of range.
  uint32_t merge(std::vector<uint32_t> segments);
  // Per model triangle: its segment, -1 for triangles without area.
  std::vector<int32_t> triangle_segments() const;
  // The model with each styled segment replaced by its pattern's parts and every other segment as
  // it was (one element per segment or part). Throws formwerk::Error for a segment out of range or
  // styled twice, or anything apply_pattern refuses.
  Mesh apply(const std::vector<SegmentStyle>& styles);
  // The assembly for 3D printing: the styled segments' parts and the other segments' solids as one
  // watertight, manifold surface (printable_union). Throws like apply and printable_union.
  Mesh printable(const std::vector<SegmentStyle>& styles);
  // Every segment's first suggestion, with the analysis's defaults.
  std::vector<SegmentStyle> automatic_styles();

 private:
  Mesh model_;
  SegmentOptions segment_options_;
  AnalysisOptions analysis_options_;
  std::vector<Segment> segments_;
  std::vector<std::unique_ptr<SegmentAnalysis>> analyses_;
  // Per segment: the last pattern applied to it and its parts (a slider moved on one segment
  // recomputes that segment only).
  struct Parts {
    PatternKind pattern;
    PatternOptions options;
    Mesh parts;
  };
  std::vector<std::unique_ptr<Parts>> parts_;
  const Mesh& parts(const SegmentStyle& style);
  // Per segment: its style, or null; throws for a segment out of range or styled twice.
  std::vector<const SegmentStyle*> chosen_styles(const std::vector<SegmentStyle>& styles) const;
};

// The analyses of the given segments as JSON: {"segments": [{id, name, triangles, wrapped,
// primitive, fits, pca, extent, diagonal, counts, suggestions}]}.
std::string segments_json(Stylizer& stylizer, const std::vector<size_t>& segments, int indent = -1);

}  // namespace formwerk::stylize
