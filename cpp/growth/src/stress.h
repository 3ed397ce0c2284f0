// Small symmetric-tensor helpers for the crack model (Sym3: xx, yy, zz, xy, xz, yz in world space).
#pragma once
#include <algorithm>
#include <cmath>

#include "formwerk/growth/cracks.h"
#include "geometry.h"

namespace formwerk::growth {

inline Vec3 mul(const Sym3& S, const Vec3& x) {
  return {S[0] * x[0] + S[3] * x[1] + S[4] * x[2], S[3] * x[0] + S[1] * x[1] + S[5] * x[2],
          S[4] * x[0] + S[5] * x[1] + S[2] * x[2]};
}

// S += s a a^T.
inline void add_outer(Sym3& S, const Vec3& a, double s) {
  S[0] += s * a[0] * a[0];
  S[1] += s * a[1] * a[1];
  S[2] += s * a[2] * a[2];
  S[3] += s * a[0] * a[1];
  S[4] += s * a[0] * a[2];
  S[5] += s * a[1] * a[2];
}

// S += sign m(f), m(f) = f f^T / |f| (m(0) = 0): the separation tensor's building block.
inline void add_m(Sym3& S, const Vec3& f, double sign) {
  const double l = norm(f);
  if (l > 0) add_outer(S, f, sign / l);
}

// S += (u g^T + g u^T) / 2.
inline void add_sym_outer(Sym3& S, const Vec3& u, const Vec3& g) {
  S[0] += u[0] * g[0];
  S[1] += u[1] * g[1];
  S[2] += u[2] * g[2];
  S[3] += 0.5 * (u[0] * g[1] + u[1] * g[0]);
  S[4] += 0.5 * (u[0] * g[2] + u[2] * g[0]);
  S[5] += 0.5 * (u[1] * g[2] + u[2] * g[1]);
}

// P S P with P = I - n n^T (n unit): the tangential part of S.
inline Sym3 project_sym(const Sym3& S, const Vec3& n) {
  const Vec3 Sn = mul(S, n);
  const double nSn = dot(n, Sn);
  Sym3 r = S;
  const double* a = n.data();
  const double* b = Sn.data();
  // r -= n Sn^T + Sn n^T - nSn n n^T
  r[0] += -2 * a[0] * b[0] + nSn * a[0] * a[0];
  r[1] += -2 * a[1] * b[1] + nSn * a[1] * a[1];
  r[2] += -2 * a[2] * b[2] + nSn * a[2] * a[2];
  r[3] += -(a[0] * b[1] + b[0] * a[1]) + nSn * a[0] * a[1];
  r[4] += -(a[0] * b[2] + b[0] * a[2]) + nSn * a[0] * a[2];
  r[5] += -(a[1] * b[2] + b[1] * a[2]) + nSn * a[1] * a[2];
  return r;
}

inline double frobenius(const Sym3& S) {
  return std::sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2] + 2 * (S[3] * S[3] + S[4] * S[4] + S[5] * S[5]));
}

// An orthonormal tangent frame (u, v) for the unit normal n.
inline void tangent_frame(const Vec3& n, Vec3& u, Vec3& v) {
  const Vec3 h = std::fabs(n[0]) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  u = cross(h, n);
  const double l = norm(u);
  u = l > 0 ? scale(u, 1 / l) : Vec3{1, 0, 0};
  v = cross(n, u);
}

// The tangential tensor's principal values and directions: l1 >= l2, e1 and e2 unit, in the plane of n.
inline void principal(const Sym3& S, const Vec3& n, double& l1, double& l2, Vec3& e1, Vec3& e2) {
  Vec3 u, v;
  tangent_frame(n, u, v);
  const Vec3 Su = mul(S, u), Sv = mul(S, v);
  const double a = dot(u, Su), b = dot(u, Sv), c = dot(v, Sv);
  const double m = 0.5 * (a + c), r = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  l1 = m + r;
  l2 = m - r;
  // The eigenvector of l1: (b, l1 - a) or (l1 - c, b), whichever is longer (no trigonometry).
  double x = b, y = l1 - a;
  const double x2 = l1 - c, y2 = b;
  if (x2 * x2 + y2 * y2 > x * x + y * y) x = x2, y = y2;
  const double len = std::sqrt(x * x + y * y);
  if (len > 1e-300) {
    x /= len;
    y /= len;
  } else {
    x = 1;
    y = 0;
  }
  e1 = add(scale(u, x), scale(v, y));
  e2 = add(scale(u, -y), scale(v, x));
}

// Tensile (positive eigenvalues) and compressive parts of the tangential tensor. With eigenvalues
// l1 >= l2 of T = P S P (P = I - n n^T): e1 e1^T = (T - l2 P) / (l1 - l2), so no eigenvectors are needed.
inline void split_tensile(const Sym3& S, const Vec3& n, Sym3& plus, Sym3& minus) {
  const Sym3 T = project_sym(S, n);
  const double tr = T[0] + T[1] + T[2];
  const double fro2 = T[0] * T[0] + T[1] * T[1] + T[2] * T[2] + 2 * (T[3] * T[3] + T[4] * T[4] + T[5] * T[5]);
  const double r = 0.5 * std::sqrt(std::max(0.0, 2 * fro2 - tr * tr));
  const double l1 = 0.5 * tr + r, l2 = 0.5 * tr - r;
  const Sym3 zero{0, 0, 0, 0, 0, 0};
  if (l2 >= 0) {
    plus = T;
    minus = zero;
  } else if (l1 <= 0) {
    plus = zero;
    minus = T;
  } else {
    const double k = l1 / (l1 - l2);
    const Sym3 P{1 - n[0] * n[0], 1 - n[1] * n[1], 1 - n[2] * n[2], -n[0] * n[1], -n[0] * n[2], -n[1] * n[2]};
    for (int i = 0; i < 6; ++i) {
      plus[size_t(i)] = k * (T[size_t(i)] - l2 * P[size_t(i)]);
      minus[size_t(i)] = T[size_t(i)] - plus[size_t(i)];
    }
  }
}

// From Cohen-Steiner and Morvan's tensor (its eigenvectors are the principal directions swapped) to
// the curvature tensor: kappa (or |kappa|) along each principal direction (positive where convex).
inline Sym3 curvature_from_csm(const Sym3& T, const Vec3& n, bool absolute) {
  if (!absolute) {
    // l1 e2 e2^T + l2 e1 e1^T = (l1 + l2) P - P T P, with P = I - n n^T.
    const Sym3 Tt = project_sym(T, n);
    const double tr = Tt[0] + Tt[1] + Tt[2];
    return {tr * (1 - n[0] * n[0]) - Tt[0], tr * (1 - n[1] * n[1]) - Tt[1], tr * (1 - n[2] * n[2]) - Tt[2],
            -tr * n[0] * n[1] - Tt[3],      -tr * n[0] * n[2] - Tt[4],      -tr * n[1] * n[2] - Tt[5]};
  }
  double l1, l2;
  Vec3 e1, e2;
  principal(T, n, l1, l2, e1, e2);
  Sym3 K{0, 0, 0, 0, 0, 0};
  add_outer(K, e2, absolute ? std::fabs(l1) : l1);  // swapped directions
  add_outer(K, e1, absolute ? std::fabs(l2) : l2);
  return K;
}

// Maps a tangential strain through the coupling (linear, or only its stretching part).
inline Sym3 map_strain(const Sym3& E, const Vec3& n, bool tension_only, double gain) {
  if (!tension_only) {
    Sym3 r = E;
    for (double& x : r) x *= gain;
    return r;
  }
  double l1, l2;
  Vec3 e1, e2;
  principal(E, n, l1, l2, e1, e2);
  Sym3 r{0, 0, 0, 0, 0, 0};
  if (l1 > 0) add_outer(r, e1, gain * l1);
  if (l2 > 0) add_outer(r, e2, gain * l2);
  return r;
}

}  // namespace formwerk::growth
