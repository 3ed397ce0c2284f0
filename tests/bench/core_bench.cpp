// Google Benchmark suite for the core (native). Run all benchmarks with scripts/bench, which prints
// JSON; figures go into the README's performance table.
#include <benchmark/benchmark.h>

#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/io.h"
#include "formwerk/core/random.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/sphere_sampling.h"
#include "formwerk/core/tetrahedralize.h"

using namespace formwerk;

static void BM_ReadGlbTree(benchmark::State& state) {
  const std::vector<uint8_t> glb = write_mesh(make_sample("tree"), MeshFormat::glb);
  for (auto _ : state) benchmark::DoNotOptimize(read_mesh(glb, "tree.glb"));
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(glb.size()));
}
BENCHMARK(BM_ReadGlbTree)->Unit(benchmark::kMillisecond);

static void BM_ReadObjTorus(benchmark::State& state) {
  const std::vector<uint8_t> obj = write_mesh(make_torus(1, 0.3f, 512, 256), MeshFormat::obj);
  for (auto _ : state) benchmark::DoNotOptimize(read_mesh(obj, "torus.obj"));
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(obj.size()));
}
BENCHMARK(BM_ReadObjTorus)->Unit(benchmark::kMillisecond);

static void BM_ValidateTorus262k(benchmark::State& state) {
  Mesh t = make_torus(1, 0.3f, 512, 256);  // 262,144 triangles
  for (auto _ : state) benchmark::DoNotOptimize(validate(t));
}
BENCHMARK(BM_ValidateTorus262k)->Unit(benchmark::kMillisecond);

static void BM_RasterizeTree(benchmark::State& state) {
  Mesh tree = make_sample("tree");
  Camera c = Camera::orthographic_fit(bounds(tree), {0.3, 0.4, 0.8});
  RasterOptions o;
  o.width = o.height = int(state.range(0));
  o.shade_color = true;
  for (auto _ : state) benchmark::DoNotOptimize(rasterize(tree, c, o));
}
BENCHMARK(BM_RasterizeTree)->Arg(128)->Arg(512)->Unit(benchmark::kMillisecond);

// Texture baking's workload: 2x2 samples per pixel, colour, alpha-tested leaves, deep overdraw.
static void BM_RasterizeTreeSupersampled(benchmark::State& state) {
  Mesh tree = make_sample("tree");
  Camera c = Camera::orthographic_fit(bounds(tree), {0.3, 0.4, 0.8});
  RasterOptions o;
  o.width = o.height = int(state.range(0));
  o.samples_per_axis = 2;
  o.shade_color = true;
  for (auto _ : state) benchmark::DoNotOptimize(rasterize(tree, c, o));
}
BENCHMARK(BM_RasterizeTreeSupersampled)->Arg(512)->Unit(benchmark::kMillisecond);

static void BM_AabbInsideTorus(benchmark::State& state) {
  AabbTree tree(make_torus(1, 0.35f, 128, 64));
  Random rng(1);
  std::vector<std::array<double, 3>> q(10000);
  for (auto& p : q) p = {rng.uniform(-1.5, 1.5), rng.uniform(-0.5, 0.5), rng.uniform(-1.5, 1.5)};
  for (auto _ : state)
    for (const auto& p : q) benchmark::DoNotOptimize(tree.inside(p));
  state.SetItemsProcessed(int64_t(state.iterations()) * 10000);
}
BENCHMARK(BM_AabbInsideTorus)->Unit(benchmark::kMillisecond);

static void BM_PoissonDiskSphere(benchmark::State& state) {
  SphereSamplingOptions o;
  o.min_geodesic_distance = 0.1;
  for (auto _ : state) benchmark::DoNotOptimize(poisson_disk_sphere(o));
}
BENCHMARK(BM_PoissonDiskSphere)->Unit(benchmark::kMillisecond);

static void BM_TetrahedralizeCube(benchmark::State& state) {
  Mesh cube = make_box({0, 0, 0}, {1, 1, 1});
  TetrahedralizeOptions o;
  o.quality = 1.414;
  o.max_volume = 0.001;
  for (auto _ : state) benchmark::DoNotOptimize(tetrahedralize(cube, o));
}
BENCHMARK(BM_TetrahedralizeCube)->Unit(benchmark::kMillisecond);

static void BM_TetrahedralizeTorus(benchmark::State& state) {
  Mesh torus = make_torus(1, 0.35f, 64, 32);
  for (auto _ : state) benchmark::DoNotOptimize(tetrahedralize(torus));
}
BENCHMARK(BM_TetrahedralizeTorus)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
