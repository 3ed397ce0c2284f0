// Built-in sample models, generated in code (no binary fixtures): they open the web app and serve
// as test inputs for every module.
#pragma once
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk {

// "tree": a broadleaf tree from generate_tree() (closed wood tubes, separate alpha-textured leaf
// quads); "conifer": likewise with needle sprays;
// "facade": a building block with a grid of window elements;
// "temple": a stylobate, a row of column elements and a roof;
// "torus": one closed torus;
// for stylization (thesis chapter 4), every element a closed solid: "vase" (a surface of
// revolution), "tower" (Empire-State-like setbacks and a spire), "house" (gable roof, windows,
// door, chimney), "toy" (a wooden animal on wheels, Fig. 4.1); "crown": a small broadleaf tree
// whose dense crown is stylized as lobes (Fig. 4.13);
// for growth (thesis chapter 6): "trunk" (a trunk with a branch fork, planar UVs), "critter" (an
// animal-like closed mesh to woodify), and two obstacles placed beside the trunk: "sign" (a sign
// plate on a post, Fig. 6.1) and "fence" (posts and rails, Fig. 6.14).
std::vector<std::string> sample_names();
// Throws formwerk::Error for an unknown name. Deterministic.
Mesh make_sample(const std::string& name);

// Closed primitives used by the samples and the tests.
Mesh make_box(const std::array<float, 3>& min, const std::array<float, 3>& max);
Mesh make_uv_sphere(float radius, int segments, int rings);
Mesh make_torus(float major_radius, float minor_radius, int major_segments, int minor_segments);
// Closed tube from a to b (capped cylinder, or cone frustum when radii differ).
Mesh make_tube(const std::array<float, 3>& a, const std::array<float, 3>& b, float radius_a,
               float radius_b, int segments);

}  // namespace formwerk
