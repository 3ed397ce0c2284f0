#include "formwerk/gestalt/scenes.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/samples.h"

namespace formwerk::gestalt {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A scene under construction: elements tagged with their truth group; repeated ones can be
// jittered and dropped.
struct Builder {
  struct Item {
    Mesh mesh;
    std::string name;
    std::string group;
    bool repeated;
    double pitch;  // of the element's pattern, for jitter
  };
  std::vector<Item> items;
  void add(Mesh m, const std::string& name, const std::string& group, bool repeated = false, double pitch = 0) {
    items.push_back({std::move(m), name, group, repeated, pitch});
  }

  GestaltScene build(const SceneOptions& o) {
    Random rng(o.seed);
    // Drop: per group, remove a fraction of its repeated members (at least 2 stay).
    std::map<std::string, std::vector<size_t>> members;
    for (size_t i = 0; i < items.size(); ++i)
      if (items[i].repeated) members[items[i].group].push_back(i);
    std::vector<uint8_t> dropped(items.size(), 0);
    for (auto& [group, list] : members) {
      size_t remove = size_t(std::floor(o.drop * double(list.size())));
      remove = std::min(remove, list.size() > 2 ? list.size() - 2 : 0);
      for (size_t k = 0; k < remove; ++k) {
        size_t pick;
        do pick = list[size_t(rng.below(list.size()))];
        while (dropped[pick]);
        dropped[pick] = 1;
      }
    }
    GestaltScene s;
    std::map<std::string, size_t> group_index;
    for (size_t i = 0; i < items.size(); ++i) {
      if (dropped[i]) continue;
      Item& it = items[i];
      if (it.repeated && o.jitter > 0) {
        const double d[3] = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        for (size_t v = 0; v < it.mesh.vertex_count(); ++v)
          for (int k = 0; k < 3; ++k) it.mesh.positions[3 * v + k] += float(o.jitter * it.pitch * d[k] / std::sqrt(3.0));
      }
      const uint32_t id = uint32_t(s.mesh.element_names.empty() && s.mesh.triangles.empty() ? 0 : s.mesh.element_names.size());
      Mesh part = it.mesh;
      part.element_ids.clear();
      part.element_names = {it.name};
      append(s.mesh, part);
      auto [g, inserted] = group_index.emplace(it.group, s.truth.size());
      if (inserted) {
        s.truth.emplace_back();
        s.truth_names.push_back(it.group);
      }
      s.truth[g->second].push_back(id);
    }
    return s;
  }
};

Mesh box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return make_box({float(x0), float(y0), float(z0)}, {float(x1), float(y1), float(z1)});
}

// A closed annular-sector prism: radii r0 < r1, angles a0 < a1 (radians, about +y), heights y0 < y1.
Mesh wedge(double r0, double r1, double a0, double a1, double y0, double y1) {
  Mesh m;
  const double rr[2] = {r0, r1}, aa[2] = {a0, a1}, yy[2] = {y0, y1};
  for (int h = 0; h < 2; ++h)
    for (int a = 0; a < 2; ++a)
      for (int r = 0; r < 2; ++r)
        m.positions.insert(m.positions.end(), {float(rr[r] * std::cos(aa[a])), float(yy[h]), float(-rr[r] * std::sin(aa[a]))});
  // Vertex index: h * 4 + a * 2 + r.
  auto quad = [&](uint32_t p, uint32_t q, uint32_t s, uint32_t t) { m.triangles.insert(m.triangles.end(), {p, q, s, p, s, t}); };
  quad(0, 2, 3, 1);  // bottom (y0), facing down
  quad(4, 5, 7, 6);  // top
  quad(0, 1, 5, 4);  // side at a0
  quad(2, 6, 7, 3);  // side at a1
  quad(1, 3, 7, 5);  // outer
  quad(0, 4, 6, 2);  // inner
  return m;
}

GestaltScene facade(const SceneOptions& o) {
  Builder b;
  b.add(box(-1, -0.2, -0.4, 12, 13.5, -0.1), "wall", "wall");
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 6; ++c) {
      const double x = 2 * c, y = 1 + 3 * r;
      if (r == 0 && (c == 1 || c == 4)) {
        b.add(box(x - 0.1, 0, -0.1, x + 1.1, 2.6, 0.2), "door_" + std::to_string(c), "doors", true, 2.0);
      } else {
        b.add(box(x, y, -0.1, x + 1, y + 1.6, 0.05), "window_" + std::to_string(r) + "_" + std::to_string(c), "windows", true, 2.0);
      }
    }
  b.add(box(-1.3, 13.5, -0.5, 12.3, 14.0, 0.4), "cornice", "cornice");
  return b.build(o);
}

GestaltScene temple(const SceneOptions& o) {
  Builder b;
  for (int k = 0; k < 3; ++k)
    b.add(box(-8 + 0.4 * k, 0.25 * k, -4.5 + 0.4 * k, 8 - 0.4 * k, 0.25 * (k + 1), 4.5 - 0.4 * k), "stylobate_" + std::to_string(k),
          "stylobate");
  auto column = [&](double x, double z, const std::string& name, const std::string& group, double pitch) {
    Mesh c = make_tube({float(x), 0.75f, float(z)}, {float(x), 5.5f, float(z)}, 0.35f, 0.3f, 16);
    append(c, box(x - 0.45, 5.5, z - 0.45, x + 0.45, 5.75, z + 0.45));
    c.element_ids.clear();
    b.add(c, name, group, true, pitch);
  };
  int n = 0;
  for (int i = 0; i < 8; ++i) {
    const double x = -6.3 + i * 1.8;
    column(x, -3.3, "column_" + std::to_string(n++), "peristyle", 1.8);
    column(x, 3.3, "column_" + std::to_string(n++), "peristyle", 1.8);
  }
  for (int j = 1; j < 3; ++j) {
    const double z = -3.3 + j * 2.2;
    column(-6.3, z, "column_" + std::to_string(n++), "peristyle", 2.2);
    column(6.3, z, "column_" + std::to_string(n++), "peristyle", 2.2);
  }
  // The cella: four walls around a row of inner columns.
  b.add(box(-4, 0.75, -1.9, 4, 5.5, -1.6), "cella_wall_south", "cella");
  b.add(box(-4, 0.75, 1.6, 4, 5.5, 1.9), "cella_wall_north", "cella");
  b.add(box(-4, 0.75, -1.6, -3.7, 5.5, 1.6), "cella_wall_west", "cella");
  b.add(box(3.7, 0.75, -1.6, 4, 5.5, 1.6), "cella_wall_east", "cella");
  for (int i = 0; i < 4; ++i) {
    Mesh c = make_tube({float(-2.4 + 1.6 * i), 0.75f, 0}, {float(-2.4 + 1.6 * i), 5.0f, 0}, 0.25f, 0.22f, 16);
    c.element_ids.clear();
    b.add(c, "inner_column_" + std::to_string(i), "inner_columns", true, 1.6);
  }
  b.add(box(-7.2, 5.75, -4, 7.2, 6.6, 4), "roof", "roof");
  return b.build(o);
}

GestaltScene spiral_stair(const SceneOptions& o) {
  Builder b;
  const double turn = 20 * kPi / 180, rise = 0.2;
  Mesh post = make_tube({0, 0, 0}, {0, float(24 * rise + 1.2), 0}, 0.3f, 0.3f, 20);
  post.element_ids.clear();
  b.add(post, "post", "post");
  for (int i = 0; i < 24; ++i) {
    const double a0 = i * turn, y = i * rise;
    b.add(wedge(0.3, 1.6, a0, a0 + turn * 0.95, y, y + 0.08), "step_" + std::to_string(i), "steps", true, 0.5);
    const double am = a0 + 0.5 * turn;
    const float bx = float(1.5 * std::cos(am)), bz = float(-1.5 * std::sin(am));
    Mesh baluster = make_tube({bx, float(y + 0.08), bz}, {bx, float(y + 1.0), bz}, 0.03f, 0.03f, 8);
    baluster.element_ids.clear();
    b.add(baluster, "baluster_" + std::to_string(i), "balusters", true, 0.5);
  }
  return b.build(o);
}

GestaltScene city(const SceneOptions& o) {
  Builder b;
  b.add(box(-1, -0.2, -1, 18, 0, 18), "ground", "ground");
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      const double x = 3 * i + 0.5, z = 3 * j + 0.5;
      if ((i + j) % 2 == 0) {
        b.add(box(x, 0, z, x + 1.2, 5, z + 1.2), "tower_" + std::to_string(i) + "_" + std::to_string(j), "towers", true, 3.0);
      } else {
        Mesh house = box(x - 0.3, 0, z - 0.3, x + 1.5, 1.2, z + 1.5);
        append(house, box(x, 1.2, z, x + 1.2, 1.7, z + 1.2));  // a stepped roof
        house.element_ids.clear();
        b.add(house, "house_" + std::to_string(i) + "_" + std::to_string(j), "houses", true, 3.0);
      }
    }
  return b.build(o);
}

}  // namespace

std::vector<std::string> gestalt_scene_names() { return {"facade", "temple", "spiral_stair", "city"}; }

GestaltScene gestalt_scene(const std::string& name, const SceneOptions& o) {
  if (!(o.jitter >= 0 && o.jitter <= 0.5)) throw Error("scene jitter must be in [0, 0.5] of the pitch");
  if (!(o.drop >= 0 && o.drop <= 0.5)) throw Error("the dropped fraction must be in [0, 0.5]");
  if (name == "facade") return facade(o);
  if (name == "temple") return temple(o);
  if (name == "spiral_stair") return spiral_stair(o);
  if (name == "city") return city(o);
  throw Error("unknown Gestalt scene '" + name + "' (facade, temple, spiral_stair, city)");
}

}  // namespace formwerk::gestalt
