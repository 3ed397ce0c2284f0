// Crack polylines and the continuity of cracks between two states (cracks.h).
#include "formwerk/growth/cracks.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/error.h"

namespace formwerk::growth {

std::vector<std::vector<uint32_t>> crack_polylines(const std::vector<std::array<uint32_t, 2>>& edges) {
  std::unordered_map<uint32_t, std::vector<uint32_t>> nb;
  for (uint32_t i = 0; i < edges.size(); ++i) nb[edges[i][0]].push_back(i), nb[edges[i][1]].push_back(i);
  std::vector<uint8_t> used(edges.size(), 0);
  std::vector<std::vector<uint32_t>> out;
  auto walk = [&](uint32_t start, uint32_t e0) {
    std::vector<uint32_t> line{start};
    uint32_t v = start, e = e0;
    while (true) {
      used[e] = 1;
      v = edges[e][0] == v ? edges[e][1] : edges[e][0];
      line.push_back(v);
      const auto& ne = nb[v];
      if (ne.size() != 2) break;  // an end or a junction
      const uint32_t next = used[ne[0]] ? ne[1] : ne[0];
      if (used[next]) break;  // a loop closed
      e = next;
    }
    out.push_back(std::move(line));
  };
  // Start at ends and junctions first, then the remaining loops. Sorted for determinism.
  std::vector<uint32_t> verts;
  for (const auto& kv : nb) verts.push_back(kv.first);
  std::sort(verts.begin(), verts.end());
  for (uint32_t v : verts)
    if (nb[v].size() != 2)
      for (uint32_t e : nb[v])
        if (!used[e]) walk(v, e);
  for (uint32_t i = 0; i < edges.size(); ++i)
    if (!used[i]) walk(edges[i][0], i);
  return out;
}

double crack_length_matched(const std::vector<std::vector<Vec3>>& before, const std::vector<std::vector<Vec3>>& after,
                            double tolerance) {
  if (!(tolerance > 0) || !std::isfinite(tolerance)) throw Error("cracks: the matching tolerance must be > 0");
  std::vector<std::array<SegmentTree::Point, 2>> segments;
  for (const auto& line : after)
    for (size_t i = 0; i + 1 < line.size(); ++i) segments.push_back({line[i], line[i + 1]});
  const SegmentTree tree(segments);
  double total = 0, matched = 0;
  for (const auto& line : before)
    for (size_t i = 0; i + 1 < line.size(); ++i) {
      const Vec3 d = sub(line[i + 1], line[i]);
      const double len = norm(d);
      if (!(len > 0)) continue;
      total += len;
      const int n = int(std::ceil(len / (0.5 * tolerance)));
      for (int k = 0; k < n; ++k) {
        const Vec3 q = add(line[i], scale(d, (k + 0.5) / n));
        if (tree.distance(q) <= tolerance) matched += len / n;
      }
    }
  return total > 0 ? matched / total : 1.0;
}

}  // namespace formwerk::growth
