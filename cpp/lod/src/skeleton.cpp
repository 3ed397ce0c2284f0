// Skeleton graph of a tree (thesis Sec. 3.2.1). Large closed wood pieces are contracted with CGAL's
// mean-curvature-flow skeletonization (Tagliasacchi, Alhashim, Olson, Zhang 2012), the modern
// form of Au et al.'s mesh contraction; small or open pieces are sliced along their principal
// axis. Pieces are joined into one tree by nearest nodes, from the lowest piece upward; branch
// orders follow Gravelius (1914): the main stem continues into the child with the longest subtree.
#include "formwerk/lod/skeleton.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/extract_mean_curvature_flow_skeleton.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "formwerk/core/error.h"
#include "formwerk/core/pca.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/vec.h"

namespace formwerk::lod {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;
using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<SurfaceMesh>;
using P3 = std::array<double, 3>;


// A wood piece's local skeleton: nodes, edges, and the node of each of its (welded) vertices.
struct Piece {
  std::vector<P3> nodes;
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  std::unordered_map<uint32_t, uint32_t> node_of_vertex;
  std::vector<uint32_t> triangles;
};

bool contract(const Mesh& m, const std::vector<uint32_t>& weld, Piece& piece) {
  const std::vector<uint32_t> verts = triangle_vertices(m, piece.triangles, &weld);
  SurfaceMesh sm;
  std::unordered_map<uint32_t, SurfaceMesh::Vertex_index> vi;
  for (uint32_t v : verts) vi[v] = sm.add_vertex(K::Point_3(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]));
  for (uint32_t t : piece.triangles) {
    auto f = sm.add_face(vi[weld[m.triangles[3 * t]]], vi[weld[m.triangles[3 * t + 1]]], vi[weld[m.triangles[3 * t + 2]]]);
    if (f == SurfaceMesh::null_face()) return false;  // not an oriented manifold
  }
  if (!CGAL::is_closed(sm)) return false;
  Skeletonization::Skeleton skel;
  try {
    CGAL::extract_mean_curvature_flow_skeleton(sm, skel);
  } catch (const std::exception&) {
    return false;
  }
  const size_t n = boost::num_vertices(skel);
  if (n == 0) return false;
  std::unordered_map<uint32_t, uint32_t> index_of_sm;  // SurfaceMesh vertex -> original welded vertex
  for (const auto& [orig, h] : vi) index_of_sm[uint32_t(h)] = orig;
  for (size_t s = 0; s < n; ++s) {
    const auto& p = skel[s].point;
    piece.nodes.push_back({p.x(), p.y(), p.z()});
    for (auto v : skel[s].vertices) piece.node_of_vertex[index_of_sm[uint32_t(v)]] = uint32_t(s);
  }
  for (auto e : CGAL::make_range(boost::edges(skel)))
    piece.edges.emplace_back(uint32_t(boost::source(e, skel)), uint32_t(boost::target(e, skel)));
  return true;
}

void slice(const Mesh& m, const std::vector<uint32_t>& weld, Piece& piece, int max_slices) {
  const std::vector<uint32_t> verts = triangle_vertices(m, piece.triangles, &weld);
  std::vector<float> pts;
  for (uint32_t v : verts) pts.insert(pts.end(), &m.positions[3 * v], &m.positions[3 * v] + 3);
  PcaResult pc = pca(pts);
  const auto& a = pc.axes[0];
  double tmin = std::numeric_limits<double>::max(), tmax = -tmin;
  std::vector<double> t(verts.size());
  for (size_t i = 0; i < verts.size(); ++i) {
    t[i] = (pts[3 * i] - pc.mean[0]) * a[0] + (pts[3 * i + 1] - pc.mean[1]) * a[1] + (pts[3 * i + 2] - pc.mean[2]) * a[2];
    tmin = std::min(tmin, t[i]);
    tmax = std::max(tmax, t[i]);
  }
  // As many slices as the piece is long compared to its thickness.
  const double thickness = 2 * std::sqrt(std::max(pc.eigenvalues[1], 1e-300)) + 1e-12;
  const int k = std::max(1, std::min(max_slices, int(std::lround((tmax - tmin) / thickness))));
  std::vector<P3> sum(size_t(k), P3{0, 0, 0});
  std::vector<size_t> count(size_t(k), 0);
  std::vector<int> slice_of(verts.size());
  for (size_t i = 0; i < verts.size(); ++i) {
    int s = tmax > tmin ? std::min(k - 1, int((t[i] - tmin) / (tmax - tmin) * k)) : 0;
    slice_of[i] = s;
    for (int d = 0; d < 3; ++d) sum[size_t(s)][d] += pts[3 * i + d];
    ++count[size_t(s)];
  }
  std::vector<int> node_of_slice(size_t(k), -1);
  for (int s = 0; s < k; ++s) {
    if (!count[size_t(s)]) continue;
    node_of_slice[size_t(s)] = int(piece.nodes.size());
    piece.nodes.push_back({sum[size_t(s)][0] / count[size_t(s)], sum[size_t(s)][1] / count[size_t(s)], sum[size_t(s)][2] / count[size_t(s)]});
    if (piece.nodes.size() > 1) piece.edges.emplace_back(uint32_t(piece.nodes.size() - 2), uint32_t(piece.nodes.size() - 1));
  }
  for (size_t i = 0; i < verts.size(); ++i) piece.node_of_vertex[verts[i]] = uint32_t(node_of_slice[size_t(slice_of[i])]);
}

// Uniform grid over points for nearest-neighbour queries.
class PointGrid {
 public:
  PointGrid(const std::vector<P3>& pts, double cell) : pts_(pts), cell_(cell > 0 ? cell : 1) {
    for (uint32_t i = 0; i < pts.size(); ++i) cells_[key(pts[i])].push_back(i);
  }
  void add(uint32_t i) { cells_[key(pts_[i])].push_back(i); }
  // Nearest point among those added, searching rings of cells outward; -1 when empty.
  int nearest(const P3& q, int max_ring = 64) const {
    int best = -1;
    double bd = std::numeric_limits<double>::max();
    const long cx = long(std::floor(q[0] / cell_)), cy = long(std::floor(q[1] / cell_)), cz = long(std::floor(q[2] / cell_));
    for (int r = 0; r <= max_ring; ++r) {
      for (long x = cx - r; x <= cx + r; ++x)
        for (long y = cy - r; y <= cy + r; ++y)
          for (long z = cz - r; z <= cz + r; ++z) {
            if (std::max({std::labs(x - cx), std::labs(y - cy), std::labs(z - cz)}) != r) continue;
            auto it = cells_.find(pack(x, y, z));
            if (it == cells_.end()) continue;
            for (uint32_t i : it->second) {
              double d = dist2(q, pts_[i]);
              if (d < bd) bd = d, best = int(i);
            }
          }
      // Anything in ring r+1 or beyond is at least r * cell away.
      if (best >= 0 && std::sqrt(bd) <= r * cell_) break;
    }
    return best;
  }
  bool empty() const { return cells_.empty(); }

 private:
  static uint64_t pack(long x, long y, long z) {
    return (uint64_t(x & 0x1fffff) << 42) | (uint64_t(y & 0x1fffff) << 21) | uint64_t(z & 0x1fffff);
  }
  uint64_t key(const P3& p) const {
    return pack(long(std::floor(p[0] / cell_)), long(std::floor(p[1] / cell_)), long(std::floor(p[2] / cell_)));
  }
  const std::vector<P3>& pts_;
  double cell_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
};

}  // namespace

TreeSkeleton build_skeleton(const Mesh& m, const TreeParts& parts, const SkeletonOptions& o) {
  if (parts.wood_triangles.empty() && parts.leaves.empty()) throw Error("the tree has neither wood nor leaves");
  if (o.max_slices < 1 || o.max_slices > 1000) throw Error("max slices must be between 1 and 1000");
  TreeSkeleton sk;
  const std::vector<uint32_t> weld = exact_weld_map(m);

  // 1. Wood pieces (connected components of the wood) and their local skeletons.
  std::vector<Piece> pieces;
  for (auto& tris : connected_components(m, parts.wood_triangles)) {
    pieces.emplace_back();
    pieces.back().triangles = std::move(tris);
  }
  for (Piece& p : pieces) {
    bool done = false;
    if (p.triangles.size() >= o.mcf_min_triangles) done = contract(m, weld, p);
    if (done) ++sk.pieces_contracted;
    else {
      p.nodes.clear();
      p.edges.clear();
      p.node_of_vertex.clear();
      slice(m, weld, p, o.max_slices);
      ++sk.pieces_sliced;
    }
  }

  // 2. One graph: pieces joined from the lowest one upward, each to the nearest node already placed.
  std::vector<P3> all;
  std::vector<std::vector<uint32_t>> adj;
  std::vector<uint32_t> offset(pieces.size());
  std::vector<size_t> order(pieces.size());
  for (size_t i = 0; i < pieces.size(); ++i) order[i] = i;
  auto lowest = [&](const Piece& p) {
    double y = std::numeric_limits<double>::max();
    for (const P3& n : p.nodes) y = std::min(y, n[1]);
    return y;
  };
  // Largest pieces first (the trunk), then by height: branches attach to what is already there.
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (pieces[a].triangles.size() != pieces[b].triangles.size()) return pieces[a].triangles.size() > pieces[b].triangles.size();
    return lowest(pieces[a]) < lowest(pieces[b]);
  });
  Bounds bb = bounds(m);
  PointGrid grid(all, std::max(bb.diagonal() / 64, 1e-9));
  for (size_t oi = 0; oi < order.size(); ++oi) {
    Piece& p = pieces[order[oi]];
    const uint32_t base = uint32_t(all.size());
    offset[order[oi]] = base;
    // Closest pair between this piece's nodes and the placed graph.
    int best_here = -1, best_there = -1;
    double bd = std::numeric_limits<double>::max();
    if (!grid.empty()) {
      for (uint32_t i = 0; i < p.nodes.size(); ++i) {
        int j = grid.nearest(p.nodes[i]);
        if (j >= 0 && dist2(p.nodes[i], all[size_t(j)]) < bd) bd = dist2(p.nodes[i], all[size_t(j)]), best_here = int(i), best_there = j;
      }
    }
    for (const P3& n : p.nodes) all.push_back(n);
    adj.resize(all.size());
    for (auto [a, b] : p.edges) {
      adj[base + a].push_back(base + b);
      adj[base + b].push_back(base + a);
    }
    if (best_here >= 0) {
      adj[base + uint32_t(best_here)].push_back(uint32_t(best_there));
      adj[size_t(best_there)].push_back(base + uint32_t(best_here));
    }
    for (uint32_t i = base; i < all.size(); ++i) grid.add(i);
  }
  if (all.empty()) {
    // Leaves only (a bush of cards): one root node under their centre.
    Bounds lb;
    for (const Leaf& l : parts.leaves)
      for (int k = 0; k < 3; ++k) {
        lb.min[k] = lb.empty ? l.center[k] : std::min(lb.min[k], l.center[k]);
        lb.max[k] = lb.empty ? l.center[k] : std::max(lb.max[k], l.center[k]);
        if (k == 2) lb.empty = false;
      }
    all.push_back({lb.center()[0], lb.min[1], lb.center()[2]});
    adj.resize(1);
  }

  // 3. Spanning tree from the lowest node (breadth first), renumbered so that the root is node 0.
  uint32_t root = 0;
  for (uint32_t i = 1; i < all.size(); ++i)
    if (all[i][1] < all[root][1]) root = i;
  std::vector<int> new_index(all.size(), -1);
  std::vector<uint32_t> queue{root};
  new_index[root] = 0;
  SkeletonNode root_node;
  root_node.position = all[root];
  sk.nodes.push_back(root_node);
  for (size_t qi = 0; qi < queue.size(); ++qi) {
    const uint32_t u = queue[qi];
    for (uint32_t w : adj[u]) {
      if (new_index[w] >= 0) continue;
      new_index[w] = int(sk.nodes.size());
      SkeletonNode n;
      n.position = all[w];
      n.parent = new_index[u];
      sk.nodes[size_t(new_index[u])].children.push_back(uint32_t(sk.nodes.size()));
      sk.nodes.push_back(n);
      queue.push_back(w);
    }
  }
  // Pieces the joining could not reach (cannot happen with the grid search, but be safe): attach
  // each unreached node to the root.
  for (uint32_t i = 0; i < all.size(); ++i)
    if (new_index[i] < 0) {
      new_index[i] = int(sk.nodes.size());
      SkeletonNode n;
      n.position = all[i];
      n.parent = 0;
      sk.nodes[0].children.push_back(uint32_t(sk.nodes.size()));
      sk.nodes.push_back(n);
    }

  // 4. Wood triangles and radii per node.
  sk.wood.assign(sk.nodes.size(), {});
  std::vector<double> radius_sum(sk.nodes.size(), 0);
  std::vector<size_t> radius_n(sk.nodes.size(), 0);
  for (size_t pi = 0; pi < pieces.size(); ++pi) {
    const Piece& p = pieces[pi];
    if (p.nodes.empty()) continue;
    for (uint32_t t : p.triangles) {
      const uint32_t v = weld[m.triangles[3 * t]];
      auto it = p.node_of_vertex.find(v);
      const uint32_t local = it != p.node_of_vertex.end() ? it->second : 0;
      sk.wood[size_t(new_index[offset[pi] + local])].push_back(t);
    }
    for (const auto& [v, local] : p.node_of_vertex) {
      const size_t n = size_t(new_index[offset[pi] + local]);
      // Radius: distance to the skeleton curve near the node (its segments to parent and children).
      const P3 q{m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]};
      double best = std::sqrt(dist2(q, sk.nodes[n].position));
      auto seg = [&](const P3& a, const P3& b) {
        double ab[3], aq[3], l2 = 0, t = 0;
        for (int k = 0; k < 3; ++k) {
          ab[k] = b[k] - a[k];
          aq[k] = q[k] - a[k];
          l2 += ab[k] * ab[k];
          t += ab[k] * aq[k];
        }
        t = l2 > 0 ? std::max(0.0, std::min(1.0, t / l2)) : 0;
        double d2 = 0;
        for (int k = 0; k < 3; ++k) d2 += (aq[k] - t * ab[k]) * (aq[k] - t * ab[k]);
        best = std::min(best, std::sqrt(d2));
      };
      if (sk.nodes[n].parent >= 0) seg(sk.nodes[n].position, sk.nodes[size_t(sk.nodes[n].parent)].position);
      for (uint32_t c : sk.nodes[n].children) seg(sk.nodes[n].position, sk.nodes[c].position);
      radius_sum[n] += best;
      ++radius_n[n];
    }
  }
  for (size_t n = 0; n < sk.nodes.size(); ++n) sk.nodes[n].radius = radius_n[n] ? radius_sum[n] / double(radius_n[n]) : 0;

  // 5. Leaves to their nearest node.
  std::vector<P3> node_pos;
  for (const SkeletonNode& n : sk.nodes) node_pos.push_back(n.position);
  PointGrid ngrid(node_pos, std::max(bb.diagonal() / 64, 1e-9));
  sk.leaves.assign(sk.nodes.size(), {});
  for (uint32_t l = 0; l < parts.leaves.size(); ++l) {
    int n = ngrid.nearest(parts.leaves[l].center, 1 << 20);
    sk.leaves[size_t(std::max(0, n))].push_back(l);
  }

  // 6. Gravelius order: the main stem follows, at every fork, the child with the longest subtree.
  std::vector<double> subtree(sk.nodes.size(), 0);
  for (size_t i = sk.nodes.size(); i-- > 1;) {
    const SkeletonNode& n = sk.nodes[i];
    subtree[size_t(n.parent)] = std::max(subtree[size_t(n.parent)],
                                         subtree[i] + std::sqrt(dist2(n.position, sk.nodes[size_t(n.parent)].position)));
  }
  // Breadth-first order has parents before children, so a forward pass assigns orders.
  for (size_t i = 0; i < sk.nodes.size(); ++i) {
    SkeletonNode& n = sk.nodes[i];
    if (n.children.empty()) continue;
    uint32_t main = n.children[0];
    for (uint32_t c : n.children)
      if (subtree[c] + std::sqrt(dist2(sk.nodes[c].position, n.position)) >
          subtree[main] + std::sqrt(dist2(sk.nodes[main].position, n.position)))
        main = c;
    for (uint32_t c : n.children) {
      sk.nodes[c].order = c == main ? n.order : n.order + 1;
      sk.max_order = std::max(sk.max_order, sk.nodes[c].order);
    }
  }
  return sk;
}

}  // namespace formwerk::lod
