#include "formwerk/gestalt/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formwerk/core/error.h"

namespace formwerk::gestalt {

std::vector<int32_t> min_cost_assignment(const std::vector<std::vector<double>>& cost) {
  const size_t rows = cost.size(), cols = rows ? cost[0].size() : 0;
  for (const auto& r : cost)
    if (r.size() != cols) throw Error("an assignment needs a rectangular cost matrix");
  if (rows == 0 || cols == 0) return std::vector<int32_t>(rows, -1);
  if (rows > cols) {
    // Assign the columns to rows instead, then invert.
    std::vector<std::vector<double>> t(cols, std::vector<double>(rows));
    for (size_t i = 0; i < rows; ++i)
      for (size_t j = 0; j < cols; ++j) t[j][i] = cost[i][j];
    const std::vector<int32_t> by_col = min_cost_assignment(t);
    std::vector<int32_t> out(rows, -1);
    for (size_t j = 0; j < cols; ++j)
      if (by_col[j] >= 0) out[size_t(by_col[j])] = int32_t(j);
    return out;
  }
  // Rows <= columns: every row gets a column. Potentials u (rows), v (columns); p[j] = row of
  // column j (1-based, 0 = free); shortest augmenting path from each new row.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(rows + 1, 0), v(cols + 1, 0);
  std::vector<size_t> p(cols + 1, 0), way(cols + 1, 0);
  for (size_t i = 1; i <= rows; ++i) {
    p[0] = i;
    size_t j0 = 0;
    std::vector<double> minv(cols + 1, inf);
    std::vector<uint8_t> used(cols + 1, 0);
    do {
      used[j0] = 1;
      const size_t i0 = p[j0];
      double delta = inf;
      size_t j1 = 0;
      for (size_t j = 1; j <= cols; ++j) {
        if (used[j]) continue;
        const double cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (size_t j = 0; j <= cols; ++j) {
        if (used[j]) u[p[j]] += delta, v[j] -= delta;
        else minv[j] -= delta;
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0);
  }
  std::vector<int32_t> out(rows, -1);
  for (size_t j = 1; j <= cols; ++j)
    if (p[j]) out[p[j] - 1] = int32_t(j - 1);
  return out;
}

GroupAccuracy group_accuracy(const std::vector<std::vector<uint32_t>>& truth, const std::vector<std::vector<uint32_t>>& pred,
                             const std::vector<double>& volume) {
  const size_t n = volume.size();
  for (double v : volume)
    if (!(v >= 0) || !std::isfinite(v)) throw Error("element volumes must be finite and >= 0");
  // Predicted group of each element (-1 = none).
  std::vector<int32_t> pred_of(n, -1);
  for (size_t g = 0; g < pred.size(); ++g)
    for (uint32_t e : pred[g]) {
      if (e >= n) throw Error("a group refers to an element out of range");
      pred_of[e] = int32_t(g);
    }
  auto volume_of = [&](const std::vector<uint32_t>& group) {
    double s = 0;
    for (uint32_t e : group) {
      if (e >= n) throw Error("a group refers to an element out of range");
      s += volume[e];
    }
    return s;
  };
  std::vector<double> tvol(truth.size()), pvol(pred.size());
  for (size_t a = 0; a < truth.size(); ++a) tvol[a] = volume_of(truth[a]);
  for (size_t b = 0; b < pred.size(); ++b) pvol[b] = volume_of(pred[b]);
  // F1 of every overlapping pair (Eq. 5.14).
  std::vector<std::vector<double>> f1(truth.size(), std::vector<double>(pred.size(), 0.0));
  for (size_t a = 0; a < truth.size(); ++a) {
    std::vector<double> shared(pred.size(), 0.0);
    for (uint32_t e : truth[a])
      if (pred_of[e] >= 0) shared[size_t(pred_of[e])] += volume[e];
    for (size_t b = 0; b < pred.size(); ++b) {
      if (!(shared[b] > 0)) continue;
      const double P = shared[b] / pvol[b], R = shared[b] / tvol[a];
      f1[a][b] = 2 * P * R / (P + R);
    }
  }
  std::vector<std::vector<double>> cost(truth.size(), std::vector<double>(pred.size()));
  for (size_t a = 0; a < truth.size(); ++a)
    for (size_t b = 0; b < pred.size(); ++b) cost[a][b] = 1 - f1[a][b];
  GroupAccuracy r;
  r.match = min_cost_assignment(cost);
  r.f1.assign(truth.size(), 0.0);
  double tw = 0, tm = 0, members = 0, mw = 0;
  std::vector<double> pred_f1(pred.size(), 0.0);
  for (size_t a = 0; a < truth.size(); ++a) {
    if (r.match[a] >= 0) r.f1[a] = f1[a][size_t(r.match[a])], pred_f1[size_t(r.match[a])] = r.f1[a];
    if (r.match[a] >= 0 && r.f1[a] == 0) r.match[a] = -1;  // an assignment without overlap is no match
    tw += tvol[a];
    tm += tvol[a] * r.f1[a];
    members += double(truth[a].size());
    mw += double(truth[a].size()) * r.f1[a];
  }
  r.truth_f1 = tw > 0 ? tm / tw : 0;
  r.truth_f1_members = members > 0 ? mw / members : 0;
  double pw = 0, pm = 0;
  for (size_t b = 0; b < pred.size(); ++b) pw += pvol[b], pm += pvol[b] * pred_f1[b];
  r.predicted_f1 = pw > 0 ? pm / pw : 0;
  return r;
}

}  // namespace formwerk::gestalt
