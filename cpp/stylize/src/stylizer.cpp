#include "formwerk/stylize/stylizer.h"

#include <algorithm>

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"
#include "printing_internal.h"

namespace formwerk::stylize {

Stylizer::Stylizer(const Mesh& model, const SegmentOptions& so, const AnalysisOptions& ao)
    : model_(model), segment_options_(so), analysis_options_(ao), segments_(model_segments(model, so)) {
  analyses_.resize(segments_.size());
  parts_.resize(segments_.size());
}

uint32_t Stylizer::merge(std::vector<uint32_t> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  if (ids.size() < 2) throw Error("merging needs at least two different segments");
  if (ids.back() >= segments_.size())
    throw Error("there is no segment " + std::to_string(ids.back()) + " (the model has " + std::to_string(segments_.size()) + ")");
  std::vector<uint32_t> triangles;
  std::string name;
  for (uint32_t i : ids) {
    triangles.insert(triangles.end(), segments_[i].triangles.begin(), segments_[i].triangles.end());
    name += (name.empty() ? "" : "+") + segments_[i].name;
  }
  Segment merged = make_segment(model_, triangles, name, segment_options_);
  std::vector<Segment> segments;
  std::vector<std::unique_ptr<SegmentAnalysis>> analyses;
  std::vector<std::unique_ptr<Parts>> parts;
  for (uint32_t i = 0; i < segments_.size(); ++i) {
    if (i == ids.front()) {
      segments.push_back(std::move(merged));
      analyses.emplace_back();
      parts.emplace_back();
    } else if (!std::binary_search(ids.begin(), ids.end(), i)) {
      segments.push_back(std::move(segments_[i]));
      analyses.push_back(std::move(analyses_[i]));
      parts.push_back(std::move(parts_[i]));
    }
  }
  for (uint32_t i = 0; i < segments.size(); ++i) segments[i].id = i;
  segments_ = std::move(segments);
  analyses_ = std::move(analyses);
  parts_ = std::move(parts);
  return ids.front();
}

const Mesh& Stylizer::parts(const SegmentStyle& st) {
  std::unique_ptr<Parts>& cached = parts_[st.segment];
  const PatternOptions& a = st.options;
  auto same = [&](const PatternOptions& b) {
    return a.count == b.count && a.spacing == b.spacing && a.thickness == b.thickness && a.orientation == b.orientation &&
           a.seed == b.seed && a.band == b.band && a.growth_step == b.growth_step && a.influence_radius == b.influence_radius &&
           a.kill_distance == b.kill_distance && a.families.size() == b.families.size() &&
           std::equal(a.families.begin(), a.families.end(), b.families.begin(), [](const PlaneFamily& x, const PlaneFamily& y) {
             return x.normal == y.normal && x.origin == y.origin && x.spacing == y.spacing;
           });
  };
  if (!cached || cached->pattern != st.pattern || !same(cached->options)) {
    const Segment& s = segments_[st.segment];
    Mesh m = apply_pattern(s.solid, analysis(s.id), st.pattern, st.options, s.name);
    cached = std::make_unique<Parts>(Parts{st.pattern, st.options, std::move(m)});
  }
  return cached->parts;
}

const SegmentAnalysis& Stylizer::analysis(size_t i) {
  if (i >= segments_.size())
    throw Error("there is no segment " + std::to_string(i) + " (the model has " + std::to_string(segments_.size()) + ")");
  if (!analyses_[i]) analyses_[i] = std::make_unique<SegmentAnalysis>(analyze_segment(segments_[i].solid, analysis_options_));
  return *analyses_[i];
}

std::vector<int32_t> Stylizer::triangle_segments() const {
  std::vector<int32_t> out(model_.triangle_count(), -1);
  for (const Segment& s : segments_)
    for (uint32_t t : s.triangles) out[t] = int32_t(s.id);
  return out;
}

namespace {

// The parts as a viewer shows them: every triangle its own corners with its face normal (crisp
// slab edges), in the segment's material.
Mesh shaded_parts(const Mesh& parts, const Mesh& model, const Segment& s) {
  Mesh out;
  out.element_names = parts.element_names;
  for (size_t t = 0; t < parts.triangle_count(); ++t) {
    std::array<float, 3> p[3];
    for (int k = 0; k < 3; ++k) p[k] = parts.vertex(parts.triangles[3 * t + size_t(k)]);
    const double u[3] = {double(p[1][0]) - p[0][0], double(p[1][1]) - p[0][1], double(p[1][2]) - p[0][2]};
    const double v[3] = {double(p[2][0]) - p[0][0], double(p[2][1]) - p[0][1], double(p[2][2]) - p[0][2]};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& x : n) x = l > 0 ? x / l : 0.0;
    for (int k = 0; k < 3; ++k) {
      out.triangles.push_back(uint32_t(out.vertex_count()));
      out.positions.insert(out.positions.end(), p[k].begin(), p[k].end());
      out.normals.insert(out.normals.end(), {float(n[0]), float(n[1]), float(n[2])});
    }
    out.element_ids.push_back(parts.element_of(t));
  }
  if (!model.materials.empty()) {
    const uint32_t m = model.material_of(s.triangles.front());
    Material mat = model.materials[m];
    mat.base_color_texture = -1;  // the parts have no texture coordinates
    out.materials = {mat};
    out.material_ids.assign(out.triangle_count(), 0);
  }
  return out;
}

}  // namespace

std::vector<const SegmentStyle*> Stylizer::chosen_styles(const std::vector<SegmentStyle>& styles) const {
  std::vector<const SegmentStyle*> chosen(segments_.size(), nullptr);
  for (const SegmentStyle& st : styles) {
    if (st.segment >= segments_.size())
      throw Error("there is no segment " + std::to_string(st.segment) + " (the model has " + std::to_string(segments_.size()) + ")");
    if (chosen[st.segment]) throw Error("segment " + std::to_string(st.segment) + " is styled twice");
    chosen[st.segment] = &st;
  }
  return chosen;
}

Mesh Stylizer::apply(const std::vector<SegmentStyle>& styles) {
  const std::vector<const SegmentStyle*> chosen = chosen_styles(styles);
  Mesh out;
  for (const Segment& s : segments_) {
    if (const SegmentStyle* st = chosen[s.id]) {
      append(out, shaded_parts(parts(*st), model_, s));
      continue;
    }
    std::vector<uint32_t> idx;
    for (uint32_t t : s.triangles)
      for (int k = 0; k < 3; ++k) idx.push_back(model_.triangles[3 * size_t(t) + size_t(k)]);
    Mesh part = with_triangles(model_, idx);  // the segment as it was, one element
    part.element_names = {s.name};
    part.element_ids.assign(part.triangle_count(), 0);
    if (part.normals.empty()) part.normals = compute_vertex_normals(part);  // as the parts have them
    append(out, part);
  }
  return out;
}

Mesh Stylizer::printable(const std::vector<SegmentStyle>& styles) {
  const std::vector<const SegmentStyle*> chosen = chosen_styles(styles);
  // Plane patterns are cut again exactly (their slabs cross and share the segment's surface);
  // the other parts and the unstyled segments' solids are united as they are.
  Mesh rest;
  std::vector<ExactMesh> exact;
  for (const Segment& s : segments_) {
    const SegmentStyle* st = chosen[s.id];
    if (st && is_plane_pattern(st->pattern)) {
      parts(*st);  // checks the options and that the pattern leaves something
      PatternFrame frame;
      const std::vector<Slab> slabs = plane_slabs(s.solid, analysis(s.id), st->pattern, st->options, &frame);
      exact.push_back(exact_slabs(s.solid, slabs, frame));
    } else {
      append(rest, st ? parts(*st) : s.solid);
    }
  }
  return printable_union_with(rest, std::move(exact));
}

std::vector<SegmentStyle> Stylizer::automatic_styles() {
  std::vector<SegmentStyle> out;
  for (const Segment& s : segments_)
    out.push_back({s.id, analysis(s.id).suggestions[0], {}});
  return out;
}

std::string segments_json(Stylizer& st, const std::vector<size_t>& which, int indent) {
  nlohmann::ordered_json j;
  j["segments"] = nlohmann::ordered_json::array();
  for (size_t i : which) {
    const SegmentAnalysis& a = st.analysis(i);
    const Segment& s = st.segments()[i];
    nlohmann::ordered_json e = {{"id", s.id}, {"name", s.name}, {"triangles", s.triangles.size()}, {"wrapped", s.wrapped}};
    const nlohmann::ordered_json an = nlohmann::ordered_json::parse(analysis_json(a));
    for (const auto& [k, v] : an.items()) e[k] = v;
    j["segments"].push_back(e);
  }
  return j.dump(indent);
}

}  // namespace formwerk::stylize
