#include "formwerk/gestalt/abstraction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "formwerk/core/error.h"
#include "formwerk/core/pca.h"
#include "formwerk/core/union_find.h"

namespace formwerk::gestalt {

namespace {

// Thin members in a flat group: a lattice of bars or a row of slats.
bool thin_and_flat(const Mesh& scene, const std::vector<Element>& el, const std::vector<uint32_t>& members, double thin) {
  double ratio = 0;
  std::vector<uint32_t> tris;
  for (uint32_t m : members) {
    const Element& e = el[m];
    ratio += (e.extents[0] > 0 ? e.extents[2] / e.extents[0] : 1.0) / double(members.size());
    tris.insert(tris.end(), e.triangles.begin(), e.triangles.end());
  }
  if (ratio >= thin) return false;
  const PcaResult p = surface_pca(scene, tris);
  return p.eigenvalues[1] > 0 && std::sqrt(p.eigenvalues[2] / p.eigenvalues[1]) < 0.25;
}

// The members form one cluster when linked wherever two are within gap x their median size.
bool close_together(const std::vector<Element>& el, const std::vector<uint32_t>& members, double gap) {
  std::vector<double> size;
  for (uint32_t m : members) size.push_back(el[m].extents[0]);
  std::nth_element(size.begin(), size.begin() + long(size.size() / 2), size.end());
  const double limit = gap * size[size.size() / 2];
  UnionFind sets(members.size());
  size_t clusters = members.size();
  for (size_t i = 0; i < members.size() && clusters > 1; ++i)
    for (size_t j = i + 1; j < members.size() && clusters > 1; ++j) {
      const Element &a = el[members[i]], &b = el[members[j]];
      double d2 = 0;  // the boxes' gap first (cheap), the samples' only when the boxes are near
      for (size_t k = 0; k < 3; ++k) {
        const double g = std::max({0.0, b.bounds.min[k] - a.bounds.max[k], a.bounds.min[k] - b.bounds.max[k]});
        d2 += g * g;
      }
      if (sets.find(uint32_t(i)) != sets.find(uint32_t(j)) && std::sqrt(d2) <= limit && sample_gap(a, b) <= limit)
        sets.unite(uint32_t(i), uint32_t(j)), --clusters;
    }
  return clusters == 1;
}

}  // namespace

AutoAbstractionResult auto_abstract(const Mesh& scene, const GroupingOptions& go, const AutoAbstractionOptions& o,
                                    const std::function<bool(int, size_t)>& progress, const GroupingResult* first) {
  if (o.target_elements < 1) throw Error("automatic abstraction needs a target of at least 1 element");
  if (!(o.keep > 0 && o.keep < 1)) throw Error("the kept fraction of a summarisation must be in (0, 1)");
  if (!(o.thin >= 0 && o.thin <= 1)) throw Error("the thinness threshold must be in [0, 1]");
  if (!(o.min_feature >= 0) || !std::isfinite(o.min_feature)) throw Error("the minimum feature size must be >= 0");
  if (!(o.relief > 0 && o.relief <= 1)) throw Error("the relief factor must be in (0, 1]");
  if (!(o.embrace_gap >= 0) || !std::isfinite(o.embrace_gap)) throw Error("the embracing gap must be >= 0");
  if (o.max_steps < 1 || o.max_steps > 10000) throw Error("the number of steps must be between 1 and 10000");
  const auto t0 = std::chrono::steady_clock::now();
  AutoAbstractionResult out;
  out.mesh = scene;
  std::vector<uint8_t> in_region;  // per element of out.mesh
  for (int step = 0; step < o.max_steps; ++step) {
    const auto ts = std::chrono::steady_clock::now();
    const GroupingResult r = step == 0 && first ? *first : group_elements(out.mesh, go);
    const size_t n = r.elements.size();
    if (step == 0) {
      out.elements_before = n;
      in_region.assign(n, o.region.empty() ? 1 : 0);
      for (uint32_t e : o.region) {
        if (e >= n) throw Error("the region names element " + std::to_string(e) + " of " + std::to_string(n));
        in_region[e] = 1;
      }
    }
    if (in_region.size() != n) throw Error("internal: the abstracted scene lost track of its elements");
    out.elements_after = n;
    if (n <= o.target_elements) break;
    if (progress && !progress(step, n)) break;
    // Groups of several elements inside the region, largest first (more visible first on ties);
    // then candidates inside it, for regions that cut through the conjoined groups.
    std::vector<Group> order;
    auto inside = [&](const std::vector<uint32_t>& members) {
      for (uint32_t m : members)
        if (!in_region[m]) return false;
      return true;
    };
    for (const Group& grp : r.groups)
      if (grp.candidate >= 0 && grp.members.size() >= 2 && inside(grp.members)) order.push_back(grp);
    const size_t conjoined = order.size();
    for (size_t c = 0; c < r.candidates.size(); ++c)
      if (r.candidates[c].members.size() >= 2 && inside(r.candidates[c].members))
        order.push_back({r.candidates[c].type, r.candidates[c].members, int32_t(c)});
    auto by_size = [&](const Group& a, const Group& b) {
      if (a.members.size() != b.members.size()) return a.members.size() > b.members.size();
      return r.candidates[size_t(a.candidate)].dominance > r.candidates[size_t(b.candidate)].dominance;
    };
    std::stable_sort(order.begin(), order.begin() + long(conjoined), by_size);
    std::stable_sort(order.begin() + long(conjoined), order.end(), by_size);
    bool applied = false;
    for (const Group& grp : order) {
      const Candidate& k = r.candidates[size_t(grp.candidate)];
      AbstractionStep s;
      s.type = k.type;
      for (uint32_t m : grp.members) s.members.push_back(r.elements[m].name), s.visibility += r.element_visibility[m] / double(grp.members.size());
      Mesh next;
      size_t added = 1;
      try {
        const bool whole_path = k.type == GroupType::regularity && (k.path.size() >= 3 || is_grid(k)) && k.members == grp.members;
        if (whole_path && thin_and_flat(out.mesh, r.elements, grp.members, o.thin)) {
          s.op = AbstractionOperator::base_shape;
          BaseShapeOptions bo;
          bo.relief = o.relief;
          next = substitute_base_shape(out.mesh, r.elements, grp.members, bo);
        } else if (whole_path) {
          // The more occluded, the fewer exemplars (Sec. 5.6.3); a grid's per row.
          size_t m = k.path.size();
          for (const std::vector<uint32_t>& row : k.rows) m = std::max(m, row.size());
          const double f = o.keep * (0.5 + 0.5 * std::clamp(s.visibility, 0.0, 1.0));
          s.exemplars = std::clamp<size_t>(size_t(std::lround(double(m) * f)), 2, m - 1);
          if (s.exemplars >= m) throw Error("nothing to summarise");
          s.op = AbstractionOperator::summarize;
          SummarizeOptions so;
          so.count = s.exemplars;
          so.min_feature = o.min_feature;
          next = summarize(out.mesh, r.elements, k, so);
          added = next.element_names.size() + grp.members.size() - n;
        } else {
          if (!close_together(r.elements, grp.members, o.embrace_gap)) throw Error("the members are too far apart to embrace");
          s.op = AbstractionOperator::embrace;
          try {
            next = embrace(out.mesh, r.elements, grp.members, o.embrace_shape);
          } catch (const Error&) {
            next = embrace(out.mesh, r.elements, grp.members, EmbraceShape::box);
          }
        }
      } catch (const Error&) {
        continue;  // this group cannot be abstracted so; try the next
      }
      if (next.element_names.size() >= n) continue;  // no reduction
      std::vector<uint8_t> member(n, 0);
      for (uint32_t m : grp.members) member[m] = 1;
      std::vector<uint8_t> flags;
      for (size_t e = 0; e < n; ++e)
        if (!member[e]) flags.push_back(in_region[e]);
      flags.insert(flags.end(), added, 1);
      in_region = std::move(flags);
      out.mesh = std::move(next);
      s.elements_after = out.mesh.element_names.size();
      s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
      out.steps.push_back(std::move(s));
      applied = true;
      break;
    }
    if (!applied) break;  // nothing left to abstract in the region
    out.elements_after = out.mesh.element_names.size();
  }
  out.reached = out.elements_after <= o.target_elements;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<uint32_t> elements_in_lasso(const std::vector<Element>& el, const Sketch& lasso) {
  std::vector<std::array<double, 2>> poly;
  for (const Stroke& k : lasso.strokes)
    for (const SketchPoint& p : k.points) poly.push_back({p.x, p.y});
  if (poly.size() < 3) throw Error("a lasso needs at least 3 points");
  const Mat4 clip = multiply(lasso.camera.projection, lasso.camera.view);
  std::vector<uint32_t> out;
  for (const Element& e : el) {
    std::array<double, 2> q;
    if (!project_to_window(clip, e.centroid, lasso.width, lasso.height, q)) continue;
    const double x = q[0], y = q[1];
    bool inside = false;  // even-odd rule
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
      if ((poly[i][1] > y) != (poly[j][1] > y) &&
          x < (poly[j][0] - poly[i][0]) * (y - poly[i][1]) / (poly[j][1] - poly[i][1]) + poly[i][0])
        inside = !inside;
    if (inside) out.push_back(e.id);
  }
  return out;
}

size_t cut_groups(GroupingResult& r, const Sketch& cut, const GroupingOptions& o) {
  std::vector<std::array<double, 2>> pts;
  for (const Stroke& k : cut.strokes)
    for (const SketchPoint& p : k.points) pts.push_back({p.x, p.y});
  if (pts.size() < 2) throw Error("a cut needs a stroke");
  const std::array<double, 2> a = pts.front(), b = pts.back();
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  if (!(std::hypot(dx, dy) > 0)) throw Error("a cut needs a stroke with length");
  const Mat4 clip = multiply(cut.camera.projection, cut.camera.view);
  std::vector<std::array<double, 2>> at(r.elements.size());
  std::vector<uint8_t> seen(r.elements.size(), 0);
  for (const Element& e : r.elements) {
    seen[e.id] = project_to_window(clip, e.centroid, cut.width, cut.height, at[e.id]);
  }
  // Does the segment a-b cross the rectangle?  (Liang-Barsky clipping.)
  auto crosses = [&](double x0, double y0, double x1, double y1) {
    double t0 = 0, t1 = 1;
    const double p[4] = {-dx, dx, -dy, dy}, q[4] = {a[0] - x0, x1 - a[0], a[1] - y0, y1 - a[1]};
    for (int i = 0; i < 4; ++i) {
      if (p[i] == 0) {
        if (q[i] < 0) return false;
      } else {
        const double t = q[i] / p[i];
        if (p[i] < 0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
      }
    }
    return t0 <= t1;
  };
  std::vector<std::vector<std::vector<uint32_t>>> cuts;
  for (const Group& g : r.groups) {
    if (g.members.size() < 2 || g.candidate < 0) continue;
    std::vector<uint32_t> left, right;
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    bool visible = true;
    for (uint32_t m : g.members) {
      visible = visible && seen[m];
      const double side = dx * (at[m][1] - a[1]) - dy * (at[m][0] - a[0]);
      (side < 0 ? left : right).push_back(m);
      x0 = std::min(x0, at[m][0]), x1 = std::max(x1, at[m][0]), y0 = std::min(y0, at[m][1]), y1 = std::max(y1, at[m][1]);
    }
    if (visible && !left.empty() && !right.empty() && crosses(x0, y0, x1, y1)) cuts.push_back({left, right});
  }
  for (const auto& parts : cuts) {
    std::vector<uint32_t> members;
    for (const auto& p : parts) members.insert(members.end(), p.begin(), p.end());
    std::sort(members.begin(), members.end());
    for (size_t g = 0; g < r.groups.size(); ++g)
      if (r.groups[g].members == members) {
        split_group(r, g, parts, o);
        break;
      }
  }
  return cuts.size();
}

std::vector<uint32_t> join_lassoed(GroupingResult& r, const Sketch& lasso, const GroupingOptions& o) {
  const std::vector<uint32_t> inside = elements_in_lasso(r.elements, lasso);
  if (inside.size() < 2) throw Error("the lasso encloses fewer than 2 elements; nothing to join");
  join_elements(r, inside, o);
  return inside;
}

std::string auto_abstraction_json(const AutoAbstractionResult& r, int indent) {
  nlohmann::ordered_json j;
  j["elements_before"] = r.elements_before;
  j["elements_after"] = r.elements_after;
  j["reached"] = r.reached;
  j["steps"] = nlohmann::ordered_json::array();
  for (const AbstractionStep& s : r.steps) {
    nlohmann::ordered_json x = {{"operator", abstraction_operator_name(s.op)},
                                {"type", group_type_name(s.type)},
                                {"members", s.members},
                                {"visibility", s.visibility},
                                {"elements_after", s.elements_after},
                                {"seconds", s.seconds}};
    if (s.op == AbstractionOperator::summarize) x["exemplars"] = s.exemplars;
    j["steps"].push_back(x);
  }
  j["seconds"] = r.seconds;
  return j.dump(indent);
}

}  // namespace formwerk::gestalt
