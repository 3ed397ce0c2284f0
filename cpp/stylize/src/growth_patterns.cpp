// Growth patterns (thesis Sec. 4.5.1-4.5.2, Fig. 4.8). Every pattern samples its points inside the
// segment within a band of its surface (the distance field's epsilon), so the result follows the
// shape, and every strand is a generalised cylinder whose centre line is pushed to a depth of at
// least its radius (the radius shrinks where the segment is thinner), so it needs no clipping.
// - random splines: centripetal Catmull-Rom splines through random walks over the band points;
// - spirals: base points along the main axis, each with the largest circle whose samples stay
//   inside (the radius grows until the share of outside samples passes a threshold), interpolated
//   into a helix;
// - space colonization (Runions, Lane and Prusinkiewicz 2007): a branching skeleton grown from the
//   segment's base towards attractors in the band, branch radii by the pipe model;
// - Voronoi structures: the edges of the Voronoi cells of seeds in the band where they meet the
//   surface (the restricted Voronoi diagram: each Delaunay facet whose dual edge crosses the
//   surface gives a node, each Delaunay edge between two such facets a strut), as struts just
//   below the surface with joints at the nodes.
#include "growth_patterns.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "distance_field.h"
#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/surface_sampling.h"
#include "formwerk/core/vec.h"

namespace formwerk::stylize {

namespace {


struct Context {
  const Mesh& solid;
  const SegmentAnalysis& a;
  const PatternFrame& f;
  const PatternOptions& o;
  DistanceField field;
  double r;     // strand radius, mesh units
  double band;  // epsilon, mesh units
  Random rng;
  Context(const Mesh& s, const SegmentAnalysis& an, const PatternFrame& fr, const PatternOptions& op)
      : solid(s), a(an), f(fr), o(op), field(s), rng(op.seed) {
    r = 0.5 * o.thickness * a.diagonal;
    const Bounds b = bounds(s);
    const auto e = b.extent();
    band = o.band * std::max({e[0], e[1], e[2]});
  }
};

Vec3 vertex(const Mesh& m, uint32_t i) { return {m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]}; }

// Points inside the segment between `lo` and `hi` below its surface: area-weighted surface samples
// moved along their faces' inward normals. Points where the segment is too thin are dropped.
std::vector<Vec3> band_points(Context& c, size_t n, double lo, double hi) {
  std::vector<uint32_t> tris;
  const auto samples = sample_surface(c.solid, {}, n, c.rng, &tris);
  std::vector<Vec3> out;
  for (size_t i = 0; i < samples.size(); ++i) {
    const uint32_t t = tris[i];
    const Vec3 p0 = vertex(c.solid, c.solid.triangles[3 * t]), p1 = vertex(c.solid, c.solid.triangles[3 * t + 1]),
               p2 = vertex(c.solid, c.solid.triangles[3 * t + 2]);
    const Vec3 normal = normalized(cross(sub(p1, p0), sub(p2, p0)));
    const double d = c.rng.uniform(lo, hi);
    const Vec3 p = sub(samples[i], scale(normal, d));
    if (c.field.depth(p) >= 0.5 * d) out.push_back(p);
  }
  return out;
}

// A strand along the curve: each centre pushed to a depth of the radius (the radius shrinks to the
// depth where the segment is thinner, down to 0.3 of it), swept as closed tubes. Where even that
// does not fit, the strand is broken, so that no strand leaves the segment.
Mesh strand(const Context& c, const std::vector<Vec3>& curve, const std::vector<double>& radii, int sides) {
  Mesh out;
  std::vector<Vec3> centres;
  std::vector<double> rad;
  auto flush = [&] {
    if (centres.size() >= 2) append(out, sweep_tube(centres, rad, sides));
    centres.clear(), rad.clear();
  };
  for (size_t i = 0; i < curve.size(); ++i) {
    const Vec3 p = c.field.push_inside(curve[i], radii[i]);
    const double depth = c.field.depth(p);
    if (depth < 0.3 * radii[i]) {
      flush();
      continue;
    }
    centres.push_back(p);
    rad.push_back(std::min(depth, radii[i]));
  }
  flush();
  return out;
}

int sides_for(const Context& c, double radius) {
  // About one side per 0.6% of the diagonal of circumference, 6 to 12.
  return std::clamp(int(std::ceil(2 * kPi * radius / (0.006 * c.a.diagonal))), 6, 12);
}

void add_part(Mesh& out, Mesh part, const std::string& name) {
  if (part.triangles.empty()) return;
  part.element_ids.assign(part.triangle_count(), 0);
  part.element_names = {name};
  append(out, part);
}

Mesh random_splines(Context& c, const std::string& prefix) {
  const int strands = c.o.count > 0 ? c.o.count : std::max(3, c.a.counts[0]);
  const double step = c.o.spacing > 0 ? c.o.spacing : std::max(4 * c.r, 0.08 * c.a.diagonal);
  const std::vector<Vec3> pool = band_points(c, size_t(std::max(400, 40 * strands)), c.r, c.r + c.band);
  if (pool.size() < 3) throw Error("the segment is too thin for random splines of this thickness");
  Mesh out;
  const int controls = 10;
  size_t part = 0;
  for (int s = 0; s < strands; ++s) {
    // A random walk over the band points, about a step per move, turning less than ~70 degrees.
    std::vector<Vec3> path{pool[c.rng.below(pool.size())]};
    Vec3 dir{0, 0, 0};
    for (int k = 1; k < controls; ++k) {
      std::vector<size_t> next;
      for (size_t i = 0; i < pool.size(); ++i) {
        const Vec3 d = sub(pool[i], path.back());
        const double l = norm(d);
        if (l < 0.6 * step || l > 1.4 * step) continue;
        if (k > 1 && dot(scale(d, 1 / l), dir) < 0.35) continue;
        next.push_back(i);
      }
      if (next.empty()) break;
      const Vec3 q = pool[next[c.rng.below(next.size())]];
      dir = normalized(sub(q, path.back()));
      path.push_back(q);
    }
    if (path.size() < 3) continue;
    const std::vector<Vec3> curve = catmull_rom(path, 0.7 * c.r);
    add_part(out, strand(c, curve, std::vector<double>(curve.size(), c.r), sides_for(c, c.r)), prefix + std::to_string(part++));
  }
  if (out.triangles.empty()) throw Error("no random spline fits into the segment (fewer strands, a larger spacing or thinner strands?)");
  return out;
}

// The largest circle about `centre` in the plane of (u, v) whose samples lie inside the segment but
// for a share below `threshold`: the radius grows in steps, then is refined by bisection.
double largest_circle(const Context& c, const Vec3& centre, const Vec3& u, const Vec3& v, double max_radius) {
  if (c.field.depth(centre) <= 0) return 0;
  const int samples = 24;
  const double threshold = 0.05;
  auto fits = [&](double radius) {
    int outside = 0;
    for (int i = 0; i < samples; ++i) {
      const double ph = 2 * kPi * (i + 0.5) / samples;
      if (c.field.depth(add(centre, add(scale(u, radius * std::cos(ph)), scale(v, radius * std::sin(ph))))) < 0) ++outside;
    }
    return double(outside) / samples <= threshold;
  };
  const int steps = 16;
  double ok = 0;
  for (int k = 1; k <= steps; ++k) {
    const double radius = max_radius * k / steps;
    if (!fits(radius)) {
      double lo = ok, hi = radius;
      for (int b = 0; b < 6; ++b) {
        const double mid = 0.5 * (lo + hi);
        (fits(mid) ? lo : hi) = mid;
      }
      return lo;
    }
    ok = radius;
  }
  return ok;
}

Mesh spirals(Context& c, const std::string& prefix) {
  const Vec3 e0 = c.f.axes[0], e1 = c.f.axes[1], e2 = c.f.axes[2];
  // The main axis through the middle of the cross-section.
  const double m1 = 0.5 * (c.f.lo[1] + c.f.hi[1]), m2 = 0.5 * (c.f.lo[2] + c.f.hi[2]);
  const double lo = c.f.lo[0] + c.r, hi = c.f.hi[0] - c.r, length = hi - lo;
  if (!(length > 2 * c.r)) throw Error("the segment is too short for a spiral of this thickness");
  const double max_radius = 0.5 * std::hypot(c.f.hi[1] - c.f.lo[1], c.f.hi[2] - c.f.lo[2]);
  const int bases = 48;
  std::vector<double> radius(bases + 1);
  auto base = [&](double h) { return add(add(scale(e0, h), scale(e1, m1)), scale(e2, m2)); };
  for (int i = 0; i <= bases; ++i) radius[size_t(i)] = largest_circle(c, base(lo + length * i / bases), e1, e2, max_radius);
  double turns = c.o.count > 0 ? c.o.count : std::max(1, c.a.counts[0]);
  if (c.o.spacing > 0) turns = length / c.o.spacing;
  if (turns > 256) throw Error("the spiral would make more than 256 turns");
  // The helix, about 0.7 radii between centres; broken where the circle leaves no room.
  const double widest = *std::max_element(radius.begin(), radius.end());
  const double arc = std::hypot(2 * kPi * widest * turns, length);
  const size_t n = size_t(std::clamp(arc / (0.7 * c.r), 64.0, 200000.0));
  Mesh out;
  size_t part = 0;
  std::vector<Vec3> piece;
  auto flush = [&] {
    if (piece.size() >= 3) add_part(out, strand(c, piece, std::vector<double>(piece.size(), c.r), sides_for(c, c.r)), prefix + std::to_string(part++));
    piece.clear();
  };
  for (size_t i = 0; i <= n; ++i) {
    const double t = double(i) / double(n), x = t * bases;
    const size_t k = std::min(size_t(x), size_t(bases - 1));
    const double rho = radius[k] + (radius[k + 1] - radius[k]) * (x - double(k)) - c.r;
    if (radius[k] <= 0 || radius[k + 1] <= 0 || rho <= 0.5 * c.r) {
      flush();
      continue;
    }
    const double ph = c.o.orientation + 2 * kPi * turns * t;
    piece.push_back(add(base(lo + length * t), add(scale(e1, rho * std::cos(ph)), scale(e2, rho * std::sin(ph)))));
  }
  flush();
  if (out.triangles.empty()) throw Error("no spiral fits into the segment (thinner strands?)");
  return out;
}

Mesh space_colonization(Context& c, const std::string& prefix) {
  const size_t count = size_t(c.o.count > 0 ? c.o.count : 600);
  const double r_root = c.r, r_min = 0.3 * c.r;
  const double D = c.o.growth_step * c.a.diagonal, di = c.o.influence_radius * c.a.diagonal, dk = c.o.kill_distance * c.a.diagonal;
  if (!(D > 0 && di > D && dk > 0)) throw Error("space colonization needs growth_step > 0, influence_radius > growth_step, kill_distance > 0");
  std::vector<Vec3> attractors = band_points(c, count, r_min, r_min + c.band);
  if (attractors.size() < 2) throw Error("the segment is too thin for space colonization of this thickness");
  // The root: the middle of the segment's base along its main axis (else the lowest attractor).
  const Vec3 e0 = c.f.axes[0];
  Vec3 root = add(add(scale(e0, c.f.lo[0] + 2 * r_root), scale(c.f.axes[1], 0.5 * (c.f.lo[1] + c.f.hi[1]))),
                  scale(c.f.axes[2], 0.5 * (c.f.lo[2] + c.f.hi[2])));
  root = c.field.push_inside(root, r_root);
  if (c.field.depth(root) < r_min) {
    root = *std::min_element(attractors.begin(), attractors.end(), [&](const Vec3& x, const Vec3& y) { return dot(x, e0) < dot(y, e0); });
  }
  std::vector<Vec3> node{root};
  std::vector<long> parent{-1};
  std::vector<size_t> nearest(attractors.size(), 0);
  std::vector<double> nearest_d(attractors.size());
  std::vector<char> alive(attractors.size(), 1);
  for (size_t i = 0; i < attractors.size(); ++i) nearest_d[i] = distance(attractors[i], root);
  const size_t max_nodes = 20000;
  int idle = 0;  // iterations without a reached attractor: growth that makes no progress stops
  for (int iteration = 0; iteration < 4000 && node.size() < max_nodes && idle < 40; ++iteration) {
    std::map<size_t, Vec3> pull;
    size_t closest = attractors.size();
    for (size_t i = 0; i < attractors.size(); ++i) {
      if (!alive[i]) continue;
      if (closest == attractors.size() || nearest_d[i] < nearest_d[closest]) closest = i;
      if (nearest_d[i] < di) {
        Vec3& acc = pull[nearest[i]];
        acc = add(acc, normalized(sub(attractors[i], node[nearest[i]])));
      }
    }
    if (closest == attractors.size()) break;  // every attractor reached
    if (pull.empty()) pull[nearest[closest]] = sub(attractors[closest], node[nearest[closest]]);  // the trunk
    const size_t first_new = node.size();
    for (const auto& [n, acc] : pull) {
      if (norm(acc) < 1e-9) continue;
      Vec3 p = add(node[n], scale(normalized(acc), D));
      p = c.field.push_inside(p, r_min);
      bool duplicate = distance(p, node[n]) < 0.2 * D;
      for (size_t k = first_new; k < node.size() && !duplicate; ++k) duplicate = distance(p, node[k]) < 0.2 * D;
      if (duplicate) continue;
      node.push_back(p);
      parent.push_back(long(n));
    }
    if (node.size() == first_new) break;  // nothing can grow any more
    for (size_t i = 0; i < attractors.size(); ++i) {
      if (!alive[i]) continue;
      for (size_t k = first_new; k < node.size(); ++k) {
        const double d = distance(attractors[i], node[k]);
        if (d < nearest_d[i]) nearest_d[i] = d, nearest[i] = k;
      }
      if (nearest_d[i] < dk) alive[i] = 0, idle = -1;
    }
    ++idle;
  }
  if (node.size() < 2) throw Error("space colonization found no room to grow in the segment");
  // Pipe model: a node's radius follows the number of tips it carries (exponent 2.5).
  std::vector<double> tips(node.size(), 0);
  std::vector<std::vector<size_t>> children(node.size());
  for (size_t i = 1; i < node.size(); ++i) children[size_t(parent[i])].push_back(i);
  for (size_t i = node.size(); i-- > 0;) {
    if (children[i].empty()) tips[i] = 1;
    if (parent[i] >= 0) tips[size_t(parent[i])] += tips[i];
  }
  std::vector<double> radius(node.size());
  for (size_t i = 0; i < node.size(); ++i) radius[i] = std::max(r_min, r_root * std::pow(tips[i] / tips[0], 1 / 2.5));
  // Chains: from a node along its heaviest child; the other children start chains of their own
  // at the branching node.
  Mesh out;
  std::vector<size_t> starts{0};
  while (!starts.empty()) {
    const size_t s = starts.back();
    starts.pop_back();
    std::vector<Vec3> curve;
    std::vector<double> rad;
    size_t at = s;
    if (parent[s] >= 0) curve.push_back(node[size_t(parent[s])]), rad.push_back(radius[s]);
    for (int k = 0;; ++k) {
      // Every second node along a chain (the step is small against the branches' curvature).
      if (k % 2 == 0 || children[at].size() != 1) curve.push_back(node[at]), rad.push_back(radius[at]);
      if (children[at].empty()) {
        if (k % 2 == 1) curve.push_back(node[at]), rad.push_back(radius[at]);
        break;
      }
      size_t heaviest = children[at][0];
      for (size_t ch : children[at])
        if (tips[ch] > tips[heaviest]) heaviest = ch;
      for (size_t ch : children[at])
        if (ch != heaviest) starts.push_back(ch);
      at = heaviest;
    }
    if (curve.size() >= 2) {
      Mesh tube = strand(c, curve, rad, sides_for(c, rad[0]));
      append(out, tube);
    }
  }
  Mesh named;
  add_part(named, out, prefix + "0");
  return named;
}

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Delaunay = CGAL::Delaunay_triangulation_3<
    Epick, CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_with_info_3<int, Epick>,
                                                CGAL::Delaunay_triangulation_cell_base_3<Epick>>>;

Vec3 vec(const Epick::Point_3& p) { return {p.x(), p.y(), p.z()}; }

Mesh voronoi(Context& c, const std::string& prefix) {
  double area = 0;
  for (size_t t = 0; t < c.solid.triangle_count(); ++t) area += triangle_area(c.solid, t);
  const double cell = c.o.spacing > 0 ? c.o.spacing : 0.1 * c.a.diagonal;
  const size_t seeds_wanted = c.o.count > 0 ? size_t(c.o.count) : size_t(std::clamp(area / (cell * cell), 8.0, 4096.0));
  if (seeds_wanted > 4096) throw Error("the Voronoi pattern takes at most 4096 seeds");
  // Seeds in the band, spread by dart throwing over many band points (a Poisson-disk sample).
  const std::vector<Vec3> pool = band_points(c, 20 * seeds_wanted, 0, c.band);
  const double min_gap = 0.6 * std::sqrt(area / double(seeds_wanted));
  std::vector<Vec3> seeds;
  for (const Vec3& p : pool) {
    if (seeds.size() >= seeds_wanted) break;
    bool free = true;
    for (const Vec3& q : seeds)
      if (distance(p, q) < min_gap) {
        free = false;
        break;
      }
    if (free) seeds.push_back(p);
  }
  if (seeds.size() < 5) throw Error("the segment is too small for Voronoi cells of this size (a smaller spacing?)");
  // One by one, in order: a range insert spatially sorts with CGAL's global random generator,
  // which would make the result differ from call to call.
  Delaunay dt;
  Delaunay::Vertex_handle hint;
  for (size_t i = 0; i < seeds.size(); ++i) {
    hint = dt.insert(Epick::Point_3(seeds[i][0], seeds[i][1], seeds[i][2]), hint == Delaunay::Vertex_handle() ? Delaunay::Cell_handle() : hint->cell());
    hint->info() = int(i);
  }
  if (dt.dimension() < 3) throw Error("the Voronoi seeds are coplanar (a flat segment?)");

  // Nodes: where the dual (Voronoi) edge of a Delaunay facet crosses the surface, the crossing
  // nearest the facet's circumcentre (where the dual line meets the facet's plane).
  using Key = std::array<int, 3>;
  auto key = [&](const Delaunay::Cell_handle& ch, int i) {
    Key k{ch->vertex((i + 1) & 3)->info(), ch->vertex((i + 2) & 3)->info(), ch->vertex((i + 3) & 3)->info()};
    std::sort(k.begin(), k.end());
    return k;
  };
  std::map<Key, Vec3> crossing_of;
  const AabbTree& tree = c.field.tree();
  for (auto fit = dt.finite_facets_begin(); fit != dt.finite_facets_end(); ++fit) {
    Delaunay::Cell_handle ch = fit->first;
    int i = fit->second;
    if (dt.is_infinite(ch)) {
      const Delaunay::Cell_handle n = ch->neighbor(i);
      i = n->index(ch), ch = n;
    }
    const Vec3 p0 = vec(ch->vertex((i + 1) & 3)->point()), p1 = vec(ch->vertex((i + 2) & 3)->point()),
               p2 = vec(ch->vertex((i + 3) & 3)->point());
    const Vec3 A = vec(dt.dual(ch));
    const Delaunay::Cell_handle other = ch->neighbor(i);
    Vec3 B;
    if (dt.is_infinite(other)) {
      Vec3 normal = normalized(cross(sub(p1, p0), sub(p2, p0)));
      if (dot(normal, sub(vec(ch->vertex(i)->point()), p0)) > 0) normal = scale(normal, -1);
      B = add(A, scale(normal, 2 * c.a.diagonal));
    } else {
      B = vec(dt.dual(other));
    }
    const Vec3 u = normalized(sub(B, A));
    if (norm(u) == 0) continue;
    const Vec3 F = vec(CGAL::circumcenter(ch->vertex((i + 1) & 3)->point(), ch->vertex((i + 2) & 3)->point(),
                                          ch->vertex((i + 3) & 3)->point()));
    const double sA = dot(sub(A, F), u), sB = dot(sub(B, F), u);
    double best = 1e300;
    Vec3 hit{0, 0, 0};
    for (double sign : {1.0, -1.0}) {
      const auto h = tree.first_hit(F, scale(u, sign));
      if (!h) continue;
      const double s = sign * h->distance;
      if (s >= sA && s <= sB && std::fabs(s) < std::fabs(best)) best = s, hit = h->point;
    }
    if (best == 1e300) {
      const auto h = tree.first_hit(A, u);
      if (!h || h->distance > sB - sA) continue;
      hit = h->point;
    }
    crossing_of[key(ch, i)] = hit;
  }
  // Nodes in the order of their facets' seeds, so the result does not depend on CGAL's memory.
  std::map<Key, size_t> node_of;
  std::vector<Vec3> nodes;
  // Nodes closer than half a strut radius are one (near-co-circular seeds on flat faces make
  // slivers whose facets cross the surface at one point; their struts would coincide).
  std::map<std::array<long, 3>, std::vector<size_t>> grid;
  const double merge = 0.5 * c.r;
  for (const auto& [k, p] : crossing_of) {
    const std::array<long, 3> at{long(std::floor(p[0] / merge)), long(std::floor(p[1] / merge)), long(std::floor(p[2] / merge))};
    size_t found = nodes.size();
    for (long dx = -1; dx <= 1 && found == nodes.size(); ++dx)
      for (long dy = -1; dy <= 1 && found == nodes.size(); ++dy)
        for (long dz = -1; dz <= 1 && found == nodes.size(); ++dz) {
          const auto it = grid.find({at[0] + dx, at[1] + dy, at[2] + dz});
          if (it == grid.end()) continue;
          for (size_t n : it->second)
            if (distance(nodes[n], p) < merge) {
              found = n;
              break;
            }
        }
    if (found == nodes.size()) {
      grid[at].push_back(nodes.size());
      nodes.push_back(p);
    }
    node_of[k] = found;
  }
  // Struts: a Delaunay edge whose ring of facets holds restricted ones links them in pairs, in
  // their order around the edge (two for a surface that is sampled well enough), from the
  // smallest and in the direction of its smaller neighbour.
  std::set<std::pair<size_t, size_t>> struts;
  for (auto eit = dt.finite_edges_begin(); eit != dt.finite_edges_end(); ++eit) {
    std::vector<size_t> ring;
    Delaunay::Facet_circulator fc = dt.incident_facets(*eit), done = fc;
    do {
      if (dt.is_infinite(*fc)) continue;
      const auto found = node_of.find(key(fc->first, fc->second));
      if (found != node_of.end()) ring.push_back(found->second);
    } while (++fc != done);
    if (ring.size() < 2) continue;
    std::rotate(ring.begin(), std::min_element(ring.begin(), ring.end()), ring.end());
    if (ring.size() > 2 && ring[1] > ring.back()) std::reverse(ring.begin() + 1, ring.end());
    for (size_t k = 0; k + 1 < ring.size(); k += 2)
      if (ring[k] != ring[k + 1]) struts.insert({std::min(ring[k], ring[k + 1]), std::max(ring[k], ring[k + 1])});
  }
  // Struts just below the surface: subdivided, each point pushed to the strut's radius.
  Mesh out;
  std::vector<char> used(nodes.size(), 0);
  std::vector<Vec3> inner(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) inner[i] = c.field.push_inside(nodes[i], c.r);
  const int sides = sides_for(c, c.r);
  for (const auto& [i, j] : struts) {
    const double length = distance(nodes[i], nodes[j]);
    if (length > 3 * cell || length < 1e-9) continue;
    const int pieces = std::max(1, int(std::ceil(length / (2 * c.r))));
    std::vector<Vec3> curve;
    for (int k = 0; k <= pieces; ++k) {
      const double t = double(k) / pieces;
      curve.push_back(k == 0 ? inner[i] : k == pieces ? inner[j] : add(scale(nodes[i], 1 - t), scale(nodes[j], t)));
    }
    // Thinner at the ends, inside the joints: a strut as thick as its joint would touch the
    // joint's sphere along a circle, and the union of tangent surfaces leaves slivers that do not
    // survive rounding to float.
    std::vector<double> radii(curve.size(), c.r);
    radii.front() = radii.back() = 0.85 * c.r;
    append(out, strand(c, curve, radii, sides));
    used[i] = used[j] = 1;
  }
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (!used[i]) continue;
    const double depth = c.field.depth(inner[i]);
    if (depth < 0.3 * c.r) continue;  // no room for a joint
    const double radius = std::min(depth, c.r);
    Mesh joint = make_uv_sphere(float(radius), sides, std::max(3, sides / 2));
    for (size_t v = 0; v < joint.vertex_count(); ++v)
      for (int d = 0; d < 3; ++d) joint.positions[3 * v + size_t(d)] += float(inner[i][size_t(d)]);
    joint.normals.clear();
    joint.uvs.clear();
    append(out, joint);
  }
  if (out.triangles.empty()) throw Error("the Voronoi pattern found no cell edges on the segment's surface");
  Mesh named;
  add_part(named, out, prefix + "0");
  return named;
}

}  // namespace

Mesh growth_pattern(const Mesh& solid, const SegmentAnalysis& a, const PatternFrame& f, PatternKind kind, const PatternOptions& o,
                    const std::string& prefix) {
  if (!(o.band >= 0 && o.band < 1)) throw Error("the growth band must be in [0, 1) of the segment's size");
  Context c(solid, a, f, o);
  switch (kind) {
    case PatternKind::random_splines: return random_splines(c, prefix);
    case PatternKind::spirals: return spirals(c, prefix);
    case PatternKind::space_colonization: return space_colonization(c, prefix);
    case PatternKind::voronoi: return voronoi(c, prefix);
    default: throw Error(std::string("not a growth pattern: ") + pattern_name(kind));
  }
}

}  // namespace formwerk::stylize
