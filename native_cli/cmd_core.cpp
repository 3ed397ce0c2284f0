// formwerk info, convert, tetra, sample: the core's commands.
#include <chrono>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "args.h"
#include "formwerk/core/core_options.h"
#include "formwerk/core/describe.h"
#include "formwerk/core/error.h"
#include "formwerk/core/normalize.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/tetrahedralize.h"
#include "formwerk/core/tree_generator.h"

namespace formwerk::cli {
namespace {

const OptionSchema& convert_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("convert");
    s.boolean("repair", false).describe("weld identical vertices, drop degenerate and duplicate triangles");
    s.boolean("segment", false).describe("one element per connected component");
    s.boolean("normalize", false).describe("scale and centre into the unit cube [0,1]^3");
    return s;
  }();
  return schema;
}

const OptionSchema& tetra_output_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("tetraOutput");
    s.text("output", "").cli_flag("-o").meta("OUT").no_default().describe("write the tets (.vtk) or their boundary surface (.glb .gltf .obj .stl)");
    return s;
  }();
  return schema;
}

const OptionSchema& sample_output_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("sampleOutput");
    s.text("output", "").cli_flag("-o").meta("OUT").no_default().describe("the model file");
    return s;
  }();
  return schema;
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
  write_text_atomically(path, out.str());
}

int cmd_info(const Invocation& a) {
  ReadReport source;
  Mesh m = read_model(a.positional[0], &source);
  std::cout << mesh_info_json(m, 2, &source) << std::endl;
  return 0;
}

int cmd_convert(const Invocation& a) {
  const OptionValues v = a.values(convert_schema());
  format_from_filename(a.positional[1]);  // fail on an unknown output type before reading
  Mesh m = read_model(a.positional[0]);
  if (v.boolean("repair")) repair(m);
  if (v.boolean("segment")) segment_connected_components(m);
  if (v.boolean("normalize")) normalize_to_unit_cube(m);
  write_mesh_file(m, a.positional[1]);
  return 0;
}

int cmd_tetra(const Invocation& a) {
  const TetrahedralizeOptions o = tetrahedralize_options(a.values(tetrahedralize_schema()));
  const std::string out = a.value("-o");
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
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(tet_stats_json(tets));
  j["input_triangles"] = m.triangle_count();
  j["seconds"] = seconds;
  std::cout << j.dump(2) << std::endl;
  return 0;
}

int cmd_sample(const Invocation& a) {
  const std::string& name = a.positional[0];
  const std::string out = a.required("-o");
  const OptionValues v = a.values(tree_schema());
  bool tuned = false;
  for (const OptionSpec& o : tree_schema().options()) tuned = tuned || v.given(o.key);
  if (!tuned) {
    write_mesh_file(make_sample(name), out);
    return 0;
  }
  if (name != "tree" && name != "conifer") throw Error("--seed, --leaves, --depth, --leaf-size and --height apply to the tree and conifer samples only");
  const TreeOptions base = tree_sample_options(name == "tree" ? TreeSpecies::broadleaf : TreeSpecies::conifer);
  write_mesh_file(generate_tree(tree_options(v, base)), out);
  return 0;
}

std::string sample_list() {
  std::string s;
  for (const std::string& n : sample_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

std::vector<Command> core_commands() {
  std::vector<Command> c;
  c.push_back({"info", "FILE", "JSON summary: vertices, triangles, elements (with their glTF node paths and materials), closed, manifold, bounds, the reader's warnings.",
               {}, 1, 1, {}, cmd_info});
  c.push_back({"convert", "IN OUT [options]", "Convert between formats (by extension).", {&convert_schema()}, 2, 2, {}, cmd_convert});
  c.push_back({"tetra", "IN [options]", "Tetrahedralise a closed mesh with TetGen; JSON stats to stdout.",
               {&tetrahedralize_schema(), &tetra_output_schema()},
               1, 1, {}, cmd_tetra});
  c.push_back({"sample", "NAME -o OUT [options]", "Write a built-in sample: " + sample_list() + ". The tree options apply to tree and conifer.",
               {&sample_output_schema(), &tree_schema()}, 1, 1, {}, cmd_sample});
  return c;
}

}  // namespace formwerk::cli
