// formwerk: the command-line front end of the Formwerk core, for batch work and regression tests.
// Exit codes: 0 success, 2 bad input or bad usage (one line on stderr), 1 unexpected internal error.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formwerk/core/describe.h"
#include "formwerk/core/error.h"
#include "formwerk/core/io.h"
#include "formwerk/core/normalize.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/tetrahedralize.h"
#include "formwerk/core/tree_generator.h"
#include "formwerk/growth/cracks.h"
#include "formwerk/gestalt/abstraction.h"
#include "formwerk/gestalt/evaluation.h"
#include "formwerk/gestalt/grouping.h"
#include "formwerk/gestalt/operators.h"
#include "formwerk/gestalt/scenes.h"
#include "formwerk/stylize/analysis.h"
#include "formwerk/stylize/evaluation.h"
#include "formwerk/stylize/patterns.h"
#include "formwerk/stylize/repetition.h"
#include "formwerk/stylize/segments.h"
#include "formwerk/stylize/stylizer.h"
#include "formwerk/gestalt/sketch.h"
#include "formwerk/lod/baselines.h"
#include "formwerk/lod/billboard_cloud.h"
#include "formwerk/lod/evaluation.h"
#include "formwerk/growth/growth.h"
#include "formwerk/core/zip.h"

#include <sys/stat.h>

using namespace formwerk;

namespace {

const char* kUsage = R"(formwerk - abstraction, simplification and growth of 3D shapes

Usage:
  formwerk info FILE                      JSON summary: vertices, triangles, elements, closed, manifold, bounds
  formwerk convert IN OUT [options]       convert between formats (by extension)
      --repair                            weld identical vertices, drop degenerate/duplicate triangles
      --segment                           one element per connected component
      --normalize                         scale and centre into the unit cube [0,1]^3
  formwerk tetra IN [options]             tetrahedralise a closed mesh with TetGen; JSON stats to stdout
      --quality Q                         radius-edge ratio bound (default 2.0; 0 = off; >= 1.0)
      --max-volume V                      largest tet volume in mesh units^3 (default: unbounded)
      -o OUT                              write the tets (.vtk) or their boundary surface (.glb .gltf .obj .stl)
  formwerk sample NAME -o OUT             write a built-in sample (tree, conifer, facade, temple, torus,
                                          vase, tower, house, toy)
      --seed N --leaves N --depth N       tree and conifer: generator seed, leaf quads (0..500000), branch
      --leaf-size F --height H            levels (1..5), leaf length / tree height, height in mesh units
  formwerk lod IN -o OUT_DIR [options]    adaptive billboard clouds (thesis chapter 3): OUT_DIR/lod1.glb ...
                                          lodN.glb (lod1 the finest), chain.glb (MSFT_lod) and report.json
      --levels E1,E2,...                  epsilon per level, unit-cube units (default 0.01,0.025,0.035)
      --epsilon E                         a single level with this epsilon
      --budget TRIANGLES                  a single level within this many triangles (a quad counts 2)
      --threshold Q                       quality threshold (default 0.7)
      --no-occlusion                      quality by coverage alone (no metaball occlusion weighting)
      --wood-error F                      the kept wood is simplified within F x epsilon (default 0.5; 0 = as is)
      --influence-radius R                metaball influence radius, unit-cube units (default 0.01; at least
                                          twice the median leaf size is used)
      --atlas-texels N                    billboard texture budget per level (default 1048576)
      --evaluate                          add F1 (40 views, 256^2, alpha mode), coverage error, close-up F1
                                          and popping F1 against the previous level to report.json
  formwerk lod-baseline IN -o OUT         the impostors the benchmark compares against, same texture baking:
      --method cross2|cross3-top|kmeans   2 crossed quads; 3 crossed quads + a top card; k-means billboard
                                          cloud after Behrendt et al. (one quad per cluster)
      --budget T --seed S                 kmeans: triangle budget (default 1600), seeding
  formwerk lod-eval FULL SIMPLIFIED...    precision/recall/F1 of each simplified model's pixels over view
                                          directions on the sphere (thesis Sec. 3.4), coverage error, close-up;
                                          several models share the reference renders (JSON: an array)
      --mode alpha|poly                   leaves alpha-tested (default) or every polygon opaque
      --resolution N                      pixels per side (default 512)
      --hemisphere                        views from the upper hemisphere only
      --views N                           evaluate the first N of the Poisson-disk directions (min. distance
                                          0.1 rad, about 800 on the sphere; default 100, 0 = all)
      --no-close-up                       skip the close-up perspective views
      --json                              full JSON report with per-view values
  formwerk gestalt IN [options]           Gestalt grouping (thesis chapter 5): elements (the file's, else
                                          connected components), proximity graph, proximity/similarity/
                                          regularity candidates, conjoined by alpha-expansion with label costs
      --groups-json G.json                write elements, candidates, groups and energy there (default: stdout)
      --neighbours K                      proximity graph neighbours per element (default 6)
      --restarts N                        threshold variations tried (default 3)
      --similarity T                      shape-distance threshold ts (default 0.06)
      --no-visibility                     no element visibility / group dominance weighting
      --truth T.json                      score the groups against {"groups": [{"name", "members"}]}:
                                          volume-weighted F1 (Eq. 5.14), groups matched one-to-one
  formwerk abstract IN --sketch S.json -o OUT   sketch-driven abstraction (thesis Sec. 5.5): strokes over a view
                                          (S.json: width, height, camera, strokes of [x, y, t] points) pick
                                          the group and the operator: closed/zig-zag = embrace, single
                                          strokes = summarize (one exemplar per stroke set), both = base shape
      --gallery N                         also write the next N-1 alternatives as OUT.alt2.glb ...
      --report R.json                     stroke sets, ranked target groups (precision/recall/F1), gallery
      --embrace box|hull|alpha            embracing shape (default hull)
  formwerk abstract IN --auto --target-elements N -o OUT
                                          automatic abstraction (levels of detail, Sec. 5.7.2): groups are
                                          embraced / summarised / put on a base plate, regrouping after each
                                          step, until at most N elements remain; occluded rows keep fewer
      --region IDS                        only these element ids (comma-separated; e.g. a lasso's)
      --keep F                            a visible row keeps F of its elements (0.5), a hidden one F/2
      --direction X,Y,Z                   (also for gestalt and --sketch) favour groups along this direction
      --view CAMERA.json                  (also for gestalt and --sketch) view-dependent: visibility from this
                                          camera (eye/target/up/fov or view/projection, optional aspect)
  formwerk abstract IN --group N -o OUT   abstract one of the groups `gestalt` finds (group ids as it reports):
      --operator box|hull|alpha|summarize|base
                                          embrace by a box along the group's axes, its convex hull or alpha
                                          shape (--alpha R: ball radius, default the one-piece optimum);
                                          summarise a regularity group by fewer, wider exemplars; or put a
                                          plate under it with the elements as bas-relief (--relief F, 0.3)
      --count K --min-feature F           summarize: exemplars kept (default half; per row of a grid),
                                          smallest gap between exemplars (mesh units)
      --transfer                          (also for --sketch) repeat the abstraction on every copy of the group
                                          (VF2 subgraph matching on the proximity graph, rigid fit check)
      --no-visibility                     group without visibility weighting
  formwerk gestalt-scene NAME -o OUT.glb  a built-in scene with ground truth: facade, temple, spiral_stair, city,
                                          truss_bridge, japanese_house (740 elements)
      --truth T.json                      write its ground-truth groups
      --jitter F --drop F --seed S        move repeated elements by up to F x pitch, drop a fraction of them
  formwerk stylize-analyze IN [--json]    stylization analysis (thesis chapter 4), JSON per segment (the file's
                                          elements, else connected components; open ones alpha-wrapped): RANSAC
                                          fits of box, ellipsoid and cone (errors, frames), PCA, proposed
                                          primitive counts per axis, three ranked fill-pattern suggestions
      --components                        one segment per connected component
      --lobes N                           a tree crown's leaves as N lobes, each wrapped into a segment
      --merge A,B,...                     (repeatable) these segments as one (a user's selection), before
                                          the --segment ids, which count the merged segments
      --sdf K                             automatic segmentation: each element split into parts of similar
                                          shape diameter (CGAL SDF, K levels, graph cut), holes filled
      --threshold T --seed S              RANSAC consensus distance (fraction of the diagonal, 0.01), seed
  formwerk stylize IN -o OUT.glb [--segment ID --pattern NAME [--param k=v]...]... [--auto]
                                          fill segments with patterns; other segments stay. Clipped to the
                                          volume: parallel_planes, crossed_planes, orthogonal_planes, tubes,
                                          rings, spheres; grown inside it: spirals, random_splines,
                                          space_colonization, voronoi. --param count=N (per family or axis,
                                          0 = proposed; splines: strands, spirals: turns, space colonization:
                                          attractors, voronoi: seeds), spacing=D (mesh units), thickness=F
                                          (of the diagonal, 0.03: slab thickness, tube radius, strand
                                          diameter), orientation=R (radians about the main axis), seed=S,
                                          band=E (growth seeds' depth band, of the largest side, 0.01),
                                          growth_step=F influence_radius=F kill_distance=F (space
                                          colonization, of the diagonal: 0.015, 0.2, 0.03).
                                          --auto: each other segment gets its first suggestion
      --stl OUT.stl                       also the assembly for 3D printing: all parts and unstyled segments
                                          as one watertight, manifold union, with a printability report
      --print-size MM                     the model's longest side when printed (default 100)
      --printer-resolution MM             the thinnest wall the printer makes (default 0.4)
      --evaluate                          per styled segment: the pattern's time, silhouette F1 against the
                                          segment (24 views, 256^2), the largest distance outside it
      --align "x,y,z;x,y,z;..."           (per --segment, repeatable) a stroke along a sharp edge of the
                                          model: the plane pattern's next family follows the repetition it
                                          marks (floors, window columns: its axis, origin and spacing)
  formwerk stylize-features IN [--stroke "x,y,z;x,y,z;..."]...
                                          semantic features (thesis Sec. 4.4.2): sharp edges (normals over
                                          80 degrees apart) chained into straight paths, and per stroke the
                                          regularly spaced copies of the sharp path it follows, as JSON
      --sharp-angle DEG --min-copies N    the sharp-edge angle (80), the copies a repetition needs (3)
  formwerk grow IN -o OUT.glb [options]   cambial growth on a deformable simplicial complex (thesis Sec. 6.3-6.4):
                                          the closed model grows along its normals around obstacles, fronts
                                          that meet keep a precise contact, UVs follow the surface
      --steps N                           growth steps (default 200)
      --speed SG                          displacement per step at s(t) = 1, in tenths of the model's diagonal
                                          (default 0.01; Table 6.1)
      --subdivision SL                    adaptive resolution: interface edges split above 6 SL and collapsed
                                          below 1.5 SL edge lengths (default 0.3)
      --edge-length L                     the edge length those are relative to (default: the input's mean)
      --c C                               Weibull species parameter of s(t) = c t^(c-1) exp(-t^c) (default 2)
      --age-start T --age-step T          the age t at step 0 and per step (default 0.2 and 0.005)
      --constant-speed                    s(t) = 1 instead of the allometric Weibull speed
      --eccentricity E                    reaction wood: speed x (1 + E n.y), E in [-1, 1] (E < 0 softwood
                                          compression wood, E > 0 hardwood tension wood)
      --reverse                           reversed growth (negated speed plus a curvature term) to infer the
                                          inner rings of an adult trunk
      --obstacle MESH                     (repeatable) a closed obstacle the front freezes against and wraps
      --with-obstacles                    also write the obstacles into OUT.glb (element "obstacle")
      --field FIELD.json                  painted growth: {"brushes": [{"center": [x,y,z], "radius": r,
                                          "magnitude": m, "direction": [x,y,z]}]} (Gaussian fall-off)
      --rings-every N --rings-out R.glb   a snapshot of the surface every N steps, nested, one element each
      --animation-every N --animation-out ANIM.zip
                                          an animation: the surface at step 0 and every N steps, one GLB
                                          per frame (step_00000.glb, ...) and animation.json, zipped
      --stats STATS.json                  per step: interface vertices and triangles, tets, minimum tet
                                          quality, inverted tets (always 0), volume, milliseconds, ...
      --check                             run the full invariant checker after every step
      --cracks                            bark cracking coupled to the growth (Sec. 6.5): OUT.glb and the frames
                                          are the displaced crack geometry; the crack options below apply
  formwerk crack IN -o OUT.glb [options]  bark cracks on a static mesh (Iben and O'Brien; thesis Sec. 6.5)
      --iterations N                      crack iterations (default 100)
  crack options (grow --cracks and crack):
      --crack-threshold T                 material toughness: separation stress to crack (default 0.2)
      --cpi N --rpi N                     crack edges and relaxation steps per iteration (default 10, 1)
      --tip-stress A                      share of the stress added at new crack tips, [0, 1] (default 0.4)
      --snap-angle R                      ESA, radians or e.g. 0.4pi, [0, pi] (default 0.4pi)
      --stress-pattern P                  vertical|horizontal|mixed|none initial stress (default none)
      --pattern-stress S                  its magnitude (default 1.5 x the threshold)
      --stress-strokes S.json             {"strokes": [{"points": [[x,y,z], ...], "radius": r, "stress": s}]}:
                                          stress across each stroke, so a crack runs along it
      --curvature-stress W                curvature tensor x W added (grow: per step; crack: once)
      --growth-stress G                   grow: stress per unit of normal growth x curvature (default 1)
      --stress-mapping normal|strain|tension  grow: how the motion becomes stress (default normal)
      --crack-iterations N                grow: crack iterations per growth step (default 1)
      --crack-width W --crack-depth D     widest opening (mesh units; default 1.2 edge lengths) and depth
                                          over width (default 0.6) of the displaced cracks
      --crack-seed S                      seed of the width and depth noise (default 1)
      --crack-lines L.json                write the cracks as polylines {"cracks": [[[x,y,z], ...], ...]}
  formwerk --help | --version

Every command that reads a model:
      --elements node|primitive|component what an element is (default node): glTF: one per node that carries
                                          a mesh (all its primitives) | one per primitive; OBJ: its objects,
                                          else its groups | one per object or group and material; any
                                          format: connected components. PLY, STL, OFF: always components.
Readers: .obj .ply .stl .off .gltf .glb (Draco, meshopt, quantized)   Writers: .glb .gltf .obj .stl
Exit codes: 0 success, 2 bad input or usage (message on stderr), 1 internal error.
Environment: FORMWERK_THREADS=N runs the parallel parts on N threads (default: all hardware threads).
)";

// How every command reads its models (--elements, taken out of argv before a command parses it).
ReadOptions g_read_options;

// Reads a model as --elements says; what the reader warns about goes to stderr.
Mesh read_model(const std::string& path, ReadReport* report = nullptr) {
  ReadReport local;
  Mesh m = read_mesh_file(path, g_read_options, &local);
  for (const std::string& w : local.warnings) std::cerr << "formwerk: warning: " << path << ": " << w << std::endl;
  if (report) *report = std::move(local);
  return m;
}

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;  // "--flag" -> value ("" for switches)
};

Args parse(int argc, char** argv, int first, const std::vector<std::string>& with_value,
           const std::vector<std::string>& switches) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s.size() > 1 && s[0] == '-') {
      bool takes = std::find(with_value.begin(), with_value.end(), s) != with_value.end();
      bool flag = std::find(switches.begin(), switches.end(), s) != switches.end();
      if (!takes && !flag) throw Error("unknown option '" + s + "' (see formwerk --help)");
      if (takes) {
        if (i + 1 >= argc) throw Error("option " + s + " needs a value");
        a.options[s] = argv[++i];
      } else {
        a.options[s] = "";
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

double number_option(const Args& a, const std::string& name, double fallback) {
  auto it = a.options.find(name);
  if (it == a.options.end()) return fallback;
  char* end = nullptr;
  double v = std::strtod(it->second.c_str(), &end);
  if (it->second.empty() || *end != '\0' || !std::isfinite(v))
    throw Error("option " + name + " needs a number, got '" + it->second + "'");
  return v;
}

void progress(const std::string& stage) {
  if (isatty(STDERR_FILENO)) std::fprintf(stderr, "formwerk: %s\n", stage.c_str());
}

void write_vtk(const TetMesh& m, const std::string& path) {
  std::ostringstream out;
  out.precision(17);
  out << "# vtk DataFile Version 3.0\nFormwerk tetrahedra\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  out << "POINTS " << m.point_count() << " double\n";
  for (size_t i = 0; i < m.point_count(); ++i)
    out << m.points[3 * i] << ' ' << m.points[3 * i + 1] << ' ' << m.points[3 * i + 2] << '\n';
  out << "CELLS " << m.tet_count() << ' ' << 5 * m.tet_count() << '\n';
  for (size_t t = 0; t < m.tet_count(); ++t)
    out << "4 " << m.tets[4 * t] << ' ' << m.tets[4 * t + 1] << ' ' << m.tets[4 * t + 2] << ' ' << m.tets[4 * t + 3] << '\n';
  out << "CELL_TYPES " << m.tet_count() << '\n';
  for (size_t t = 0; t < m.tet_count(); ++t) out << "10\n";
  std::string s = out.str();
  write_file_atomically(path, std::vector<uint8_t>(s.begin(), s.end()));
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int cmd_info(int argc, char** argv) {
  Args a = parse(argc, argv, 2, {}, {});
  if (a.positional.size() != 1) throw Error("usage: formwerk info FILE");
  ReadReport source;
  Mesh m = read_model(a.positional[0], &source);
  std::cout << mesh_info_json(m, 2, &source) << std::endl;
  return 0;
}

int cmd_convert(int argc, char** argv) {
  Args a = parse(argc, argv, 2, {}, {"--repair", "--segment", "--normalize"});
  if (a.positional.size() != 2) throw Error("usage: formwerk convert IN OUT [--repair] [--segment] [--normalize]");
  format_from_filename(a.positional[1]);  // fail on an unknown output type before reading
  Mesh m = read_model(a.positional[0]);
  if (a.options.count("--repair")) repair(m);
  if (a.options.count("--segment")) segment_connected_components(m);
  if (a.options.count("--normalize")) normalize_to_unit_cube(m);
  write_mesh_file(m, a.positional[1]);
  return 0;
}

int cmd_tetra(int argc, char** argv) {
  Args a = parse(argc, argv, 2, {"--quality", "--max-volume", "-o"}, {});
  if (a.positional.size() != 1) throw Error("usage: formwerk tetra IN [--quality Q] [--max-volume V] [-o OUT]");
  TetrahedralizeOptions o;
  o.quality = number_option(a, "--quality", o.quality);
  o.max_volume = number_option(a, "--max-volume", o.max_volume);
  std::string out = a.options.count("-o") ? a.options["-o"] : "";
  if (!out.empty() && !ends_with(out, ".vtk")) format_from_filename(out);
  progress("reading " + a.positional[0]);
  Mesh m = read_model(a.positional[0]);
  progress("tetrahedralising");
  auto t0 = std::chrono::steady_clock::now();
  TetMesh tets = tetrahedralize(m, o);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!out.empty()) {
    progress("writing " + out);
    if (ends_with(out, ".vtk")) write_vtk(tets, out);
    else write_mesh_file(boundary_mesh(tets), out);
  }
  std::string j = tet_stats_json(tets);
  // Append timing without re-parsing: the stats object ends with "}".
  j.pop_back();
  while (!j.empty() && (j.back() == '\n' || j.back() == ' ')) j.pop_back();
  std::ostringstream s;
  s << j << ",\n  \"input_triangles\": " << m.triangle_count() << ",\n  \"seconds\": " << seconds << "\n}";
  std::cout << s.str() << std::endl;
  return 0;
}

int cmd_sample(int argc, char** argv) {
  const std::vector<std::string> tree_options = {"--seed", "--leaves", "--depth", "--leaf-size", "--height"};
  std::vector<std::string> with_value = tree_options;
  with_value.push_back("-o");
  Args a = parse(argc, argv, 2, with_value, {});
  if (a.positional.size() != 1 || !a.options.count("-o")) throw Error("usage: formwerk sample NAME -o OUT");
  const std::string& name = a.positional[0];
  bool tuned = false;
  for (const std::string& t : tree_options) tuned = tuned || a.options.count(t);
  if (!tuned) {
    write_mesh_file(make_sample(name), a.options["-o"]);
    return 0;
  }
  if (name != "tree" && name != "conifer") throw Error("--seed, --leaves, --depth, --leaf-size and --height apply to the tree and conifer samples only");
  TreeOptions o = name == "tree" ? tree_sample_options(TreeSpecies::broadleaf) : tree_sample_options(TreeSpecies::conifer);
  auto whole = [&](const char* opt, double fallback, double lo, double hi) {
    const double v = number_option(a, opt, fallback);
    if (v != std::floor(v) || v < lo || v > hi)
      throw Error(std::string(opt) + " must be a whole number in [" + std::to_string(int64_t(lo)) + ", " + std::to_string(int64_t(hi)) + "]");
    return v;
  };
  o.seed = uint64_t(whole("--seed", double(o.seed), 0, 9007199254740991.0));
  o.leaf_count = int(whole("--leaves", o.leaf_count, 0, 500000));
  o.branching_depth = int(whole("--depth", o.branching_depth, 1, 5));
  o.leaf_size = float(number_option(a, "--leaf-size", o.leaf_size));
  o.height = float(number_option(a, "--height", o.height));
  write_mesh_file(generate_tree(o), a.options["-o"]);  // generate_tree checks the ranges of the rest
  return 0;
}

int cmd_lod(int argc, char** argv) {
  Args a = parse(argc, argv, 2, {"-o", "--levels", "--epsilon", "--budget", "--threshold", "--atlas-texels", "--wood-error", "--influence-radius"},
                 {"--no-occlusion", "--evaluate"});
  if (a.positional.size() != 1 || !a.options.count("-o"))
    throw Error("usage: formwerk lod IN -o OUT_DIR [--levels E1,E2,..] [--epsilon E] [--budget T] [--no-occlusion] [--atlas-texels N]");
  const std::string dir = a.options["-o"];
  lod::LodOptions base;
  base.occlusion = a.options.count("--no-occlusion") == 0;
  base.quality_threshold = number_option(a, "--threshold", base.quality_threshold);
  base.wood_error = number_option(a, "--wood-error", base.wood_error);
  base.influence_radius = number_option(a, "--influence-radius", base.influence_radius);
  const double texels = number_option(a, "--atlas-texels", double(base.atlas_texels));
  if (texels < 1024 || texels > double(size_t(1) << 26) || texels != std::floor(texels))
    throw Error("--atlas-texels must be a whole number between 1024 and 67108864");
  base.atlas_texels = size_t(texels);
  std::vector<lod::LodOptions> levels;
  if (a.options.count("--budget")) {
    const double b = number_option(a, "--budget", 0);
    if (b < 1 || b != std::floor(b) || b > 1e9) throw Error("--budget must be a whole number of triangles >= 1");
    lod::LodOptions o = base;
    o.triangle_budget = size_t(b);
    if (a.options.count("--epsilon")) o.epsilon = number_option(a, "--epsilon", o.epsilon);
    levels.push_back(o);
  } else if (a.options.count("--epsilon")) {
    lod::LodOptions o = base;
    o.epsilon = number_option(a, "--epsilon", o.epsilon);
    levels.push_back(o);
  } else {
    std::string list = a.options.count("--levels") ? a.options["--levels"] : "0.01,0.025,0.035";
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ',')) {
      char* end = nullptr;
      double e = std::strtod(item.c_str(), &end);
      if (item.empty() || *end != '\0' || !std::isfinite(e)) throw Error("--levels needs numbers separated by commas, got '" + list + "'");
      lod::LodOptions o = base;
      o.epsilon = e;
      levels.push_back(o);
    }
    if (levels.empty() || levels.size() > 8) throw Error("--levels needs 1 to 8 epsilon values");
  }
  progress("reading " + a.positional[0]);
  Mesh tree = read_model(a.positional[0]);
  struct stat st_dir;
  if (stat(dir.c_str(), &st_dir) != 0) {
    if (mkdir(dir.c_str(), 0755) != 0) throw Error("cannot create the output folder '" + dir + "'");
  } else if (!S_ISDIR(st_dir.st_mode)) {
    throw Error("'" + dir + "' exists and is not a folder");
  }
  std::string report = "{\n\"input\": {\"triangles\": " + std::to_string(tree.triangle_count()) + "},\n\"levels\": [";
  std::vector<Mesh> chain;
  std::vector<double> coverage;
  progress("analysing the tree");
  const auto analysis_start = std::chrono::steady_clock::now();
  lod::BillboardCloudBuilder builder(tree);
  const double analysis_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - analysis_start).count();
  for (size_t i = 0; i < levels.size(); ++i) {
    progress("level " + std::to_string(i + 1) + " of " + std::to_string(levels.size()));
    lod::LodResult r = builder.build(levels[i]);
    const std::string file = dir + "/lod" + std::to_string(i + 1) + ".glb";
    write_mesh_file(r.mesh, file);
    // Screen-coverage hints: the finest level while the tree covers more than 40% of the screen,
    // then each coarser level down to a third of the previous share.
    coverage.push_back(0.4 / std::pow(3.0, double(i)));
    std::string evaluation;
    if (a.options.count("--evaluate")) {
      // Against the full model (sphere views, alpha mode, coverage error, close-up) and against the
      // previous level (popping).
      progress("evaluating level " + std::to_string(i + 1));
      lod::SilhouetteOptions eo;
      eo.resolution = 256;
      eo.max_views = 40;
      const lod::SilhouetteReport full = lod::evaluate_silhouettes(tree, r.mesh, eo);
      const lod::SilhouetteReport close = lod::evaluate_close_up(tree, r.mesh, eo);
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    ", \"evaluation\": {\"views\": %zu, \"f1_mean\": %.4f, \"f1_worst\": %.4f, \"f1_q1\": %.4f, "
                    "\"f1_median\": %.4f, \"f1_q3\": %.4f, \"coverage_error\": %.4f, \"close_up_f1\": %.4f",
                    full.views.size(), full.f1.mean, full.f1.min, full.f1.q1, full.f1.median, full.f1.q3,
                    full.coverage_error.mean, close.f1.mean);
      evaluation = buf;
      if (!chain.empty()) {
        const lod::SilhouetteReport pop = lod::evaluate_silhouettes(chain.back(), r.mesh, eo);
        std::snprintf(buf, sizeof buf, ", \"popping_f1\": %.4f", pop.f1.mean);
        evaluation += buf;
      }
      evaluation += "}";
    }
    report += std::string(i ? "," : "") + "\n{\"file\": \"lod" + std::to_string(i + 1) + ".glb\", \"screen_coverage\": " +
              std::to_string(coverage.back()) + ", \"stats\": " + lod::lod_stats_json(r.stats, -1) + evaluation + "}";
    chain.push_back(std::move(r.mesh));
  }
  write_file_atomically(dir + "/chain.glb", write_glb_lod_chain(chain, coverage));
  report += "\n],\n\"analysis_seconds\": " + std::to_string(analysis_seconds) + ",\n\"chain\": \"chain.glb\"\n}\n";
  write_file_atomically(dir + "/report.json", std::vector<uint8_t>(report.begin(), report.end()));
  std::cout << report;
  return 0;
}

int cmd_lod_baseline(int argc, char** argv) {
  Args a = parse(argc, argv, 2, {"-o", "--method", "--budget", "--atlas-texels", "--seed"}, {});
  if (a.positional.size() != 1 || !a.options.count("-o") || !a.options.count("--method"))
    throw Error("usage: formwerk lod-baseline IN -o OUT --method cross2|cross3-top|kmeans [--budget T] [--atlas-texels N] [--seed S]");
  const std::string method = a.options["--method"];
  const std::string out = a.options["-o"];
  format_from_filename(out);
  const double texels = number_option(a, "--atlas-texels", double(1 << 20));
  if (texels < 1024 || texels > double(size_t(1) << 26) || texels != std::floor(texels))
    throw Error("--atlas-texels must be a whole number between 1024 and 67108864");
  if (method != "cross2" && method != "cross3-top" && method != "kmeans")
    throw Error("--method must be cross2, cross3-top or kmeans, not '" + method + "'");
  progress("reading " + a.positional[0]);
  Mesh tree = read_model(a.positional[0]);
  const auto t0 = std::chrono::steady_clock::now();
  Mesh result;
  if (method == "kmeans") {
    lod::KMeansCloudOptions o;
    const double b = number_option(a, "--budget", double(o.triangle_budget));
    if (b < 2 || b != std::floor(b) || b > 1e9) throw Error("--budget must be a whole number of triangles >= 2");
    const double seed = number_option(a, "--seed", 1);
    if (seed < 0 || seed != std::floor(seed)) throw Error("--seed must be a whole number >= 0");
    o.triangle_budget = size_t(b);
    o.seed = uint64_t(seed);
    o.atlas_texels = size_t(texels);
    progress("k-means billboard cloud");
    result = lod::kmeans_billboard_cloud(tree, o);
  } else {
    lod::CrossedQuadsOptions o;
    o.quads = method == "cross2" ? 2 : 3;
    o.top_card = method == "cross3-top";
    o.atlas_texels = size_t(texels);
    progress("crossed quads");
    result = lod::crossed_quads(tree, o);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_mesh_file(result, out);
  std::printf("{\"method\": \"%s\", \"triangles\": %zu, \"seconds\": %.3f}\n", method.c_str(), result.triangle_count(), seconds);
  return 0;
}

int cmd_lod_eval(int argc, char** argv) {
  Args a = parse(argc, argv, 2, {"--mode", "--resolution", "--views"}, {"--hemisphere", "--json", "--no-close-up"});
  if (a.positional.size() < 2)
    throw Error("usage: formwerk lod-eval FULL SIMPLIFIED [MORE...] [--mode alpha|poly] [--resolution N] [--views N] [--hemisphere] [--no-close-up] [--json]");
  lod::SilhouetteOptions o;
  if (a.options.count("--mode")) {
    const std::string m = a.options["--mode"];
    if (m == "alpha") o.mode = lod::ReferenceMode::alpha;
    else if (m == "poly") o.mode = lod::ReferenceMode::polygons;
    else throw Error("--mode must be alpha or poly, not '" + m + "'");
  }
  const double res = number_option(a, "--resolution", o.resolution);
  if (res != std::floor(res)) throw Error("--resolution must be a whole number of pixels");
  o.resolution = int(std::max(-1.0, std::min(res, 1e6)));
  o.upper_hemisphere = a.options.count("--hemisphere") > 0;
  const double views = number_option(a, "--views", 100);
  if (views < 0 || views != std::floor(views) || views > 1e6) throw Error("--views must be a whole number >= 0");
  o.max_views = size_t(views);
  const bool close_up = a.options.count("--no-close-up") == 0;
  progress("reading models");
  Mesh full = read_model(a.positional[0]);
  std::vector<Mesh> simplified;
  std::vector<const Mesh*> tests;
  for (size_t i = 1; i < a.positional.size(); ++i) simplified.push_back(read_model(a.positional[i]));
  for (const Mesh& m : simplified) tests.push_back(&m);
  progress("rendering views");
  const std::vector<lod::SilhouetteReport> sphere = lod::evaluate_silhouettes(full, tests, o);
  progress("close-up views");
  const std::vector<lod::SilhouetteReport> close =
      close_up ? lod::evaluate_close_up(full, tests, o) : std::vector<lod::SilhouetteReport>(tests.size());
  const char* mode = o.mode == lod::ReferenceMode::alpha ? "alpha" : "poly";
  if (a.options.count("--json")) {
    // One object per simplified model; a single model prints its object alone.
    std::string out;
    for (size_t i = 0; i < tests.size(); ++i) {
      std::ostringstream j;
      j << "{\n\"file\": \"" << a.positional[i + 1] << "\",\n\"mode\": \"" << mode << "\",\n\"hemisphere\": "
        << (o.upper_hemisphere ? "true" : "false") << ",\n\"resolution\": " << o.resolution
        << ",\n\"full_triangles\": " << full.triangle_count() << ",\n\"simplified_triangles\": "
        << tests[i]->triangle_count() << ",\n\"views\": " << lod::report_json(sphere[i], true, -1);
      if (close_up) j << ",\n\"close_up\": " << lod::report_json(close[i], true, -1);
      j << "\n}";
      out += (i ? ",\n" : "") + j.str();
    }
    std::cout << (tests.size() > 1 ? "[\n" + out + "\n]" : out) << std::endl;
  } else {
    for (size_t i = 0; i < tests.size(); ++i) {
      if (tests.size() > 1) std::printf("%s\n", a.positional[i + 1].c_str());
      std::printf("triangles: full %zu, simplified %zu\n", full.triangle_count(), tests[i]->triangle_count());
      std::printf("views: %zu (%s, %s)\n", sphere[i].views.size(), o.upper_hemisphere ? "upper hemisphere" : "sphere",
                  o.mode == lod::ReferenceMode::alpha ? "alpha-tested leaves" : "opaque polygons");
      std::printf("F1: mean %.4f, worst %.4f, quartiles %.4f / %.4f / %.4f\n", sphere[i].f1.mean, sphere[i].f1.min,
                  sphere[i].f1.q1, sphere[i].f1.median, sphere[i].f1.q3);
      std::printf("precision %.4f, recall %.4f, coverage error %.4f\n", sphere[i].precision.mean,
                  sphere[i].recall.mean, sphere[i].coverage_error.mean);
      if (close_up)
        std::printf("close-up (1.5 crown radii, %zu views): F1 mean %.4f, worst %.4f\n", close[i].views.size(),
                    close[i].f1.mean, close[i].f1.min);
    }
  }
  return 0;
}

// --direction X,Y,Z and --view CAMERA.json, shared by gestalt and abstract.
void grouping_view_options(Args& a, gestalt::GroupingOptions& o) {
  if (a.options.count("--direction")) {
    const std::string& t = a.options["--direction"];
    double v[3];
    char extra;
    if (std::sscanf(t.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &extra) != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) ||
        !std::isfinite(v[2]) || (v[0] == 0 && v[1] == 0 && v[2] == 0))
      throw Error("--direction needs three numbers X,Y,Z, not all zero");
    o.preferred_direction = {v[0], v[1], v[2]};
  }
  if (a.options.count("--view")) {
    const std::vector<uint8_t> bytes = read_file_bytes(a.options["--view"]);
    const std::string text(bytes.begin(), bytes.end());
    double aspect = 1;
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_object() && j.contains("aspect") && j["aspect"].is_number()) aspect = j["aspect"].get<double>();
    o.visibility.cameras = {gestalt::parse_camera(text, aspect)};
    o.use_visibility = true;
  }
}

int cmd_gestalt(int argc, char** argv) {
  Args a = parse(argc, argv, 2, {"--groups-json", "--neighbours", "--restarts", "--similarity", "--truth", "--direction", "--view"},
                 {"--no-visibility"});
  if (a.positional.size() != 1)
    throw Error("usage: formwerk gestalt IN [--groups-json G.json] [--neighbours K] [--restarts N] [--similarity T]");
  progress("reading " + a.positional[0]);
  const Mesh scene = read_model(a.positional[0]);
  gestalt::GroupingOptions o;
  const double k = number_option(a, "--neighbours", o.proximity.neighbours);
  if (k != std::floor(k) || !(std::fabs(k) < 1e6)) throw Error("--neighbours must be a whole number");
  o.proximity.neighbours = int(k);
  const double restarts = number_option(a, "--restarts", o.restarts);
  if (!(restarts >= 1 && restarts <= 20) || restarts != std::floor(restarts)) throw Error("--restarts must be a whole number between 1 and 20");
  o.restarts = int(restarts);
  o.candidates.similarity_threshold = number_option(a, "--similarity", o.candidates.similarity_threshold);
  o.use_visibility = !a.options.count("--no-visibility");
  grouping_view_options(a, o);
  // Ground truth (read before the work, so a bad file fails fast).
  std::vector<std::vector<uint32_t>> truth;
  if (a.options.count("--truth")) {
    const std::vector<uint8_t> bytes = read_file_bytes(a.options["--truth"]);
    nlohmann::json t;
    try {
      t = nlohmann::json::parse(bytes.begin(), bytes.end());
      for (const auto& g : t.at("groups")) truth.push_back(g.at("members").get<std::vector<uint32_t>>());
    } catch (const nlohmann::json::exception& e) {
      throw Error("bad ground-truth file " + a.options["--truth"] + ": " + e.what());
    }
  }
  progress("grouping");
  const gestalt::GroupingResult r = gestalt::group_elements(scene, o);
  std::string json = gestalt::grouping_json(r, 1);
  std::string accuracy;
  if (!truth.empty()) {
    for (const auto& g : truth)
      for (uint32_t e : g)
        if (e >= r.elements.size()) throw Error("the ground truth refers to element " + std::to_string(e) + " of " + std::to_string(r.elements.size()));
    std::vector<std::vector<uint32_t>> predicted;
    for (const auto& g : r.groups) predicted.push_back(g.members);
    std::vector<double> volume;
    for (const auto& e : r.elements) volume.push_back(e.volume);
    const gestalt::GroupAccuracy acc = gestalt::group_accuracy(truth, predicted, volume);
    char buf[256];
    std::snprintf(buf, sizeof buf, "{\"truth_f1\": %.4f, \"predicted_f1\": %.4f, \"truth_f1_members\": %.4f}", acc.truth_f1,
                  acc.predicted_f1, acc.truth_f1_members);
    accuracy = buf;
    json.insert(json.size() - 1, ",\n \"accuracy\": " + accuracy);
  }
  if (a.options.count("--groups-json")) {
    write_file_atomically(a.options["--groups-json"], std::vector<uint8_t>(json.begin(), json.end()));
    size_t grouped = 0;
    for (const auto& g : r.groups) grouped += g.candidate >= 0 ? g.members.size() : 0;
    std::printf("{\"elements\": %zu, \"candidates\": %zu, \"groups\": %zu, \"grouped_elements\": %zu, \"energy\": %.6g, \"seconds\": %.3f%s%s}\n",
                r.elements.size(), r.candidates.size(), r.groups.size(), grouped, r.energy, r.seconds,
                accuracy.empty() ? "" : ", \"accuracy\": ", accuracy.c_str());
  } else {
    std::cout << json << "\n";
  }
  return 0;
}

// OUT.glb -> OUT.alt2.glb (gallery alternatives).
std::string alternative_path(const std::string& out, size_t i) {
  const size_t dot = out.find_last_of('.');
  const size_t slash = out.find_last_of('/');
  const bool ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (ext ? out.substr(0, dot) : out) + ".alt" + std::to_string(i + 1) + (ext ? out.substr(dot) : "");
}

int cmd_abstract(int argc, char** argv) {
  Args a = parse(argc, argv, 2,
                 {"-o", "--group", "--operator", "--count", "--min-feature", "--sketch", "--gallery", "--embrace", "--relief",
                  "--report", "--alpha", "--target-elements", "--region", "--keep", "--direction", "--view"},
                 {"--no-visibility", "--auto", "--transfer"});
  const char* usage =
      "usage: formwerk abstract IN (--sketch S.json | --auto --target-elements N | --group N [--operator box|hull|alpha|summarize|base]) -o OUT";
  const int modes = int(a.options.count("--group") + a.options.count("--sketch") + a.options.count("--auto"));
  if (a.positional.size() != 1 || !a.options.count("-o") || modes != 1) throw Error(usage);
  const double count = number_option(a, "--count", 0);
  if (!(count >= 0 && count <= 1e6) || count != std::floor(count)) throw Error("--count must be a whole number >= 0");
  const double min_feature = number_option(a, "--min-feature", 0);
  const double relief = number_option(a, "--relief", 0.3);
  const double alpha = number_option(a, "--alpha", 0);
  const gestalt::EmbraceShape shape = gestalt::embrace_shape_from_name(a.options.count("--embrace") ? a.options["--embrace"] : "hull");
  gestalt::Sketch sketch;
  if (a.options.count("--sketch")) {
    const std::vector<uint8_t> bytes = read_file_bytes(a.options["--sketch"]);
    sketch = gestalt::parse_sketch(std::string(bytes.begin(), bytes.end()));
  }
  gestalt::GroupingOptions go;
  go.use_visibility = !a.options.count("--no-visibility");
  grouping_view_options(a, go);
  progress("reading " + a.positional[0]);
  const Mesh scene = read_model(a.positional[0]);
  if (a.options.count("--auto")) {
    gestalt::AutoAbstractionOptions ao;
    const double target = number_option(a, "--target-elements", 0);
    if (!(target >= 1 && target <= 1e9) || target != std::floor(target)) throw Error("--auto needs --target-elements N, a whole number >= 1");
    ao.target_elements = size_t(target);
    ao.keep = number_option(a, "--keep", ao.keep);
    ao.embrace_shape = shape;
    ao.min_feature = min_feature;
    ao.relief = relief;
    if (a.options.count("--region")) {
      std::stringstream list(a.options["--region"]);
      std::string item;
      while (std::getline(list, item, ',')) {
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || *end || !(v >= 0 && v < 4e9) || v != std::floor(v)) throw Error("--region needs element ids like 0,4,7");
        ao.region.push_back(uint32_t(v));
      }
    }
    const gestalt::AutoAbstractionResult r = gestalt::auto_abstract(scene, go, ao, [](int step, size_t elements) {
      progress("step " + std::to_string(step + 1) + ": " + std::to_string(elements) + " elements");
      return true;
    });
    write_mesh_file(r.mesh, a.options["-o"]);
    const std::string json = gestalt::auto_abstraction_json(r);
    if (a.options.count("--report")) write_file_atomically(a.options["--report"], std::vector<uint8_t>(json.begin(), json.end()));
    std::printf("{\"elements_before\": %zu, \"elements_after\": %zu, \"steps\": %zu, \"reached\": %s, \"seconds\": %.3f}\n",
                r.elements_before, r.elements_after, r.steps.size(), r.reached ? "true" : "false", r.seconds);
    return 0;
  }
  progress("grouping");
  const gestalt::GroupingResult r = gestalt::group_elements(scene, go);
  if (a.options.count("--sketch")) {
    gestalt::SketchOptions so;
    so.embrace_shape = shape;
    so.min_feature = min_feature;
    so.relief = relief;
    const double gallery = number_option(a, "--gallery", 1);
    if (!(gallery >= 1 && gallery <= 64) || gallery != std::floor(gallery)) throw Error("--gallery must be a whole number between 1 and 64");
    so.gallery = size_t(gallery);
    progress("reading the sketch");
    const gestalt::SketchReading reading = gestalt::read_sketch(scene, r, sketch, so);
    std::vector<gestalt::SketchAbstraction> alts = gestalt::abstract_by_sketch(scene, r, sketch, go, so, &reading);
    size_t copies = 0;
    if (a.options.count("--transfer")) {
      progress("transferring to similar structures");
      gestalt::TransferredAbstraction t = gestalt::transfer_sketch_abstraction(scene, r, sketch, alts[0], so);
      copies = t.matches.size();
      alts[0].mesh = std::move(t.mesh);
    }
    write_mesh_file(alts[0].mesh, a.options["-o"]);
    for (size_t i = 1; i < alts.size(); ++i) write_mesh_file(alts[i].mesh, alternative_path(a.options["-o"], i));
    const std::string json = gestalt::sketch_json(reading, alts, r);
    if (a.options.count("--report")) write_file_atomically(a.options["--report"], std::vector<uint8_t>(json.begin(), json.end()));
    std::printf("{\"operator\": \"%s\", \"candidate\": %u, \"type\": \"%s\", \"elements_before\": %zu, \"elements_after\": %zu, "
                "\"triangles\": %zu, \"alternatives\": %zu, \"copies\": %zu}\n",
                gestalt::sketch_operator_name(alts[0].op), alts[0].target.candidate,
                gestalt::group_type_name(r.candidates[alts[0].target.candidate].type), r.elements.size(),
                alts[0].mesh.element_names.size(), alts[0].mesh.triangle_count(), alts.size(), copies);
    return 0;
  }
  const std::string op = a.options.count("--operator") ? a.options["--operator"] : "box";
  if (op != "box" && op != "hull" && op != "alpha" && op != "summarize" && op != "base")
    throw Error("--operator must be box, hull, alpha, summarize or base");
  const double group = number_option(a, "--group", -1);
  if (!(group >= 0 && group < double(r.groups.size())) || group != std::floor(group))
    throw Error("--group must be one of the " + std::to_string(r.groups.size()) + " group ids (0.." + std::to_string(r.groups.size() - 1) + ")");
  const gestalt::Group& g = r.groups[size_t(group)];
  Mesh out;
  if (a.options.count("--transfer")) {
    if (g.candidate < 0) throw Error("group " + std::to_string(size_t(group)) + " is a single element; --transfer needs a group");
    gestalt::OperatorSettings st;
    st.op = op == "summarize" ? gestalt::AbstractionOperator::summarize
            : op == "base"    ? gestalt::AbstractionOperator::base_shape
                              : gestalt::AbstractionOperator::embrace;
    if (st.op == gestalt::AbstractionOperator::embrace) st.embrace_shape = gestalt::embrace_shape_from_name(op);
    st.summarize.count = size_t(count);
    st.summarize.min_feature = min_feature;
    st.base_shape.relief = relief;
    gestalt::Candidate k = r.candidates[size_t(g.candidate)];
    if (st.op == gestalt::AbstractionOperator::summarize && k.members != g.members)
      throw Error("group " + std::to_string(size_t(group)) + " is not a whole regularity group; summarize needs one");
    k.members = g.members;
    progress("transferring to similar structures");
    const gestalt::TransferredAbstraction t = gestalt::abstract_with_transfer(scene, r.elements, r.graph, k, st);
    write_mesh_file(t.mesh, a.options["-o"]);
    std::printf("{\"operator\": \"%s\", \"group\": %zu, \"elements_before\": %zu, \"elements_after\": %zu, \"triangles\": %zu, \"copies\": %zu}\n",
                op.c_str(), size_t(group), r.elements.size(), t.mesh.element_names.size(), t.mesh.triangle_count(), t.matches.size());
    return 0;
  }
  if (op == "summarize") {
    if (g.candidate < 0 || r.candidates[size_t(g.candidate)].type != gestalt::GroupType::regularity ||
        r.candidates[size_t(g.candidate)].members != g.members)
      throw Error("group " + std::to_string(size_t(group)) + " is not a whole regularity group; summarize needs one");
    gestalt::SummarizeOptions so;
    so.count = size_t(count);
    so.min_feature = min_feature;
    out = gestalt::summarize(scene, r.elements, r.candidates[size_t(g.candidate)], so);
  } else if (op == "base") {
    gestalt::BaseShapeOptions bo;
    bo.relief = relief;
    out = gestalt::substitute_base_shape(scene, r.elements, g.members, bo);
  } else {
    out = gestalt::embrace(scene, r.elements, g.members, gestalt::embrace_shape_from_name(op), "embraced", alpha);
  }
  write_mesh_file(out, a.options["-o"]);
  std::printf("{\"operator\": \"%s\", \"group\": %zu, \"elements_before\": %zu, \"elements_after\": %zu, \"triangles\": %zu}\n",
              op.c_str(), size_t(group), r.elements.size(), out.element_names.size(), out.triangle_count());
  return 0;
}

stylize::AnalysisOptions analysis_options(const Args& a) {
  stylize::AnalysisOptions o;
  o.threshold = number_option(a, "--threshold", o.threshold);
  const double seed = number_option(a, "--seed", 1);
  if (!(seed >= 0 && seed < 9e15) || seed != std::floor(seed)) throw Error("--seed must be a whole number >= 0");
  o.seed = uint64_t(seed);
  return o;
}

// --lobes N: a tree crown's leaves as N lobes (0 = off).
int lobes_option(const Args& a) {
  const double x = number_option(a, "--lobes", 0);
  if (x != std::floor(x) || x < 0 || x > 64) throw Error("--lobes must be a whole number in [0, 64]");
  return int(x);
}

// A stroke on the surface: "x,y,z;x,y,z;..." (mesh units, in drawing order).
std::vector<std::array<double, 3>> parse_stroke(const std::string& text) {
  std::vector<std::array<double, 3>> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(';', start), text.size());
    const std::string point = text.substr(start, end - start);
    std::array<double, 3> p{};
    const char* c = point.c_str();
    for (int k = 0; k < 3; ++k) {
      char* next = nullptr;
      p[size_t(k)] = std::strtod(c, &next);
      if (next == c || !std::isfinite(p[size_t(k)]) || (k < 2 && *next != ',') || (k == 2 && *next != '\0'))
        throw Error("a stroke is points 'x,y,z;x,y,z;...', got '" + point + "'");
      c = next + (k < 2);
    }
    out.push_back(p);
    start = end + 1;
  }
  if (out.size() < 2) throw Error("a stroke needs at least two points 'x,y,z;x,y,z'");
  return out;
}

// formwerk stylize-features IN [--stroke S]...: sharp edges and the repetitions strokes mark.
int cmd_stylize_features(int argc, char** argv) {
  std::string in;
  std::vector<std::string> strokes;
  stylize::RepetitionOptions ro;
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw Error("option " + s + " needs a value");
      return argv[++i];
    };
    auto number = [&]() {
      const std::string v = value();
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(x)) throw Error(s + " needs a number, got '" + v + "'");
      return x;
    };
    if (s == "--stroke") strokes.push_back(value());
    else if (s == "--sharp-angle") ro.sharp.angle = number();
    else if (s == "--min-copies") {
      const double x = number();
      if (x != std::floor(x) || x < 2 || x > 1000) throw Error("--min-copies must be a whole number in [2, 1000]");
      ro.min_copies = int(x);
    } else if (!s.empty() && s[0] == '-') throw Error("unknown option '" + s + "' (see formwerk --help)");
    else if (in.empty()) in = s;
    else throw Error("formwerk stylize-features takes one input file");
  }
  if (in.empty()) throw Error("usage: formwerk stylize-features IN [--stroke x,y,z;x,y,z;...]... [--sharp-angle DEG] [--min-copies N]");
  std::vector<std::vector<std::array<double, 3>>> parsed;
  for (const std::string& st : strokes) parsed.push_back(parse_stroke(st));
  const Mesh model = read_model(in);
  progress("sharp edges");
  const stylize::SharpEdges sharp = stylize::sharp_edges(model, ro.sharp);
  nlohmann::ordered_json j = {{"sharp_edges", sharp.edges.size()}, {"paths", sharp.paths.size()}};
  j["repetitions"] = nlohmann::ordered_json::array();
  for (const auto& st : parsed)
    j["repetitions"].push_back(nlohmann::ordered_json::parse(
        stylize::repetition_json(stylize::detect_repetition(model, sharp, st, ro), sharp)));
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

// --merge A,B,...: segments (ids as stylize-analyze lists them) merged into one, in order.
void apply_merges(stylize::Stylizer& st, const std::vector<std::string>& merges) {
  for (const std::string& list : merges) {
    std::vector<uint32_t> ids;
    std::stringstream in(list);
    std::string item;
    while (std::getline(in, item, ',')) {
      char* end = nullptr;
      const long id = std::strtol(item.c_str(), &end, 10);
      if (item.empty() || *end != '\0' || id < 0) throw Error("--merge needs segment ids 'A,B,...', got '" + list + "'");
      ids.push_back(uint32_t(id));
    }
    st.merge(ids);
  }
}

// --sdf K: each element split by CGAL's SDF segmentation into K levels (0 = off).
int sdf_option(const Args& a) {
  const double x = number_option(a, "--sdf", 0);
  if (x != std::floor(x) || x < 0 || x > 16) throw Error("--sdf must be a whole number in [0, 16]");
  return int(x);
}

int cmd_stylize_analyze(int argc, char** argv) {
  Args a = parse(argc, argv, 2, {"--threshold", "--seed", "--lobes", "--sdf", "--merge"}, {"--json", "--components"});
  if (a.positional.size() != 1)
    throw Error("usage: formwerk stylize-analyze IN [--json] [--components] [--lobes N] [--sdf K] [--merge A,B,...] [--threshold T] [--seed S]");
  const Mesh model = read_model(a.positional[0]);
  stylize::SegmentOptions so;
  so.connected_components = a.options.count("--components") > 0;
  so.crown_lobes = lobes_option(a);
  so.sdf_clusters = sdf_option(a);
  progress("segments");
  stylize::Stylizer st(model, so, analysis_options(a));
  if (a.options.count("--merge")) apply_merges(st, {a.options["--merge"]});
  std::vector<size_t> all;
  for (size_t i = 0; i < st.segments().size(); ++i) all.push_back(i);
  progress("analysing " + std::to_string(all.size()) + " segments");
  std::printf("%s\n", stylize::segments_json(st, all, 1).c_str());
  return 0;
}

// formwerk stylize IN -o OUT [--segment ID --pattern NAME [--param k=v]...]... [--auto]: groups of
// options per segment, so parsed by hand.
int cmd_stylize(int argc, char** argv) {
  struct Request {
    long segment = -1;
    std::string pattern;
    stylize::PatternOptions options;
    std::vector<std::string> align;  // strokes whose repetitions the plane families follow
  };
  std::vector<Request> requests;
  std::string in, out, stl;
  bool automatic = false, components = false, evaluate = false;
  std::vector<std::string> merges;
  stylize::PrintOptions print;
  Args common;
  auto need = [&](int& i, const std::string& flag) -> std::string {
    if (i + 1 >= argc) throw Error("option " + flag + " needs a value");
    return argv[++i];
  };
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    auto millimetres = [&](const std::string& flag) {
      const std::string v = need(i, flag);
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(x > 0) || !std::isfinite(x)) throw Error(flag + " needs a length in mm > 0, got '" + v + "'");
      return x;
    };
    if (s == "-o") out = need(i, s);
    else if (s == "--stl") stl = need(i, s);
    else if (s == "--print-size") print.print_size = millimetres(s);
    else if (s == "--printer-resolution") print.resolution = millimetres(s);
    else if (s == "--auto") automatic = true;
    else if (s == "--evaluate") evaluate = true;
    else if (s == "--components") components = true;
    else if (s == "--lobes" || s == "--sdf") common.options[s] = need(i, s);
    else if (s == "--merge") merges.push_back(need(i, s));
    else if (s == "--threshold" || s == "--seed") common.options[s] = need(i, s);
    else if (s == "--segment") {
      const std::string v = need(i, s);
      char* end = nullptr;
      const long id = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || id < 0) throw Error("--segment needs a segment id (stylize-analyze lists them), got '" + v + "'");
      requests.push_back({id, "", {}, {}});
    } else if (s == "--pattern") {
      if (requests.empty()) throw Error("--pattern belongs to a --segment ID before it");
      requests.back().pattern = need(i, s);
    } else if (s == "--align") {
      if (requests.empty()) throw Error("--align belongs to a --segment ID before it");
      requests.back().align.push_back(need(i, s));
    } else if (s == "--param") {
      if (requests.empty()) throw Error("--param belongs to a --segment ID before it");
      const std::string kv = need(i, s);
      const size_t eq = kv.find('=');
      if (eq == std::string::npos) throw Error("--param needs key=value, got '" + kv + "'");
      const std::string key = kv.substr(0, eq), val = kv.substr(eq + 1);
      char* end = nullptr;
      const double x = std::strtod(val.c_str(), &end);
      if (val.empty() || *end != '\0' || !std::isfinite(x)) throw Error("--param " + key + " needs a number, got '" + val + "'");
      stylize::PatternOptions& po = requests.back().options;
      if (key == "count") {
        if (x != std::floor(x) || x < 0 || x > 4096) throw Error("--param count must be a whole number in [0, 4096]");
        po.count = int(x);
      } else if (key == "spacing") po.spacing = x;
      else if (key == "thickness") po.thickness = x;
      else if (key == "orientation") po.orientation = x;
      else if (key == "band") po.band = x;
      else if (key == "growth_step") po.growth_step = x;
      else if (key == "influence_radius") po.influence_radius = x;
      else if (key == "kill_distance") po.kill_distance = x;
      else if (key == "seed") {
        if (x != std::floor(x) || x < 0 || x >= 9e15) throw Error("--param seed must be a whole number >= 0");
        po.seed = uint64_t(x);
      } else
        throw Error("unknown pattern parameter '" + key +
                    "' (count, spacing, thickness, orientation, seed, band, growth_step, influence_radius, kill_distance)");
    } else if (!s.empty() && s[0] == '-') throw Error("unknown option '" + s + "' (see formwerk --help)");
    else if (in.empty()) in = s;
    else throw Error("formwerk stylize takes one input file");
  }
  if (in.empty() || out.empty() || (requests.empty() && !automatic))
    throw Error("usage: formwerk stylize IN -o OUT.glb [--segment ID --pattern NAME [--param k=v]...]... [--auto]");
  for (const Request& r : requests) {
    if (r.pattern.empty()) throw Error("--segment " + std::to_string(r.segment) + " needs a --pattern NAME");
    const stylize::PatternKind kind = stylize::pattern_from_name(r.pattern);
    if (!r.align.empty() && kind != stylize::PatternKind::parallel_planes && kind != stylize::PatternKind::crossed_planes &&
        kind != stylize::PatternKind::orthogonal_planes)
      throw Error("--align lays plane patterns on a repetition: use parallel_planes, crossed_planes or orthogonal_planes, not " + r.pattern);
  }
  std::vector<std::vector<std::vector<std::array<double, 3>>>> align_strokes;
  for (const Request& r : requests) {
    align_strokes.emplace_back();
    for (const std::string& st : r.align) align_strokes.back().push_back(parse_stroke(st));
  }
  const Mesh model = read_model(in);
  // Plane families aligned to the repetitions the strokes mark (Sec. 4.4.2).
  std::unique_ptr<stylize::SharpEdges> sharp;
  for (size_t q = 0; q < requests.size(); ++q)
    for (const auto& st : align_strokes[q]) {
      if (!sharp) {
        progress("sharp edges");
        sharp = std::make_unique<stylize::SharpEdges>(stylize::sharp_edges(model));
      }
      const stylize::Repetition rep = stylize::detect_repetition(model, *sharp, st);
      requests[q].options.families.push_back({rep.axis, rep.origin, rep.spacing});
    }
  stylize::SegmentOptions so;
  so.connected_components = components;
  so.crown_lobes = lobes_option(common);
  so.sdf_clusters = sdf_option(common);
  progress("segments");
  stylize::Stylizer st(model, so, analysis_options(common));
  apply_merges(st, merges);
  std::vector<stylize::SegmentStyle> styles;
  std::vector<uint8_t> styled(st.segments().size(), 0);
  for (const Request& r : requests) {
    if (size_t(r.segment) >= st.segments().size())
      throw Error("there is no segment " + std::to_string(r.segment) + " (the model has " + std::to_string(st.segments().size()) + ")");
    styles.push_back({uint32_t(r.segment), stylize::pattern_from_name(r.pattern), r.options});
    styled[size_t(r.segment)] = 1;
  }
  if (automatic) {
    progress("analysing " + std::to_string(st.segments().size()) + " segments");
    for (const stylize::SegmentStyle& a : st.automatic_styles())
      if (!styled[a.segment]) styles.push_back(a);
  }
  progress("stylizing " + std::to_string(styles.size()) + " segments");
  const Mesh result = st.apply(styles);
  write_mesh_file(result, out);
  nlohmann::ordered_json report = nlohmann::ordered_json::array();
  for (const stylize::Segment& seg : st.segments()) {
    nlohmann::ordered_json e = {{"id", seg.id}, {"name", seg.name}, {"pattern", nullptr}};
    for (const stylize::SegmentStyle& x : styles)
      if (x.segment == seg.id) e["pattern"] = stylize::pattern_name(x.pattern);
    if (automatic) {
      e["suggestions"] = nlohmann::ordered_json::array();
      for (stylize::PatternKind k : st.analysis(seg.id).suggestions) e["suggestions"].push_back(stylize::pattern_name(k));
    }
    if (!e["pattern"].is_null()) {
      size_t parts = 0;
      const std::string prefix = seg.name + "_" + e["pattern"].get<std::string>() + "_";
      for (const std::string& n : result.element_names) parts += n.rfind(prefix, 0) == 0;
      e["parts"] = parts;
    }
    if (evaluate && !e["pattern"].is_null()) {
      // The pattern alone, timed, and its fidelity: silhouette F1 against the segment, and how far
      // any vertex lies outside it.
      for (const stylize::SegmentStyle& x : styles)
        if (x.segment == seg.id) {
          progress("evaluating " + seg.name);
          const auto t0 = std::chrono::steady_clock::now();
          const Mesh parts = stylize::apply_pattern(seg.solid, st.analysis(seg.id), x.pattern, x.options, seg.name);
          e["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const stylize::StylizationFidelity f = stylize::stylization_fidelity(seg.solid, parts);
          e["segment_triangles"] = seg.solid.triangle_count();
          e["silhouette_f1"] = f.silhouette_f1;
          e["silhouette_f1_min"] = f.silhouette_f1_min;
          e["outside"] = f.outside;
        }
    }
    report.push_back(e);
  }
  nlohmann::ordered_json j = {{"segments", report}, {"elements", result.element_names.size()}, {"triangles", result.triangle_count()}};
  if (!stl.empty()) {
    // The assembly for printing: every part and unstyled segment as one watertight solid.
    progress("assembling the printable union");
    const Mesh solid = st.printable(styles);
    write_mesh_file(solid, stl);
    j["print"] = nlohmann::ordered_json::parse(stylize::print_report_json(stylize::print_report(solid, print)));
  }
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

int cmd_gestalt_scene(int argc, char** argv) {
  Args a = parse(argc, argv, 2, {"-o", "--truth", "--jitter", "--drop", "--seed"}, {});
  if (a.positional.size() != 1 || !a.options.count("-o"))
    throw Error("usage: formwerk gestalt-scene NAME -o OUT.glb [--truth T.json] [--jitter F] [--drop F] [--seed S]");
  gestalt::SceneOptions so;
  so.jitter = number_option(a, "--jitter", 0);
  so.drop = number_option(a, "--drop", 0);
  const double seed = number_option(a, "--seed", 1);
  if (!(seed >= 0 && seed < 9e15) || seed != std::floor(seed)) throw Error("--seed must be a whole number >= 0");
  so.seed = uint64_t(seed);
  const gestalt::GestaltScene s = gestalt::gestalt_scene(a.positional[0], so);
  write_mesh_file(s.mesh, a.options["-o"]);
  if (a.options.count("--truth")) {
    nlohmann::ordered_json t;
    t["scene"] = a.positional[0];
    t["groups"] = nlohmann::ordered_json::array();
    for (size_t g = 0; g < s.truth.size(); ++g) t["groups"].push_back({{"name", s.truth_names[g]}, {"members", s.truth[g]}});
    const std::string text = t.dump(1);
    write_file_atomically(a.options["--truth"], std::vector<uint8_t>(text.begin(), text.end()));
  }
  std::printf("{\"scene\": \"%s\", \"elements\": %zu, \"truth_groups\": %zu, \"triangles\": %zu}\n", a.positional[0].c_str(),
              s.mesh.element_names.size(), s.truth.size(), s.mesh.triangle_count());
  return 0;
}

// ---- Bark cracks: the options grow --cracks and crack share --------------------------------------
const std::vector<std::string> kCrackValueOptions = {"--crack-threshold", "--cpi", "--rpi", "--tip-stress", "--snap-angle",
                                                     "--stress-pattern", "--pattern-stress", "--stress-strokes", "--curvature-stress",
                                                     "--growth-stress", "--stress-mapping", "--crack-iterations", "--crack-width",
                                                     "--crack-depth", "--crack-seed", "--crack-lines"};

struct CrackSetup {
  growth::CrackOptions options;
  growth::StressPatternOptions pattern;
  std::vector<growth::StressStroke> strokes;
  growth::CrackCoupling coupling;
  growth::CrackGeometryOptions geometry;
  double curvature = 0;
};

int whole_option(const Args& a, const std::string& name, int fallback, int lo, int hi) {
  const double v = number_option(a, name, fallback);
  if (!(v >= lo && v <= hi) || v != std::floor(v))
    throw Error(name + " must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return int(v);
}

CrackSetup crack_setup(const Args& a) {
  CrackSetup c;
  c.options.threshold = number_option(a, "--crack-threshold", c.options.threshold);
  if (!(c.options.threshold > 0)) throw Error("--crack-threshold must be a positive number");
  c.options.cracks_per_iteration = whole_option(a, "--cpi", c.options.cracks_per_iteration, 1, 100000);
  c.options.relaxation_steps = whole_option(a, "--rpi", c.options.relaxation_steps, 0, 100);
  c.options.tip_stress = number_option(a, "--tip-stress", c.options.tip_stress);
  if (a.options.count("--snap-angle")) {
    std::string v = a.options.at("--snap-angle");
    double factor = 1;
    if (v.size() > 2 && v.compare(v.size() - 2, 2, "pi") == 0) v.resize(v.size() - 2), factor = 3.14159265358979323846;
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x)) throw Error("--snap-angle needs radians or a multiple of pi (e.g. 0.4pi)");
    c.options.snap_angle = x * factor;
  }
  if (a.options.count("--stress-pattern")) c.pattern.pattern = growth::stress_pattern_from_name(a.options.at("--stress-pattern"));
  c.pattern.stress = number_option(a, "--pattern-stress", 0);
  if (c.pattern.stress < 0) throw Error("--pattern-stress must be >= 0");
  c.curvature = number_option(a, "--curvature-stress", 0);
  if (c.curvature < 0) throw Error("--curvature-stress must be >= 0");
  c.coupling.curvature = c.curvature;
  c.coupling.gain = number_option(a, "--growth-stress", c.coupling.gain);
  if (c.coupling.gain < 0) throw Error("--growth-stress must be >= 0");
  if (a.options.count("--stress-mapping")) c.coupling.mapping = growth::stress_mapping_from_name(a.options.at("--stress-mapping"));
  c.coupling.iterations = whole_option(a, "--crack-iterations", 1, 0, 100);
  c.geometry.width = number_option(a, "--crack-width", 0);
  if (c.geometry.width < 0) throw Error("--crack-width must be >= 0");
  c.geometry.depth = number_option(a, "--crack-depth", c.geometry.depth);
  c.geometry.seed = uint64_t(whole_option(a, "--crack-seed", 1, 0, 2000000000));
  if (a.options.count("--stress-strokes")) {
    const std::vector<uint8_t> bytes = read_file_bytes(a.options.at("--stress-strokes"));
    try {
      c.strokes = growth::stress_strokes_from_json(std::string(bytes.begin(), bytes.end()));
    } catch (const Error& e) {
      throw Error(std::string("--stress-strokes: ") + e.what());
    }
  }
  return c;
}

void write_crack_lines(const std::string& path, const std::vector<std::vector<growth::Vec3>>& lines) {
  nlohmann::json j;
  j["cracks"] = nlohmann::json::array();
  for (const auto& l : lines) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : l) pts.push_back({p[0], p[1], p[2]});
    j["cracks"].push_back(pts);
  }
  const std::string text = j.dump();
  write_file_atomically(path, std::vector<uint8_t>(text.begin(), text.end()));
}

nlohmann::ordered_json crack_json(const growth::CrackStats& s) {
  return nlohmann::ordered_json::parse(growth::crack_stats_json(s));
}

int cmd_crack(int argc, char** argv) {
  std::vector<std::string> values = kCrackValueOptions;
  values.insert(values.end(), {"-o", "--iterations", "--stats"});
  Args a = parse(argc, argv, 2, values, {});
  if (a.positional.size() != 1 || !a.options.count("-o"))
    throw Error("usage: formwerk crack IN -o OUT.glb [--iterations N] [--crack-threshold T] [--cpi N] [--rpi N] [--tip-stress A] "
                "[--snap-angle R] [--stress-pattern P] [--stress-strokes S.json] [--curvature-stress W] [--crack-lines L.json]");
  const CrackSetup c = crack_setup(a);
  const int iterations = whole_option(a, "--iterations", 100, 1, 100000);
  progress("reading " + a.positional[0]);
  Mesh mesh = read_model(a.positional[0]);
  RepairOptions ro;
  ro.keep_attribute_seams = false;  // the crack model needs one vertex per position
  const RepairReport rr = repair(mesh, ro);
  if (mesh.triangle_count() == 0) throw Error("the mesh has no triangles");
  if (!rr.after.manifold || !rr.after.oriented)
    throw Error("the mesh is not an oriented manifold (" + std::to_string(rr.after.non_manifold_edges) + " non-manifold edges, " +
                std::to_string(rr.after.non_manifold_vertices) + " non-manifold vertices); cracks need one");
  mesh.normals.clear();
  growth::CrackSimulator sim(mesh, c.options);
  sim.apply_pattern(c.pattern);
  sim.apply_strokes(c.strokes);
  sim.add_curvature_stress(c.curvature);
  const bool tty = isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::ordered_json per = nlohmann::ordered_json::array();
  for (int i = 0; i < iterations; ++i) {
    if (tty && (i % 10 == 0)) std::fprintf(stderr, "\rformwerk: cracking, iteration %d of %d", i, iterations);
    const growth::CrackStats st = sim.iterate();
    nlohmann::ordered_json e = crack_json(st);
    e["iteration"] = i + 1;
    per.push_back(e);
  }
  if (tty) std::fprintf(stderr, "\rformwerk: cracking, iteration %d of %d\n", iterations, iterations);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress("displacing the cracks");
  const Mesh surface = sim.surface();
  Mesh out = growth::crack_geometry(surface, sim.crack_edges(), c.geometry);
  out.element_names = {"bark"};
  out.element_ids.assign(out.triangle_count(), 0);
  write_mesh_file(out, a.options["-o"]);
  if (a.options.count("--crack-lines")) {
    std::vector<std::vector<growth::Vec3>> lines;
    for (const auto& l : growth::crack_polylines(sim.crack_edges())) {
      std::vector<growth::Vec3> pts;
      for (uint32_t v : l) pts.push_back({surface.positions[3 * v], surface.positions[3 * v + 1], surface.positions[3 * v + 2]});
      lines.push_back(std::move(pts));
    }
    write_crack_lines(a.options["--crack-lines"], lines);
  }
  if (a.options.count("--stats")) {
    const std::string text = nlohmann::ordered_json{{"iterations", per}}.dump();
    write_file_atomically(a.options["--stats"], std::vector<uint8_t>(text.begin(), text.end()));
  }
  nlohmann::ordered_json j = crack_json(sim.stats());
  j["iterations"] = iterations;
  j["vertices"] = out.vertex_count();
  j["triangles"] = out.triangle_count();
  j["seconds"] = seconds;
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

int cmd_grow(int argc, char** argv) {
  // --obstacle repeats: take them out before the common parser.
  std::vector<std::string> obstacle_paths;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--obstacle") == 0) {
      if (i + 1 >= argc) throw Error("option --obstacle needs a value");
      obstacle_paths.push_back(argv[++i]);
      continue;
    }
    rest.push_back(argv[i]);
  }
  std::vector<std::string> values = {"-o", "--steps", "--speed", "--subdivision", "--edge-length", "--c", "--age-start", "--age-step",
                                     "--eccentricity", "--field", "--rings-every", "--rings-out", "--stats", "--animation-every",
                                     "--animation-out"};
  values.insert(values.end(), kCrackValueOptions.begin(), kCrackValueOptions.end());
  Args a = parse(int(rest.size()), rest.data(), 2, values, {"--reverse", "--constant-speed", "--check", "--with-obstacles", "--cracks"});
  if (a.positional.size() != 1 || !a.options.count("-o"))
    throw Error("usage: formwerk grow IN -o OUT.glb [--steps N] [--speed SG] [--subdivision SL] [--c C] [--eccentricity E] "
                "[--reverse] [--obstacle MESH]... [--field FIELD.json] [--rings-every N --rings-out RINGS.glb] "
                "[--animation-every N --animation-out ANIM.zip] [--stats STATS.json] [--cracks [crack options]]");
  growth::GrowthOptions o;
  o.speed = number_option(a, "--speed", o.speed);
  o.subdivision = number_option(a, "--subdivision", o.subdivision);
  o.edge_length = number_option(a, "--edge-length", 0);
  o.c = number_option(a, "--c", o.c);
  o.age_start = number_option(a, "--age-start", o.age_start);
  o.age_step = number_option(a, "--age-step", o.age_step);
  o.eccentricity = number_option(a, "--eccentricity", 0);
  o.reverse = a.options.count("--reverse") > 0;
  o.allometric = a.options.count("--constant-speed") == 0;
  growth::GrowRun run;
  const double steps = number_option(a, "--steps", 200);
  if (!(steps >= 1 && steps <= 100000) || steps != std::floor(steps)) throw Error("--steps must be a whole number in [1, 100000]");
  run.steps = int(steps);
  const double every = number_option(a, "--rings-every", 0);
  if (!(every >= 0 && every <= 100000) || every != std::floor(every)) throw Error("--rings-every must be a whole number >= 0");
  run.rings_every = int(every);
  if (run.rings_every > 0 && !a.options.count("--rings-out")) throw Error("--rings-every needs --rings-out RINGS.glb");
  if (a.options.count("--rings-out") && run.rings_every == 0) throw Error("--rings-out needs --rings-every N");
  const double anim_every = number_option(a, "--animation-every", 0);
  if (!(anim_every >= 0 && anim_every <= 100000) || anim_every != std::floor(anim_every))
    throw Error("--animation-every must be a whole number >= 0");
  run.frames_every = int(anim_every);
  if (run.frames_every > 0 && !a.options.count("--animation-out")) throw Error("--animation-every needs --animation-out ANIM.zip");
  if (a.options.count("--animation-out") && run.frames_every == 0) throw Error("--animation-out needs --animation-every N");
  if (run.frames_every > 0 && run.steps / run.frames_every + 1 > 10000)
    throw Error("--animation-every: at most 10000 frames (take a larger N)");
  run.check_invariants = a.options.count("--check") > 0;
  run.cracks = a.options.count("--cracks") > 0;
  {
    const CrackSetup c = crack_setup(a);
    if (!run.cracks)
      for (const std::string& k : kCrackValueOptions)
        if (a.options.count(k)) throw Error(k + " needs --cracks");
    run.crack = c.options;
    run.pattern = c.pattern;
    run.strokes = c.strokes;
    run.coupling = c.coupling;
    run.crack_geometry = c.geometry;
  }
  if (a.options.count("--field")) {
    const std::vector<uint8_t> bytes = read_file_bytes(a.options["--field"]);
    nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("brushes") || !j["brushes"].is_array())
      throw Error("--field: expected a JSON object with a \"brushes\" array");
    for (const auto& b : j["brushes"]) {
      auto vec = [&](const char* key, bool required) {
        growth::Vec3 v{0, 0, 0};
        if (!b.contains(key)) {
          if (required) throw Error(std::string("--field: a brush needs \"") + key + "\"");
          return v;
        }
        const auto& x = b[key];
        if (!x.is_array() || x.size() != 3) throw Error(std::string("--field: \"") + key + "\" must be [x, y, z]");
        for (int k = 0; k < 3; ++k) {
          if (!x[size_t(k)].is_number()) throw Error(std::string("--field: \"") + key + "\" must hold numbers");
          v[size_t(k)] = x[size_t(k)].get<double>();
        }
        return v;
      };
      growth::GrowthBrush br;
      if (!b.is_object()) throw Error("--field: every brush must be an object");
      br.center = vec("center", true);
      br.direction = vec("direction", false);
      if (!b.contains("radius") || !b["radius"].is_number()) throw Error("--field: a brush needs a numeric \"radius\"");
      br.radius = b["radius"].get<double>();
      if (b.contains("magnitude")) {
        if (!b["magnitude"].is_number()) throw Error("--field: \"magnitude\" must be a number");
        br.magnitude = b["magnitude"].get<double>();
      }
      run.field.push_back(br);
    }
  }
  progress("reading " + a.positional[0]);
  const Mesh model = read_model(a.positional[0]);
  std::vector<Mesh> obstacles;
  for (const std::string& p : obstacle_paths) obstacles.push_back(read_model(p));
  const bool tty = isatty(STDERR_FILENO);
  run.progress = [&](int k, int n) {
    if (tty && (k % 10 == 0 || k == n)) std::fprintf(stderr, "\rformwerk: growing, step %d of %d", k, n);
    if (tty && k == n) std::fprintf(stderr, "\n");
    return true;
  };
  // Animation frames: encoded as they come (a GLB each), zipped at the end with a manifest.
  std::vector<ZipEntry> frames;
  nlohmann::ordered_json manifest;
  manifest["every"] = run.frames_every;
  manifest["frames"] = nlohmann::ordered_json::array();
  uint64_t frame_bytes = 0;
  run.on_frame = [&](int step, const Mesh& surface, const std::vector<float>& mag) {
    char name[32];
    std::snprintf(name, sizeof name, "step_%05d.glb", step);
    Mesh m = surface;
    m.element_names = {"wood"};
    m.element_ids.assign(m.triangle_count(), 0);
    frames.push_back({name, write_mesh(m, MeshFormat::glb)});
    frame_bytes += frames.back().data.size();
    if (frame_bytes > (uint64_t(3) << 30)) throw Error("--animation-every: the frames exceed 3 GiB (take a larger N)");
    nlohmann::ordered_json f;
    f["step"] = step;
    f["file"] = name;
    f["vertices"] = m.vertex_count();
    f["triangles"] = m.triangle_count();
    if (!mag.empty()) {
      double sum = 0, mx = 0;
      for (float x : mag) sum += x, mx = std::max(mx, double(x));
      f["texture_magnification_mean"] = mag.empty() ? 1.0 : sum / double(mag.size());
      f["texture_magnification_max"] = mx;
    }
    manifest["frames"].push_back(f);
  };
  progress("building the complex");
  const auto t0 = std::chrono::steady_clock::now();
  growth::GrowResult r = growth::grow(model, obstacles, o, run);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Mesh out = r.surface;
  out.element_names = {"wood"};
  out.element_ids.assign(out.triangle_count(), 0);
  if (a.options.count("--with-obstacles"))
    for (Mesh ob : obstacles) {
      ob.element_names = {"obstacle"};
      ob.element_ids.assign(ob.triangle_count(), 0);
      ob.uvs.clear();
      ob.normals.clear();
      append(out, ob);
    }
  write_mesh_file(out, a.options["-o"]);
  if (run.rings_every > 0) {
    Mesh rings;
    for (size_t k = 0; k < r.rings.size(); ++k) {
      Mesh ring = r.rings[k];
      ring.uvs.clear();
      ring.element_names = {"ring_" + std::to_string(k * size_t(run.rings_every))};
      ring.element_ids.assign(ring.triangle_count(), 0);
      append(rings, ring);
    }
    write_mesh_file(rings, a.options["--rings-out"]);
  }
  if (run.frames_every > 0) {
    const std::string text = manifest.dump(2);
    frames.insert(frames.begin(), ZipEntry{"animation.json", std::vector<uint8_t>(text.begin(), text.end())});
    write_file_atomically(a.options["--animation-out"], write_zip(frames));
  }
  if (run.cracks && a.options.count("--crack-lines")) write_crack_lines(a.options["--crack-lines"], r.crack_lines);
  if (a.options.count("--stats")) {
    const std::string text = growth::stats_json(r.steps);
    write_file_atomically(a.options["--stats"], std::vector<uint8_t>(text.begin(), text.end()));
  }
  std::vector<double> ms;
  double min_q = 1;
  size_t inverted = 0;
  for (const auto& st : r.steps) {
    ms.push_back(st.ms);
    min_q = std::min(min_q, st.min_tet_quality);
    inverted += st.inverted_tets;
  }
  std::sort(ms.begin(), ms.end());
  nlohmann::ordered_json j;
  j["steps"] = r.steps.size();
  j["interface_vertices"] = r.steps.back().interface_vertices;
  j["interface_triangles"] = r.steps.back().interface_triangles;
  j["tets"] = r.steps.back().tets;
  j["volume"] = r.steps.back().volume;
  j["frozen_vertices"] = r.steps.back().frozen_vertices;
  j["min_tet_quality"] = min_q;
  j["inverted_tets"] = inverted;
  j["ms_per_step_median"] = ms[ms.size() / 2];
  j["ms_per_step_max"] = ms.back();
  if (!r.magnification.empty()) {
    double sum = 0;
    for (float x : r.magnification) sum += x;
    j["texture_magnification_mean"] = sum / double(r.magnification.size());
    j["texture_magnification_max"] = double(*std::max_element(r.magnification.begin(), r.magnification.end()));
  }
  if (run.frames_every > 0) j["animation_frames"] = frames.size() - 1;
  if (run.cracks) {
    const growth::StepStats& last = r.steps.back();
    j["cracks"] = crack_json(last.crack);
    std::vector<double> cms;
    size_t lost = 0;
    double carried = 1;
    for (const auto& st : r.steps) {
      cms.push_back(st.crack_ms);
      lost += st.transfer.edges_lost;
      if (st.transfer.length_before > 0) carried = std::min(carried, st.transfer.length_carried / st.transfer.length_before);
    }
    std::sort(cms.begin(), cms.end());
    j["cracks"]["crack_ms_per_step_median"] = cms[cms.size() / 2];
    j["cracks"]["edges_lost_unexplained"] = lost;
    j["cracks"]["length_carried_min"] = carried;
    j["vertices"] = out.vertex_count();
    j["triangles"] = out.triangle_count();
  }
  j["seconds"] = seconds;
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string cmd = argv[1];
  try {
    // --elements applies to every command: take it out before the command sees its arguments.
    for (int i = 2; i < argc; ++i) {
      if (std::strcmp(argv[i], "--elements") != 0) continue;
      if (i + 1 >= argc) throw Error("option --elements needs a value (node, primitive or component)");
      g_read_options.elements = element_mode_from_name(argv[i + 1]);
      for (int k = i; k + 2 < argc; ++k) argv[k] = argv[k + 2];
      argc -= 2;
      --i;
    }
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage;
      return 0;
    }
    if (cmd == "--version") {
      std::cout << "formwerk 0.1.0\n";
      return 0;
    }
    default_threads();  // a bad FORMWERK_THREADS is reported before any work
    if (cmd == "info") return cmd_info(argc, argv);
    if (cmd == "convert") return cmd_convert(argc, argv);
    if (cmd == "tetra") return cmd_tetra(argc, argv);
    if (cmd == "sample") return cmd_sample(argc, argv);
    if (cmd == "lod-baseline") return cmd_lod_baseline(argc, argv);
    if (cmd == "lod") return cmd_lod(argc, argv);
    if (cmd == "lod-eval") return cmd_lod_eval(argc, argv);
    if (cmd == "gestalt") return cmd_gestalt(argc, argv);
    if (cmd == "gestalt-scene") return cmd_gestalt_scene(argc, argv);
    if (cmd == "abstract") return cmd_abstract(argc, argv);
    if (cmd == "stylize-analyze") return cmd_stylize_analyze(argc, argv);
    if (cmd == "stylize") return cmd_stylize(argc, argv);
    if (cmd == "stylize-features") return cmd_stylize_features(argc, argv);
    if (cmd == "grow") return cmd_grow(argc, argv);
    if (cmd == "crack") return cmd_crack(argc, argv);
    throw Error("unknown command '" + cmd + "' (see formwerk --help)");
  } catch (const Error& e) {
    std::cerr << "formwerk: " << e.what() << std::endl;
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "formwerk: out of memory (input too large?)" << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "formwerk: internal error: " << e.what() << std::endl;
    return 1;
  }
}
