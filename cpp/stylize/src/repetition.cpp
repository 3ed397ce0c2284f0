#include "formwerk/stylize/repetition.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/vec.h"

namespace formwerk::stylize {

namespace {
constexpr double kDegree = kPi / 180;

double model_diagonal(const Mesh& m) {
  const Bounds b = bounds(m);
  return b.diagonal();
}

// Distance from p to the segment [a, b].
double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = sub(b, a);
  const double l2 = dot(ab, ab);
  const double t = l2 > 0 ? std::clamp(dot(sub(p, a), ab) / l2, 0.0, 1.0) : 0.0;
  return distance(p, add(a, scale(ab, t)));
}
}  // namespace

SharpEdges sharp_edges(const Mesh& model, const SharpEdgeOptions& o) {
  if (!(o.angle > 0 && o.angle < 180)) throw Error("the sharp-edge angle must be in (0, 180) degrees");
  if (!(o.straightness >= 0 && o.straightness < 90)) throw Error("the sharp paths' straightness must be in [0, 90) degrees");
  check_consistent(model);
  if (model.triangles.empty()) throw Error("the model is empty: it has no sharp edges");
  Mesh welded = model;
  welded.normals.clear(), welded.uvs.clear();
  RepairOptions ro;
  ro.keep_attribute_seams = false;
  repair(welded, ro);
  SharpEdges out;
  for (size_t v = 0; v < welded.vertex_count(); ++v) {
    const auto p = welded.vertex(uint32_t(v));
    out.points.push_back({p[0], p[1], p[2]});
  }
  std::vector<Vec3> normal(welded.triangle_count());
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> faces_of;
  for (uint32_t t = 0; t < welded.triangle_count(); ++t) {
    const uint32_t* c = &welded.triangles[3 * size_t(t)];
    normal[t] = normalized(cross(sub(out.points[c[1]], out.points[c[0]]), sub(out.points[c[2]], out.points[c[0]])));
    for (int k = 0; k < 3; ++k) faces_of[std::minmax(c[k], c[(k + 1) % 3])].push_back(t);
  }
  const double cos_sharp = std::cos(o.angle * kDegree);
  for (const auto& [edge, faces] : faces_of) {
    bool sharp = faces.size() == 1;
    for (size_t i = 0; i < faces.size() && !sharp; ++i)
      for (size_t j = i + 1; j < faces.size() && !sharp; ++j) sharp = dot(normal[faces[i]], normal[faces[j]]) < cos_sharp;
    if (sharp) {
      out.edges.push_back({edge.first, edge.second});
      out.normals.push_back({normal[faces.front()], normal[faces.size() > 1 ? faces[1] : faces.front()]});
    }
  }
  // Chains: from the longest unvisited edge, extend each end by the straightest unvisited sharp
  // edge within the straightness angle.
  std::vector<std::vector<uint32_t>> at(out.points.size());
  for (uint32_t e = 0; e < out.edges.size(); ++e)
    for (uint32_t v : out.edges[e]) at[v].push_back(e);
  auto length = [&](uint32_t e) { return distance(out.points[out.edges[e][0]], out.points[out.edges[e][1]]); };
  std::vector<uint32_t> order(out.edges.size());
  for (uint32_t e = 0; e < order.size(); ++e) order[e] = e;
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return length(a) > length(b); });
  std::vector<char> used(out.edges.size(), 0);
  const double cos_straight = std::cos(o.straightness * kDegree);
  for (uint32_t first : order) {
    if (used[first] || !(length(first) > 0)) continue;
    used[first] = 1;
    uint32_t a = out.edges[first][0], b = out.edges[first][1];
    const Vec3 dir = normalized(sub(out.points[b], out.points[a]));
    std::vector<uint32_t> chain{first};
    for (int side = 0; side < 2; ++side) {
      uint32_t& tip = side == 0 ? b : a;
      const Vec3 want = side == 0 ? dir : scale(dir, -1);
      for (;;) {
        int best = -1;
        double best_cos = cos_straight;
        for (uint32_t e : at[tip]) {
          if (used[e]) continue;
          const uint32_t other = out.edges[e][0] == tip ? out.edges[e][1] : out.edges[e][0];
          const double c = dot(normalized(sub(out.points[other], out.points[tip])), want);
          if (c >= best_cos) best = int(e), best_cos = c;
        }
        if (best < 0) break;
        used[size_t(best)] = 1;
        chain.push_back(uint32_t(best));
        tip = out.edges[size_t(best)][0] == tip ? out.edges[size_t(best)][1] : out.edges[size_t(best)][0];
      }
    }
    SharpPath p;
    p.start = out.points[a], p.end = out.points[b];
    p.length = distance(p.start, p.end);
    if (!(p.length > 0)) continue;
    p.direction = normalized(sub(p.end, p.start));
    p.edges = std::move(chain);
    out.paths.push_back(std::move(p));
  }
  std::stable_sort(out.paths.begin(), out.paths.end(), [](const SharpPath& x, const SharpPath& y) { return x.length > y.length; });
  return out;
}

Repetition detect_repetition(const Mesh& model, const SharpEdges& sharp, const std::vector<std::array<double, 3>>& stroke,
                             const RepetitionOptions& o) {
  if (!(o.orientation_tolerance > 0 && o.orientation_tolerance < 90)) throw Error("the orientation tolerance must be in (0, 90) degrees");
  if (!(o.length_tolerance > 0 && o.length_tolerance < 1)) throw Error("the length tolerance must be in (0, 1)");
  if (o.min_copies < 2) throw Error("a repetition needs at least two copies (min_copies >= 2)");
  for (double x : {o.stroke_distance, o.facade_tolerance, o.spacing_tolerance})
    if (!(x > 0 && x < 1)) throw Error("the repetition's distance tolerances must be in (0, 1) of the model's diagonal");
  for (const auto& p : stroke)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) throw Error("the stroke has a non-finite point");
  if (stroke.size() < 2 || !(distance(stroke.front(), stroke.back()) > 0))
    throw Error("a stroke needs at least two distinct points on the surface");
  const double diagonal = model_diagonal(model);
  if (!(diagonal > 0)) throw Error("the model has no extent");
  // The stroke: its direction (first to last point), length and middle.
  const Vec3 d0 = normalized(sub(stroke.back(), stroke.front()));
  double lo = 1e300, hi = -1e300;
  Vec3 mid{0, 0, 0};
  for (const auto& p : stroke) {
    lo = std::min(lo, dot(p, d0)), hi = std::max(hi, dot(p, d0));
    mid = add(mid, scale(p, 1.0 / double(stroke.size())));
  }
  const double stroke_length = hi - lo;
  const double cos_tol = std::cos(o.orientation_tolerance * kDegree);
  // The stroked path: near the stroke, along it, of a similar length.
  int anchor = -1;
  double best = 1e300;
  for (size_t i = 0; i < sharp.paths.size(); ++i) {
    const SharpPath& p = sharp.paths[i];
    if (std::fabs(dot(p.direction, d0)) < cos_tol) continue;
    // Along the path: most of the stroke's points project onto it, and they lie near it.
    double near = 0;
    size_t beside = 0;
    for (const auto& q : stroke) {
      near += segment_distance(q, p.start, p.end) / double(stroke.size());
      const double t = dot(sub(q, p.start), p.direction);
      beside += t >= 0 && t <= p.length;
    }
    if (near > std::min(o.stroke_distance * diagonal, 0.25 * stroke_length) || 2 * beside < stroke.size()) continue;
    const double score = near / diagonal + 0.05 * std::fabs(std::log(p.length / stroke_length));
    if (score < best) best = score, anchor = int(i);
  }
  if (anchor < 0)
    throw Error("no sharp edge follows the stroke (draw it along an edge of the surface, a crease of " +
                std::to_string(int(o.sharp.angle)) + " degrees or more)");
  const SharpPath& stroked = sharp.paths[size_t(anchor)];
  Repetition r;
  r.stroked_path = uint32_t(anchor);
  r.direction = dot(stroked.direction, d0) >= 0 ? stroked.direction : scale(stroked.direction, -1);
  const Vec3 anchor_mid = scale(add(stroked.start, stroked.end), 0.5);
  const double tol = o.spacing_tolerance * diagonal;
  // The facade under the stroke: the surface nearest the stroke's middle, or one of the stroked
  // edge's two faces (at an edge the nearest face is either); the one whose copies run longest.
  std::vector<Vec3> facades;
  {
    const AabbTree tree(model);
    const ClosestPoint c = tree.closest_point(mid);
    const uint32_t* tri = &model.triangles[3 * size_t(c.triangle)];
    auto corner = [&](int k) {
      const auto q = model.vertex(tri[k]);
      return Vec3{q[0], q[1], q[2]};
    };
    facades.push_back(normalized(cross(sub(corner(1), corner(0)), sub(corner(2), corner(0)))));
    for (const auto& fn : sharp.normals[stroked.edges.front()]) facades.push_back(fn);
  }
  struct Run {
    Vec3 normal, axis;
    std::vector<std::pair<double, std::vector<uint32_t>>> rows;  // offset, paths
    std::vector<std::pair<int, int>> members;                     // (multiple, row)
    double spacing = 0;
  };
  auto run_across = [&](Vec3 n) {
    Run out;
    n = normalized(sub(n, scale(r.direction, dot(n, r.direction))));
    if (!(norm(n) > 0.5)) return out;
    out.normal = n;
    out.axis = normalized(cross(n, r.direction));
    // Copies: same orientation, similar length, on the same facade; their offsets across the stroke.
    std::vector<std::pair<double, uint32_t>> offsets;
    for (size_t i = 0; i < sharp.paths.size(); ++i) {
      const SharpPath& p = sharp.paths[i];
      if (std::fabs(dot(p.direction, r.direction)) < cos_tol) continue;
      if (std::fabs(p.length - stroked.length) > o.length_tolerance * stroked.length) continue;
      const Vec3 m = sub(scale(add(p.start, p.end), 0.5), anchor_mid);
      if (std::fabs(dot(m, n)) > o.facade_tolerance * diagonal) continue;
      offsets.push_back({dot(m, out.axis), uint32_t(i)});
    }
    std::sort(offsets.begin(), offsets.end());
    // Distinct offsets (copies within the tolerance are one row: windows side by side, a box's
    // front and back edge).
    auto& rows = out.rows;
    for (const auto& [x, i] : offsets) {
      if (rows.empty() || x - rows.back().first > tol) rows.push_back({x, {}});
      rows.back().second.push_back(i);
    }
    // The longest evenly spaced run through the stroked row (offset 0): every candidate spacing
    // is the offset of another row; a run continues while a row lies within the tolerance (at
    // most a tenth of the spacing) of the next multiple.
    for (const auto& row : rows) {
      const double h = std::fabs(row.first);
      if (h <= tol) continue;
      const double h_tol = std::min(tol, 0.1 * h);
      auto row_near = [&](double x) {
        int found = -1;
        double d = h_tol;
        for (size_t i = 0; i < rows.size(); ++i)
          if (std::fabs(rows[i].first - x) <= d) d = std::fabs(rows[i].first - x), found = int(i);
        return found;
      };
      std::vector<std::pair<int, int>> run;
      for (int dir : {-1, 1})
        for (int k = dir == -1 ? 0 : 1;; k += dir) {
          const int i = row_near(k * h);
          if (i < 0) break;
          run.push_back({k, i});
        }
      if (run.size() > out.members.size() || (run.size() == out.members.size() && h < out.spacing))
        out.members = run, out.spacing = h;
    }
    return out;
  };
  Run chosen;
  size_t most_rows = 0;
  for (const Vec3& n : facades) {
    Run run = run_across(n);
    most_rows = std::max(most_rows, run.rows.size());
    if (run.members.size() > chosen.members.size()) chosen = std::move(run);
  }
  if (chosen.members.size() < size_t(o.min_copies))
    throw Error("found no regularly spaced copies of the stroked edge (" + std::to_string(most_rows) +
                " rows of similar edges on this facade)");
  r.normal = chosen.normal;
  r.axis = chosen.axis;
  // Least squares: offset = a + k h over the run.
  double sk = 0, sx = 0, skk = 0, skx = 0;
  for (const auto& [k, i] : chosen.members) {
    const double x = chosen.rows[size_t(i)].first;
    sk += k, sx += x, skk += double(k) * k, skx += k * x;
  }
  const double m = double(chosen.members.size());
  const double h = (m * skx - sk * sx) / (m * skk - sk * sk), a = (sx - h * sk) / m;
  const double base = dot(anchor_mid, r.axis);
  r.spacing = std::fabs(h);
  r.origin = base + a;
  for (const auto& [k, i] : chosen.members) {
    r.positions.push_back(base + a + k * h);
    for (uint32_t p : chosen.rows[size_t(i)].second) r.paths.push_back(p);
  }
  std::sort(r.positions.begin(), r.positions.end());
  std::sort(r.paths.begin(), r.paths.end());
  return r;
}

std::string repetition_json(const Repetition& r, const SharpEdges& sharp, int indent) {
  nlohmann::ordered_json j;
  j["direction"] = r.direction;
  j["normal"] = r.normal;
  j["axis"] = r.axis;
  j["spacing"] = r.spacing;
  j["origin"] = r.origin;
  j["positions"] = r.positions;
  j["count"] = r.positions.size();
  nlohmann::ordered_json edges = nlohmann::ordered_json::array();
  for (uint32_t p : r.paths)
    for (uint32_t e : sharp.paths[p].edges) {
      const auto& a = sharp.points[sharp.edges[e][0]];
      const auto& b = sharp.points[sharp.edges[e][1]];
      edges.push_back({a[0], a[1], a[2], b[0], b[1], b[2]});
    }
  j["edges"] = edges;
  return j.dump(indent);
}

}  // namespace formwerk::stylize
