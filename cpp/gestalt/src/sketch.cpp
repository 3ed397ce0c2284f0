#include "formwerk/gestalt/sketch.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"

namespace formwerk::gestalt {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P2 = std::array<double, 2>;

// ---- binary masks over the canvas, at mask resolution --------------------------------------------

struct Mask {
  int w = 0, h = 0;
  std::vector<uint8_t> v;
  Mask(int width, int height) : w(width), h(height), v(size_t(width) * size_t(height), 0) {}
  size_t count() const { return size_t(std::count(v.begin(), v.end(), uint8_t(1))); }
  void unite(const Mask& o) {
    for (size_t i = 0; i < v.size(); ++i) v[i] |= o.v[i];
  }
};

size_t overlap(const Mask& a, const Mask& b) {
  size_t n = 0;
  for (size_t i = 0; i < a.v.size(); ++i) n += a.v[i] & b.v[i];
  return n;
}

// Even-odd scanline fill of a polygon (pixel centres inside).
void fill_polygon(Mask& m, const std::vector<P2>& poly) {
  if (poly.size() < 3) return;
  std::vector<double> xs;
  double ymin = 1e300, ymax = -1e300;
  for (const P2& p : poly) ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
  const int y0 = std::max(0, int(std::floor(ymin))), y1 = std::min(m.h - 1, int(std::ceil(ymax)));
  for (int y = y0; y <= y1; ++y) {
    const double cy = y + 0.5;
    xs.clear();
    for (size_t i = 0; i < poly.size(); ++i) {
      const P2 &a = poly[i], &b = poly[(i + 1) % poly.size()];
      if ((a[1] <= cy) != (b[1] <= cy)) xs.push_back(a[0] + (cy - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
    }
    std::sort(xs.begin(), xs.end());
    for (size_t i = 0; i + 1 < xs.size(); i += 2) {
      const int x0 = std::max(0, int(std::ceil(xs[i] - 0.5))), x1 = std::min(m.w - 1, int(std::floor(xs[i + 1] - 0.5)));
      for (int x = x0; x <= x1; ++x) m.v[size_t(y) * size_t(m.w) + size_t(x)] = 1;
    }
  }
}

// A segment of the given radius (pixel centres within it).
void draw_segment(Mask& m, const P2& a, const P2& b, double r) {
  const int x0 = std::max(0, int(std::floor(std::min(a[0], b[0]) - r))), x1 = std::min(m.w - 1, int(std::ceil(std::max(a[0], b[0]) + r)));
  const int y0 = std::max(0, int(std::floor(std::min(a[1], b[1]) - r))), y1 = std::min(m.h - 1, int(std::ceil(std::max(a[1], b[1]) + r)));
  const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5 - a[0], py = y + 0.5 - a[1];
      const double t = l2 > 0 ? std::clamp((px * dx + py * dy) / l2, 0.0, 1.0) : 0.0;
      const double ex = px - t * dx, ey = py - t * dy;
      if (ex * ex + ey * ey <= r * r) m.v[size_t(y) * size_t(m.w) + size_t(x)] = 1;
    }
}

// Exact squared Euclidean distance transform (Felzenszwalb and Huttenlocher): per pixel, the squared
// distance to the nearest pixel with mask value `to`.
std::vector<double> distance_squared(const Mask& m, uint8_t to) {
  const double inf = 1e20;
  const int w = m.w, h = m.h, n = std::max(w, h);
  std::vector<double> d(size_t(w) * size_t(h));
  for (size_t i = 0; i < d.size(); ++i) d[i] = m.v[i] == to ? 0 : inf;
  const size_t N = size_t(n);
  std::vector<double> f(N), out(N), z(N + 1);
  std::vector<size_t> v(N);
  // Lower envelope of the parabolas f[q] + (x - q)^2 (f stays finite: 1e20 for "none").
  auto pass = [&](size_t len) {
    size_t k = 0;
    v[0] = 0, z[0] = -inf, z[1] = inf;
    auto meet = [&](size_t q, size_t r) {
      const double dq = double(q), dr = double(r);
      return ((f[q] + dq * dq) - (f[r] + dr * dr)) / (2 * dq - 2 * dr);
    };
    for (size_t q = 1; q < len; ++q) {
      double x = meet(q, v[k]);
      while (x <= z[k]) x = meet(q, v[--k]);  // z[0] = -inf stops it
      ++k;
      v[k] = q, z[k] = x, z[k + 1] = inf;
    }
    k = 0;
    for (size_t q = 0; q < len; ++q) {
      while (z[k + 1] < double(q)) ++k;
      const double dq = double(q) - double(v[k]);
      out[q] = dq * dq + f[v[k]];
    }
  };
  for (int x = 0; x < w; ++x) {
    for (int y = 0; y < h; ++y) f[size_t(y)] = d[size_t(y) * size_t(w) + size_t(x)];
    pass(size_t(h));
    for (int y = 0; y < h; ++y) d[size_t(y) * size_t(w) + size_t(x)] = out[size_t(y)];
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) f[size_t(x)] = d[size_t(y) * size_t(w) + size_t(x)];
    pass(size_t(w));
    for (int x = 0; x < w; ++x) d[size_t(y) * size_t(w) + size_t(x)] = out[size_t(x)];
  }
  return d;
}

// Morphological closing by a disc of radius r: the raster alpha hull of the mask (the complement
// of every empty disc of radius r), which fills gaps narrower than 2r. Worked out in the window of
// the set's bounds grown by r + 2 (the dilation cannot reach further, and the ring beyond it is
// empty, so distances to empty pixels inside the window are exact).
void close_mask(Mask& m, double r) {
  if (!(r > 0)) return;
  int x0 = m.w, y0 = m.h, x1 = -1, y1 = -1;
  for (int y = 0; y < m.h; ++y)
    for (int x = 0; x < m.w; ++x)
      if (m.v[size_t(y) * size_t(m.w) + size_t(x)]) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  if (x1 < 0) return;
  const int grow = int(std::ceil(r)) + 2;
  x0 = std::max(0, x0 - grow), y0 = std::max(0, y0 - grow), x1 = std::min(m.w - 1, x1 + grow), y1 = std::min(m.h - 1, y1 + grow);
  Mask win(x1 - x0 + 1, y1 - y0 + 1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) win.v[size_t(y - y0) * size_t(win.w) + size_t(x - x0)] = m.v[size_t(y) * size_t(m.w) + size_t(x)];
  const std::vector<double> to_set = distance_squared(win, 1);
  Mask dilated(win.w, win.h);
  for (size_t i = 0; i < win.v.size(); ++i) dilated.v[i] = to_set[i] <= r * r;
  const std::vector<double> to_gap = distance_squared(dilated, 0);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const size_t i = size_t(y - y0) * size_t(win.w) + size_t(x - x0);
      m.v[size_t(y) * size_t(m.w) + size_t(x)] = dilated.v[i] && to_gap[i] > r * r;
    }
}

std::vector<P2> convex_hull(const std::vector<P2>& pts) {
  std::vector<K::Point_2> in, out;
  for (const P2& p : pts) in.emplace_back(p[0], p[1]);
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));
  std::vector<P2> h;
  for (const K::Point_2& p : out) h.push_back({p.x(), p.y()});
  return h;
}

// ---- projection ------------------------------------------------------------------------------------

struct Projector {
  Mat4 clip;
  double w, h;  // target pixels
  bool operator()(const Point3& p, P2& out) const { return project_to_window(clip, p, w, h, out); }
};

double path_length(const Stroke& s) {
  double l = 0;
  for (size_t i = 1; i < s.points.size(); ++i) l += std::hypot(s.points[i].x - s.points[i - 1].x, s.points[i].y - s.points[i - 1].y);
  return l;
}

// Douglas-Peucker simplification, then the number of reversals: sharp turns (above `angle`) whose
// direction alternates, as a zig-zag's do.
int reversals(const std::vector<P2>& all, double tolerance, double angle) {
  // At most about 1,024 points (Douglas-Peucker is quadratic at worst).
  std::vector<P2> pts;
  const size_t stride = std::max<size_t>(1, all.size() / 1024);
  for (size_t i = 0; i < all.size(); i += stride) pts.push_back(all[i]);
  if (!all.empty() && (all.size() - 1) % stride) pts.push_back(all.back());
  if (pts.size() < 3) return 0;
  std::vector<uint8_t> keep(pts.size(), 0);
  keep.front() = keep.back() = 1;
  std::vector<std::pair<size_t, size_t>> stack{{0, pts.size() - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    double worst = -1;
    size_t at = a;
    const double dx = pts[b][0] - pts[a][0], dy = pts[b][1] - pts[a][1], l = std::hypot(dx, dy);
    for (size_t i = a + 1; i < b; ++i) {
      const double ex = pts[i][0] - pts[a][0], ey = pts[i][1] - pts[a][1];
      const double d = l > 0 ? std::fabs(ex * dy - ey * dx) / l : std::hypot(ex, ey);
      if (d > worst) worst = d, at = i;
    }
    if (worst > tolerance) {
      keep[at] = 1;
      stack.push_back({a, at}), stack.push_back({at, b});
    }
  }
  std::vector<P2> s;
  for (size_t i = 0; i < pts.size(); ++i)
    if (keep[i]) s.push_back(pts[i]);
  // Sharp turns that alternate in direction (a curl or a U turns one way only).
  int n = 0, last = 0;
  for (size_t i = 1; i + 1 < s.size(); ++i) {
    const double ax = s[i][0] - s[i - 1][0], ay = s[i][1] - s[i - 1][1], bx = s[i + 1][0] - s[i][0], by = s[i + 1][1] - s[i][1];
    const double c = ax * by - ay * bx;
    const double turn = std::atan2(std::fabs(c), ax * bx + ay * by);
    if (turn < angle) continue;
    const int sign = c > 0 ? 1 : -1;
    if (sign != last) ++n;
    last = sign;
  }
  return n > 0 ? n - 1 : 0;  // reversals: changes of turning direction
}

void check_options(const SketchOptions& o) {
  if (!(o.time_gap >= 0) || !std::isfinite(o.time_gap)) throw Error("the stroke time gap must be >= 0 seconds");
  if (!(o.join_distance >= 0 && o.join_distance <= 1)) throw Error("the stroke join distance must be in [0, 1]");
  if (!(o.closed_gap >= 0 && o.closed_gap <= 1)) throw Error("the closed-stroke gap must be in [0, 1]");
  if (!(o.reversal_angle > 0 && o.reversal_angle < 3.15)) throw Error("the reversal angle must be in (0, pi]");
  if (o.zigzag_reversals < 1 || o.zigzag_reversals > 1000) throw Error("zig-zag reversals must be between 1 and 1000");
  if (o.mask_size < 16 || o.mask_size > 4096) throw Error("the sketch mask size must be between 16 and 4096 pixels");
  if (!(o.intent_weight >= 0 && o.intent_weight <= 1)) throw Error("the intent weight wc must be in [0, 1]");
  if (!(o.inside_recall > 0 && o.inside_recall <= 1)) throw Error("the inside recall must be in (0, 1]");
  if (o.gallery < 1 || o.gallery > 64) throw Error("the gallery holds between 1 and 64 alternatives");
  if (!(o.gallery_ratio >= 0 && o.gallery_ratio <= 1)) throw Error("the gallery ratio must be in [0, 1]");
  if (!(o.min_feature >= 0) || !std::isfinite(o.min_feature)) throw Error("the minimum feature size must be >= 0");
  if (!(o.relief > 0 && o.relief <= 1)) throw Error("the relief factor must be in (0, 1]");
}

void check_sketch(const Sketch& s) {
  if (s.width < 1 || s.height < 1 || s.width > 65536 || s.height > 65536)
    throw Error("a sketch needs a canvas between 1 and 65536 pixels per side");
  if (s.strokes.empty()) throw Error("the sketch has no strokes");
  size_t points = 0;
  for (const Stroke& k : s.strokes) points += k.points.size();
  if (s.strokes.size() > 10000 || points > 1000000) throw Error("the sketch has too many strokes or points (at most 10,000 and 1,000,000)");
  for (const Stroke& k : s.strokes) {
    if (k.points.empty()) throw Error("a stroke of the sketch has no points");
    for (const SketchPoint& p : k.points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.t)) throw Error("a sketch point is not finite");
  }
  for (double c : s.camera.view)
    if (!std::isfinite(c)) throw Error("the sketch camera is not finite");
  for (double c : s.camera.projection)
    if (!std::isfinite(c)) throw Error("the sketch camera is not finite");
}

std::array<double, 3> read3(const nlohmann::json& j, const char* key) {
  const auto v = j.at(key).get<std::vector<double>>();
  if (v.size() != 3) throw Error(std::string("the camera's ") + key + " needs 3 numbers");
  for (double c : v)
    if (!std::isfinite(c)) throw Error(std::string("the camera's ") + key + " is not finite");
  return {v[0], v[1], v[2]};
}

Camera camera_from(const nlohmann::json& j, double aspect) {
  Camera c;
  if (j.contains("view")) {
    const auto view = j.at("view").get<std::vector<double>>();
    const auto proj = j.at("projection").get<std::vector<double>>();
    if (view.size() != 16 || proj.size() != 16) throw Error("the camera's view and projection need 16 numbers each");
    for (int i = 0; i < 16; ++i) {
      if (!std::isfinite(view[size_t(i)]) || !std::isfinite(proj[size_t(i)])) throw Error("the camera matrices are not finite");
      c.view[size_t(i)] = view[size_t(i)], c.projection[size_t(i)] = proj[size_t(i)];
    }
    c.orthographic = proj[15] != 0;
    return c;
  }
  const Vec3 eye = read3(j, "eye"), target = read3(j, "target");
  const Vec3 up = j.contains("up") ? read3(j, "up") : Vec3{0, 1, 0};
  c = Camera::look_at(eye, target, up);
  const double dist = std::sqrt((eye[0] - target[0]) * (eye[0] - target[0]) + (eye[1] - target[1]) * (eye[1] - target[1]) +
                                (eye[2] - target[2]) * (eye[2] - target[2]));
  if (!(dist > 0)) throw Error("the camera's eye and target coincide");
  const double fov = j.value("fov", 0.0);
  const double near_dist = j.value("near", dist * 0.01), far_dist = j.value("far", dist * 100);
  if (fov > 0) {
    c.set_perspective(fov, aspect, near_dist, far_dist);
  } else {
    const double hw = j.at("height_world").get<double>();
    if (!(hw > 0) || !std::isfinite(hw)) throw Error("an orthographic camera needs height_world > 0");
    c.set_orthographic(-hw / 2 * aspect, hw / 2 * aspect, -hw / 2, hw / 2, near_dist, far_dist);
  }
  return c;
}

}  // namespace

const char* stroke_shape_name(StrokeShape s) {
  switch (s) {
    case StrokeShape::line: return "line";
    case StrokeShape::closed: return "closed";
    case StrokeShape::zigzag: return "zigzag";
  }
  return "line";
}

Camera parse_camera(const std::string& text, double aspect) {
  if (!(aspect > 0) || !std::isfinite(aspect)) throw Error("the camera needs a positive aspect ratio");
  try {
    return camera_from(nlohmann::json::parse(text), aspect);
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("bad camera: ") + e.what());
  }
}

Sketch parse_sketch(const std::string& text) {
  Sketch s;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    const double w = j.at("width").get<double>(), h = j.at("height").get<double>();
    if (!(w >= 1 && w <= 65536 && h >= 1 && h <= 65536) || w != std::floor(w) || h != std::floor(h))
      throw Error("a sketch's width and height must be whole numbers of pixels between 1 and 65536");
    s.width = int(w), s.height = int(h);
    s.camera = camera_from(j.at("camera"), w / h);
    double clock = 0;
    for (const auto& k : j.at("strokes")) {
      Stroke stroke;
      const auto& pts = k.is_object() ? k.at("points") : k;
      bool timed = true;
      for (const auto& p : pts) {
        const auto v = p.get<std::vector<double>>();
        if (v.size() < 2) throw Error("a stroke point needs x and y");
        if (v.size() < 3) timed = false;
        stroke.points.push_back({v[0], v[1], v.size() > 2 ? v[2] : 0.0});
      }
      if (!timed)
        for (size_t i = 0; i < stroke.points.size(); ++i) stroke.points[i].t = clock + 1 + 0.01 * double(i);
      if (!stroke.points.empty()) clock = stroke.points.back().t;
      s.strokes.push_back(std::move(stroke));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("bad sketch: ") + e.what());
  }
  check_sketch(s);
  return s;
}

std::vector<StrokeSet> stroke_sets(const Sketch& sketch, const SketchOptions& o) {
  check_options(o);
  check_sketch(sketch);
  const double diag = std::hypot(double(sketch.width), double(sketch.height));
  std::vector<uint32_t> order(sketch.strokes.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return sketch.strokes[a].points.front().t < sketch.strokes[b].points.front().t;
  });
  // Nearest distance between a set's strokes and a stroke, on at most 256 points of each stroke.
  auto gap = [&](const StrokeSet& set, const Stroke& k) {
    double best = 1e300;
    const size_t kb = std::max<size_t>(1, k.points.size() / 256);
    for (uint32_t si : set.strokes) {
      const auto& pts = sketch.strokes[si].points;
      const size_t ka = std::max<size_t>(1, pts.size() / 256);
      for (size_t i = 0; i < pts.size(); i += ka)
        for (size_t j = 0; j < k.points.size(); j += kb) best = std::min(best, std::hypot(pts[i].x - k.points[j].x, pts[i].y - k.points[j].y));
    }
    return best;
  };
  std::vector<StrokeSet> sets;
  double last_end = -1e300;
  for (uint32_t i : order) {
    const Stroke& k = sketch.strokes[i];
    if (!sets.empty() && k.points.front().t - last_end <= o.time_gap && gap(sets.back(), k) <= o.join_distance * diag)
      sets.back().strokes.push_back(i);
    else
      sets.push_back({{i}, StrokeShape::line, 0, 0, 0, 0});
    last_end = std::max(last_end, k.points.back().t);
  }
  for (StrokeSet& set : sets) {
    set.min_x = set.min_y = 1e300, set.max_x = set.max_y = -1e300;
    std::vector<P2> all;
    double length = 0;
    bool closed = false;
    int turns = 0;
    for (uint32_t si : set.strokes) {
      const Stroke& k = sketch.strokes[si];
      for (const SketchPoint& p : k.points) {
        all.push_back({p.x, p.y});
        set.min_x = std::min(set.min_x, p.x), set.max_x = std::max(set.max_x, p.x);
        set.min_y = std::min(set.min_y, p.y), set.max_y = std::max(set.max_y, p.y);
      }
      const double l = path_length(k);
      length += l;
      const SketchPoint &a = k.points.front(), &b = k.points.back();
      if (l > 0.02 * diag && std::hypot(a.x - b.x, a.y - b.y) <= o.closed_gap * l) closed = true;
    }
    const double extent = std::hypot(set.max_x - set.min_x, set.max_y - set.min_y);
    for (uint32_t si : set.strokes) {
      std::vector<P2> pts;
      for (const SketchPoint& p : sketch.strokes[si].points) pts.push_back({p.x, p.y});
      turns += reversals(pts, std::max(1.0, 0.05 * extent), o.reversal_angle);
    }
    // Several strokes end to end that come back to their start are closed too.
    if (!closed && set.strokes.size() > 1 && length > 0.02 * diag &&
        std::hypot(all.front()[0] - all.back()[0], all.front()[1] - all.back()[1]) <= o.closed_gap * length)
      closed = true;
    if (closed) set.shape = StrokeShape::closed;
    else if (turns >= o.zigzag_reversals || set.strokes.size() >= 3) set.shape = StrokeShape::zigzag;
  }
  return sets;
}

SketchReading read_sketch(const Mesh& scene, const GroupingResult& g, const Sketch& sketch, const SketchOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  SketchReading reading;
  reading.sets = stroke_sets(sketch, o);
  const double s = double(o.mask_size) / double(std::max(sketch.width, sketch.height));
  const int mw = std::max(1, int(std::ceil(sketch.width * s))), mh = std::max(1, int(std::ceil(sketch.height * s)));
  const double brush = std::max(1.0, 0.006 * std::hypot(double(mw), double(mh)));
  const Projector project{multiply(sketch.camera.projection, sketch.camera.view), double(mw), double(mh)};

  // The sketch's area: each set drawn with a brush, closed sets filled, zig-zags closed over
  // their width; then the union closed over the gaps between sets (its alpha shape).
  std::vector<Mask> set_masks;
  Mask sketch_mask(mw, mh);
  for (const StrokeSet& set : reading.sets) {
    Mask m(mw, mh);
    std::vector<P2> all;
    for (uint32_t si : set.strokes) {
      const auto& pts = sketch.strokes[si].points;
      for (size_t i = 0; i < pts.size(); ++i) {
        const P2 a{pts[i].x * s, pts[i].y * s};
        const P2 b = i + 1 < pts.size() ? P2{pts[i + 1].x * s, pts[i + 1].y * s} : a;
        draw_segment(m, a, b, brush);
        all.push_back(a);
      }
    }
    if (set.shape == StrokeShape::closed) {
      fill_polygon(m, all);
    } else if (set.shape == StrokeShape::zigzag) {
      // The minor extent of the set (2-D PCA) is about the spacing of its arms.
      double cx = 0, cy = 0;
      for (const P2& p : all) cx += p[0] / double(all.size()), cy += p[1] / double(all.size());
      double sxx = 0, syy = 0, sxy = 0;
      for (const P2& p : all) sxx += (p[0] - cx) * (p[0] - cx), syy += (p[1] - cy) * (p[1] - cy), sxy += (p[0] - cx) * (p[1] - cy);
      const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
      const double minor = std::sqrt(std::max(0.0, (tr / 2 - std::sqrt(std::max(0.0, tr * tr / 4 - det))) / double(all.size())));
      close_mask(m, std::max(brush, 2.0 * minor));  // 2 sigma ~ half the width of a uniform band
    }
    sketch_mask.unite(m);
    set_masks.push_back(std::move(m));
  }
  if (reading.sets.size() > 1) {
    // Half the largest distance from a set to its nearest neighbour (bounding boxes), so that the
    // sets join into one area.
    double widest = 0;
    for (size_t a = 0; a < reading.sets.size(); ++a) {
      double nearest = 1e300;
      for (size_t b = 0; b < reading.sets.size(); ++b) {
        if (a == b) continue;
        const StrokeSet &A = reading.sets[a], &B = reading.sets[b];
        const double dx = std::max({0.0, B.min_x - A.max_x, A.min_x - B.max_x}), dy = std::max({0.0, B.min_y - A.max_y, A.min_y - B.max_y});
        nearest = std::min(nearest, std::hypot(dx, dy) * s);
      }
      widest = std::max(widest, nearest);
    }
    close_mask(sketch_mask, std::min(0.25 * std::hypot(double(mw), double(mh)), widest / 2 + brush));
  }
  const size_t sketch_area = sketch_mask.count();
  if (sketch_area == 0) throw Error("the sketch lies outside its canvas");
  int sx0 = mw, sy0 = mh, sx1 = -1, sy1 = -1;
  for (int y = 0; y < mh; ++y)
    for (int x = 0; x < mw; ++x)
      if (sketch_mask.v[size_t(y) * size_t(mw) + size_t(x)]) sx0 = std::min(sx0, x), sx1 = std::max(sx1, x), sy0 = std::min(sy0, y), sy1 = std::max(sy1, y);

  // What the view shows of each element (front-most triangles), and its projected area alone:
  // the visibility meter with the sketch's camera (a square render; only ratios are used).
  const size_t n = g.elements.size();
  VisibilityOptions vo;
  vo.cameras = {sketch.camera};
  vo.resolution = std::max(mw, mh);
  const VisibilityMeter meter(scene, g.elements, vo);
  std::vector<double> shown(n, 0.0), alone(n, 0.0);
  for (uint32_t e = 0; e < n; ++e) shown[e] = meter.shown_pixels(0, e), alone[e] = meter.alone_pixels(0, e);

  // Each candidate's projected envelope: the convex hull of its members (proximity, similarity),
  // or the alpha shape of the members' projected hulls over the path's step (regularity).
  std::vector<std::vector<P2>> projected(n);
  std::vector<uint8_t> in_view(n, 1);
  for (const Element& e : g.elements)
    for (const Point3& q : e.hull_points) {
      P2 p;
      if (project(q, p)) projected[e.id].push_back(p);
      else in_view[e.id] = 0;
    }
  std::vector<SketchTarget> targets;
  for (uint32_t c = 0; c < g.candidates.size(); ++c) {
    const Candidate& k = g.candidates[c];
    bool ok = true;
    double bx0 = 1e300, by0 = 1e300, bx1 = -1e300, by1 = -1e300;
    for (uint32_t m : k.members) {
      ok = ok && in_view[m] && !projected[m].empty();
      for (const P2& p : projected[m]) bx0 = std::min(bx0, p[0]), bx1 = std::max(bx1, p[0]), by0 = std::min(by0, p[1]), by1 = std::max(by1, p[1]);
    }
    if (!ok || bx1 < sx0 || bx0 > sx1 + 1 || by1 < sy0 || by0 > sy1 + 1) continue;  // behind the eye, or beside the sketch
    Mask hull(mw, mh);
    if (k.type == GroupType::regularity) {
      for (uint32_t m : k.members) fill_polygon(hull, convex_hull(projected[m]));
      std::vector<double> steps;
      auto step = [&](uint32_t p, uint32_t q) {
        P2 a, b;
        if (project(g.elements[p].centroid, a) && project(g.elements[q].centroid, b)) steps.push_back(std::hypot(a[0] - b[0], a[1] - b[1]));
      };
      for (size_t i = 1; i < k.path.size(); ++i) step(k.path[i - 1], k.path[i]);
      // A grid: steps along its rows and from row to row (first members), so the closing spans both.
      for (size_t r = 0; r < k.rows.size(); ++r) {
        for (size_t i = 1; i < k.rows[r].size(); ++i) step(k.rows[r][i - 1], k.rows[r][i]);
        if (r > 0) step(k.rows[r - 1].front(), k.rows[r].front());
      }
      if (!steps.empty()) {
        std::nth_element(steps.begin(), steps.begin() + long(steps.size() / 2), steps.end());
        close_mask(hull, steps[steps.size() / 2] / 2 + 1);
      }
    } else {
      std::vector<P2> pts;
      for (uint32_t m : k.members) pts.insert(pts.end(), projected[m].begin(), projected[m].end());
      fill_polygon(hull, convex_hull(pts));
    }
    const size_t area = hull.count(), common = overlap(hull, sketch_mask);
    if (area == 0 || common == 0) continue;
    SketchTarget t;
    t.candidate = c;
    t.precision = double(common) / double(area);
    t.recall = double(common) / double(sketch_area);
    t.f1 = 2 * t.precision * t.recall / (t.precision + t.recall);
    double sh = 0, al = 0;
    for (uint32_t m : k.members) sh += shown[m], al += alone[m];
    t.visible = al > 0 ? std::min(1.0, sh / al) : 0.0;
    t.score = t.f1 * t.visible;
    for (const Mask& m : set_masks) {
      const size_t a = m.count();
      if (a && double(overlap(m, hull)) >= o.inside_recall * double(a)) ++t.exemplar_sets;
    }
    if (t.score > 0) targets.push_back(t);
  }
  if (targets.empty()) throw Error("the sketch covers no visible group");
  std::stable_sort(targets.begin(), targets.end(), [](const SketchTarget& a, const SketchTarget& b) { return a.score > b.score; });

  // The operator from the stroke sets' shapes (Sec. 5.5.2).
  size_t fills = 0, lines = 0;
  for (const StrokeSet& set : reading.sets) (set.shape == StrokeShape::line ? lines : fills) += 1;
  auto regular = [&](const SketchTarget& t) {
    const Candidate& k = g.candidates[t.candidate];
    return k.type == GroupType::regularity && (k.path.size() >= 3 || is_grid(k));
  };
  if (fills && lines) {
    reading.op = SketchOperator::base_shape;
  } else if (lines) {
    reading.op = SketchOperator::summarize;
  } else {
    reading.op = SketchOperator::embrace;
    // Several closed shapes, each inside the best regular group and smaller than half of it,
    // sketch the exemplars of a summarization.
    if (fills >= 2)
      for (const SketchTarget& t : targets)
        if (regular(t) && t.score >= o.gallery_ratio * targets[0].score && t.exemplar_sets == reading.sets.size()) {
          bool small = true;
          const double hull_px = t.recall * double(sketch_area) / t.precision;  // = area of the hull
          for (const Mask& m : set_masks) small = small && double(m.count()) < 0.5 * hull_px;
          if (small) reading.op = SketchOperator::summarize;
          break;
        }
  }
  if (reading.op == SketchOperator::summarize) {
    std::vector<SketchTarget> kept;
    for (const SketchTarget& t : targets)
      if (regular(t)) kept.push_back(t);
    if (kept.empty()) reading.op = SketchOperator::embrace;  // nothing regular under the strokes
    else targets = kept;
  }
  reading.targets = std::move(targets);
  reading.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return reading;
}

std::vector<SketchAbstraction> abstract_by_sketch(const Mesh& scene, const GroupingResult& g, const Sketch& sketch,
                                                  const GroupingOptions& go, const SketchOptions& o, const SketchReading* given) {
  const SketchReading reading = given ? *given : read_sketch(scene, g, sketch, o);
  const double s = double(o.mask_size) / double(std::max(sketch.width, sketch.height));
  const Projector project{multiply(sketch.camera.projection, sketch.camera.view), double(sketch.width) * s, double(sketch.height) * s};
  // Towards the viewer: the eye (perspective) or the view axis (orthographic) in world space.
  const Mat4& V = sketch.camera.view;
  const Point3 axis{V[2], V[6], V[10]};
  const Point3 eye{-(V[0] * V[12] + V[1] * V[13] + V[2] * V[14]), -(V[4] * V[12] + V[5] * V[13] + V[6] * V[14]),
                   -(V[8] * V[12] + V[9] * V[13] + V[10] * V[14])};
  std::vector<SketchAbstraction> gallery;
  for (const SketchTarget& t : reading.targets) {
    if (gallery.size() >= o.gallery || t.score < o.gallery_ratio * reading.targets[0].score) break;
    const Candidate& k = g.candidates[t.candidate];
    SketchAbstraction a;
    a.target = t;
    a.op = reading.op;
    auto t1 = std::chrono::steady_clock::now();
    a.regrouping = regroup_with_intent(g, t.candidate, go, o.intent_weight);
    a.regroup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    t1 = std::chrono::steady_clock::now();
    for (uint32_t p = 0; p < a.regrouping.label.size(); ++p)
      if (a.regrouping.label[p] == int32_t(t.candidate)) a.members.push_back(p);
    if (a.members.empty()) continue;
    bool seen = false;  // candidates of different types over the same elements give one alternative
    for (const SketchAbstraction& b : gallery) seen = seen || b.members == a.members;
    if (seen && a.op != SketchOperator::summarize) continue;
    try {
      if (a.op == SketchOperator::summarize) {
        // A grid is summarised row by row: its longest row stands for the rows.
        const std::vector<uint32_t>* line = &k.path;
        for (const std::vector<uint32_t>& row : k.rows)
          if (row.size() > line->size()) line = &row;
        const std::vector<uint32_t>& ref = *line;
        if (ref.size() < 3) continue;
        SummarizeOptions so;
        so.min_feature = o.min_feature;
        so.count = std::clamp<size_t>(t.exemplar_sets, 2, ref.size() - 1);
        // Closed stroke sets sketch the exemplars' size: their extent along the projected path
        // over a member's.
        bool shapes = true;
        for (const StrokeSet& set : reading.sets) shapes = shapes && set.shape != StrokeShape::line;
        P2 a0, a1;
        if (shapes && project(*ideal_position(k, ref.front()), a0) && project(*ideal_position(k, ref.back()), a1)) {
          const double dx = a1[0] - a0[0], dy = a1[1] - a0[1], l = std::hypot(dx, dy);
          if (l > 0) {
            auto along = [&](const std::vector<P2>& pts) {
              double lo = 1e300, hi = -1e300;
              for (const P2& p : pts) lo = std::min(lo, (p[0] * dx + p[1] * dy) / l), hi = std::max(hi, (p[0] * dx + p[1] * dy) / l);
              return hi - lo;
            };
            double member = 0;
            for (uint32_t m : ref) {
              std::vector<P2> pts;
              for (const Point3& q : g.elements[m].hull_points) {
                P2 p;
                if (project(q, p)) pts.push_back(p);
              }
              member += along(pts) / double(ref.size());
            }
            std::vector<double> ratios;
            for (const StrokeSet& set : reading.sets) {
              std::vector<P2> pts;
              for (uint32_t si : set.strokes)
                for (const SketchPoint& p : sketch.strokes[si].points) pts.push_back({p.x * s, p.y * s});
              if (member > 0) ratios.push_back(along(pts) / member);
            }
            if (!ratios.empty()) {
              std::nth_element(ratios.begin(), ratios.begin() + long(ratios.size() / 2), ratios.end());
              so.exemplar_scale = std::clamp(ratios[ratios.size() / 2], 0.25, double(ref.size()) / double(so.count));
            }
          }
        }
        a.exemplars = so.count;
        a.exemplar_scale = so.exemplar_scale;
        a.members = is_grid(k) ? k.members : k.path;
        std::sort(a.members.begin(), a.members.end());
        a.mesh = summarize(scene, g.elements, k, so);
      } else if (a.op == SketchOperator::base_shape) {
        if (a.members.size() < 2) continue;
        BaseShapeOptions bo;
        bo.relief = o.relief;
        Point3 c{0, 0, 0};
        for (uint32_t m : a.members)
          for (int d = 0; d < 3; ++d) c[d] += g.elements[m].centroid[d] / double(a.members.size());
        Point3 towards = sketch.camera.orthographic ? axis : Point3{eye[0] - c[0], eye[1] - c[1], eye[2] - c[2]};
        const double l = std::sqrt(towards[0] * towards[0] + towards[1] * towards[1] + towards[2] * towards[2]);
        if (l > 0)
          for (double& d : towards) d /= l;
        bo.toward_viewer = a.toward_viewer = towards;
        a.mesh = substitute_base_shape(scene, g.elements, a.members, bo);
      } else {
        try {
          a.mesh = embrace(scene, g.elements, a.members, o.embrace_shape);
        } catch (const Error&) {
          a.mesh = embrace(scene, g.elements, a.members, EmbraceShape::box);  // flat members: no hull
        }
      }
    } catch (const Error&) {
      continue;  // this target cannot take the operator; the next alternative may
    }
    a.operator_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    gallery.push_back(std::move(a));
  }
  if (gallery.empty()) throw Error("the sketched abstraction applies to none of the groups under the sketch");
  return gallery;
}

TransferredAbstraction transfer_sketch_abstraction(const Mesh& scene, const GroupingResult& g, const Sketch&,
                                                   const SketchAbstraction& a, const SketchOptions& o, const TransferOptions& t) {
  if (a.target.candidate >= g.candidates.size()) throw Error("the alternative does not belong to this grouping");
  Candidate group = g.candidates[a.target.candidate];
  if (a.op != SketchOperator::summarize) group.members = a.members;  // what won the cut
  OperatorSettings s;
  s.op = a.op;
  s.embrace_shape = o.embrace_shape;
  s.summarize.count = a.exemplars;
  s.summarize.exemplar_scale = a.exemplar_scale;
  s.summarize.min_feature = o.min_feature;
  s.base_shape.relief = o.relief;
  s.base_shape.toward_viewer = a.toward_viewer;
  TransferOptions to = t;
  to.similarity_threshold = std::min(1.0, std::max(t.similarity_threshold, 1e-6));
  return abstract_with_transfer(scene, g.elements, g.graph, group, s, to);
}

std::string sketch_json(const SketchReading& r, const std::vector<SketchAbstraction>& gallery, const GroupingResult& g) {
  nlohmann::ordered_json j;
  j["operator"] = sketch_operator_name(r.op);
  j["read_seconds"] = r.seconds;
  j["stroke_sets"] = nlohmann::ordered_json::array();
  for (const StrokeSet& s : r.sets)
    j["stroke_sets"].push_back({{"strokes", s.strokes}, {"shape", stroke_shape_name(s.shape)}, {"bounds", {s.min_x, s.min_y, s.max_x, s.max_y}}});
  j["targets"] = nlohmann::ordered_json::array();
  for (const SketchTarget& t : r.targets)
    j["targets"].push_back({{"candidate", t.candidate},
                            {"type", group_type_name(g.candidates[t.candidate].type)},
                            {"members", g.candidates[t.candidate].members.size()},
                            {"precision", t.precision},
                            {"recall", t.recall},
                            {"f1", t.f1},
                            {"visible", t.visible},
                            {"score", t.score},
                            {"exemplar_sets", t.exemplar_sets}});
  j["gallery"] = nlohmann::ordered_json::array();
  for (const SketchAbstraction& a : gallery) {
    nlohmann::ordered_json x = {{"candidate", a.target.candidate},
                                {"type", group_type_name(g.candidates[a.target.candidate].type)},
                                {"operator", sketch_operator_name(a.op)},
                                {"score", a.target.score},
                                {"members", a.members},
                                {"elements", a.mesh.element_names.size()},
                                {"triangles", a.mesh.triangle_count()},
                                {"intent", intent_force_name(a.regrouping.intent)},
                                {"regroup_seconds", a.regroup_seconds},
                                {"operator_seconds", a.operator_seconds}};
    if (a.op == SketchOperator::summarize) x["exemplars"] = a.exemplars, x["exemplar_scale"] = a.exemplar_scale;
    j["gallery"].push_back(x);
  }
  return j.dump(1);
}

}  // namespace formwerk::gestalt
