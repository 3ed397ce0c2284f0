#include "formwerk/gestalt/scenes.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/vec.h"

namespace formwerk::gestalt {

namespace {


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

// A square bar (4-sided tube) from a to b, its faces turned to the axes where it runs in a plane.
Mesh bar(double ax, double ay, double az, double bx, double by, double bz, double half) {
  Mesh m = make_tube({float(ax), float(ay), float(az)}, {float(bx), float(by), float(bz)}, float(half * std::sqrt(2.0)),
                     float(half * std::sqrt(2.0)), 4);
  m.element_ids.clear();
  return m;
}

GestaltScene truss_bridge(const SceneOptions& o) {
  // A Warren truss with verticals on each side (z = 0 and z = 4): top and bottom chords, nine
  // verticals at pitch 3, eight diagonals alternating in direction (mirror images of each other),
  // a deck of 24 planks across, three piers.
  Builder b;
  const int bays = 8;
  const double pitch = 3, height = 3, width = 4;
  for (int side = 0; side < 2; ++side) {
    const double z = side * width;
    const std::string s = std::to_string(side);
    b.add(box(-0.2, 0, z - 0.2, bays * pitch + 0.2, 0.4, z + 0.2), "bottom_chord_" + s, "chords");
    b.add(box(-0.2, height, z - 0.2, bays * pitch + 0.2, height + 0.4, z + 0.2), "top_chord_" + s, "chords");
    for (int i = 0; i <= bays; ++i)
      b.add(bar(i * pitch, 0.4, z, i * pitch, height, z, 0.12), "vertical_" + s + "_" + std::to_string(i), "verticals", true, pitch);
    for (int i = 0; i < bays; ++i) {
      const double x0 = i * pitch + 0.25, x1 = (i + 1) * pitch - 0.25;
      if (i % 2 == 0) b.add(bar(x0, 0.45, z, x1, height - 0.05, z, 0.1), "diagonal_" + s + "_" + std::to_string(i), "diagonals", true, pitch);
      else b.add(bar(x0, height - 0.05, z, x1, 0.45, z, 0.1), "diagonal_" + s + "_" + std::to_string(i), "diagonals", true, pitch);
    }
  }
  for (int k = 0; k < 24; ++k) {
    const double x = 0.05 + k * 1.0;
    b.add(box(x, 0.4, 0.2, x + 0.85, 0.55, width - 0.2), "plank_" + std::to_string(k), "deck", true, 1.0);
  }
  for (int p = 0; p < 3; ++p) {
    const double x = p * bays * pitch / 2;
    b.add(box(x - 0.6, -6, -0.6, x + 0.6, 0, width + 0.6), "pier_" + std::to_string(p), "piers", true, bays * pitch / 2);
  }
  return b.build(o);
}

GestaltScene japanese_house(const SceneOptions& o) {
  // About 750 elements: a raised floor of boards on a plinth, a 7 x 4 grid of posts, beams along
  // the top, shoji between the outer posts and along an inner partition (two panels per bay, each
  // a frame with a lattice of 3 vertical and 7 horizontal bars), rafters on both roof slopes, a
  // ridge, a veranda of boards on short posts along the front.
  Builder b;
  const int nx = 7, nz = 4;
  const double px = 1.8, pz = 1.8, floor_y = 0.6, wall = 2.2;
  const double lx = (nx - 1) * px, lz = (nz - 1) * pz;
  b.add(box(-0.3, 0, -0.3, lx + 0.3, floor_y - 0.1, lz + 0.3), "plinth", "plinth");
  for (int k = 0; k < 40; ++k) {
    const double x = -0.15 + k * (lx + 0.3) / 40;
    b.add(box(x, floor_y - 0.1, -0.15, x + (lx + 0.3) / 40 - 0.02, floor_y, lz + 0.15), "floor_board_" + std::to_string(k), "floor_boards", true,
          (lx + 0.3) / 40);
  }
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nz; ++j)
      b.add(bar(i * px, floor_y, j * pz, i * px, floor_y + wall + 0.2, j * pz, 0.09), "post_" + std::to_string(i) + "_" + std::to_string(j),
            "posts", true, px);
  const double top = floor_y + wall + 0.2;
  for (int j = 0; j < nz; ++j) b.add(box(-0.2, top, j * pz - 0.1, lx + 0.2, top + 0.25, j * pz + 0.1), "beam_x_" + std::to_string(j), "beams");
  for (int i = 0; i < nx; ++i) b.add(box(i * px - 0.1, top + 0.25, -0.2, i * px + 0.1, top + 0.45, lz + 0.2), "beam_z_" + std::to_string(i), "tie_beams");
  // Shoji: the bays of the outer walls (front and back along x, the two ends along z).
  int panel = 0;
  auto shoji = [&](double ax, double az, double bx, double bz) {
    const double len = std::hypot(bx - ax, bz - az), ux = (bx - ax) / len, uz = (bz - az) / len;
    for (int half = 0; half < 2; ++half) {
      const double s0 = 0.1 + half * (len / 2 - 0.05), s1 = s0 + len / 2 - 0.15;
      auto at = [&](double s, double y) { return std::array<double, 3>{ax + ux * s, y, az + uz * s}; };
      const std::string n = std::to_string(panel++);
      const double y0 = floor_y + 0.05, y1 = floor_y + wall - 0.05;
      // The frame: four bars as one element.
      Mesh frame;
      const auto p00 = at(s0, y0), p10 = at(s1, y0), p01 = at(s0, y1), p11 = at(s1, y1);
      append(frame, bar(p00[0], p00[1], p00[2], p10[0], p10[1], p10[2], 0.035));
      append(frame, bar(p01[0], p01[1], p01[2], p11[0], p11[1], p11[2], 0.035));
      append(frame, bar(p00[0], p00[1], p00[2], p01[0], p01[1], p01[2], 0.035));
      append(frame, bar(p10[0], p10[1], p10[2], p11[0], p11[1], p11[2], 0.035));
      frame.element_ids.clear();
      frame.element_names.clear();
      b.add(frame, "shoji_frame_" + n, "shoji_frames", true, len / 2);
      for (int v = 1; v <= 3; ++v) {
        const double s = s0 + v * (s1 - s0) / 4;
        const auto p = at(s, y0 + 0.05), q = at(s, y1 - 0.05);
        b.add(bar(p[0], p[1], p[2], q[0], q[1], q[2], 0.012), "lattice_v_" + n + "_" + std::to_string(v), "lattice_vertical", true, (s1 - s0) / 4);
      }
      for (int h = 1; h <= 7; ++h) {
        const double y = y0 + h * (y1 - y0) / 8;
        const auto p = at(s0 + 0.05, y), q = at(s1 - 0.05, y);
        b.add(bar(p[0], p[1], p[2], q[0], q[1], q[2], 0.012), "lattice_h_" + n + "_" + std::to_string(h), "lattice_horizontal", true,
              (y1 - y0) / 8);
      }
    }
  };
  for (int i = 0; i + 1 < nx; ++i) {
    shoji(i * px, 0, (i + 1) * px, 0);
    shoji(i * px, pz, (i + 1) * px, pz);  // an inner partition behind the front rooms
    shoji(i * px, lz, (i + 1) * px, lz);
  }
  for (int j = 0; j + 1 < nz; ++j) {
    shoji(0, j * pz, 0, (j + 1) * pz);
    shoji(lx, j * pz, lx, (j + 1) * pz);
  }
  // Rafters on both slopes, ridge along x.
  const double ridge = top + 1.6, eave = 0.9;
  for (int k = 0; k < 50; ++k) {
    const double x = -0.3 + k * (lx + 0.6) / 49;
    b.add(bar(x, top + 0.45, -eave, x, ridge, lz / 2, 0.05), "rafter_front_" + std::to_string(k), "rafters", true, (lx + 0.6) / 49);
    b.add(bar(x, ridge, lz / 2, x, top + 0.45, lz + eave, 0.05), "rafter_back_" + std::to_string(k), "rafters", true, (lx + 0.6) / 49);
  }
  b.add(box(-0.4, ridge, lz / 2 - 0.15, lx + 0.4, ridge + 0.25, lz / 2 + 0.15), "ridge", "ridge");
  // The veranda along the front (z < 0): boards on short posts.
  for (int k = 0; k < 24; ++k) {
    const double x = -0.2 + k * (lx + 0.4) / 24;
    b.add(box(x, floor_y - 0.15, -1.1, x + (lx + 0.4) / 24 - 0.03, floor_y - 0.05, -0.35), "veranda_board_" + std::to_string(k), "veranda_boards",
          true, (lx + 0.4) / 24);
  }
  for (int i = 0; i < nx; ++i)
    b.add(bar(i * px, 0, -1.0, i * px, floor_y - 0.15, -1.0, 0.06), "veranda_post_" + std::to_string(i), "veranda_posts", true, px);
  return b.build(o);
}

}  // namespace

std::vector<std::string> gestalt_scene_names() { return {"facade", "temple", "spiral_stair", "city", "truss_bridge", "japanese_house"}; }

GestaltScene gestalt_scene(const std::string& name, const SceneOptions& o) {
  if (!(o.jitter >= 0 && o.jitter <= 0.5)) throw Error("scene jitter must be in [0, 0.5] of the pitch");
  if (!(o.drop >= 0 && o.drop <= 0.5)) throw Error("the dropped fraction must be in [0, 0.5]");
  if (name == "facade") return facade(o);
  if (name == "temple") return temple(o);
  if (name == "spiral_stair") return spiral_stair(o);
  if (name == "city") return city(o);
  if (name == "truss_bridge") return truss_bridge(o);
  if (name == "japanese_house") return japanese_house(o);
  throw Error("unknown Gestalt scene '" + name + "' (facade, temple, spiral_stair, city, truss_bridge, japanese_house)");
}

}  // namespace formwerk::gestalt
