#pragma once
// Test helper: a core::SurfaceKinematics of an M x N lattice of quadrilateral panels built from
// analytic mode shapes, for the tests of core/surface_kinematics.hpp and the normalwash ARX.
#include <Eigen/Dense>
#include <cstddef>
#include <functional>
#include <vector>

#include "core/surface_kinematics.hpp"

namespace aerorom::test {

// Displacement of a surface point (x, y) per unit modal coordinate of one mode.
using ModeShape = std::function<Eigen::Vector3d(double x, double y)>;
// Height of the reference surface at chordwise position x.
using SurfaceHeight = std::function<double(double x)>;

// Panels on [0, chord] x [0, span], corner (i, j) at x = chord i / M, y = span j / N,
// z = z(x) (default: the plane z = 0). Corners and panel order as cfd/uvlm.cpp builds them:
// panel p = i N + j with corners a (i, j), b (i, j+1), c (i+1, j+1), d (i+1, j),
// d1 = c − a, d2 = b − d; collocation point at the panel's 3/4 chord, mid-span. The modes are
// evaluated at the corners' and collocation point's (x, y).
inline core::SurfaceKinematics surface_lattice(int M, int N, double chord, double span, double semichord,
                                               const std::vector<ModeShape>& modes,
                                               const SurfaceHeight& z = [](double) { return 0.0; }) {
  using Vec3 = Eigen::Vector3d;
  const int n = M * N, nm = static_cast<int>(modes.size());
  core::SurfaceKinematics k;
  k.semichord = semichord;
  k.diagonal1.resize(n, 3);
  k.diagonal2.resize(n, 3);
  k.diagonal1_modes.resize(3 * n, nm);
  k.diagonal2_modes.resize(3 * n, nm);
  k.collocation_modes.resize(3 * n, nm);
  auto pt = [&](int i, int j) {
    const double x = chord * i / M;
    return Vec3(x, span * j / N, z(x));
  };
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) {
      const int p = i * N + j;
      const Vec3 a = pt(i, j), b = pt(i, j + 1), c = pt(i + 1, j + 1), d = pt(i + 1, j);
      k.diagonal1.row(p) = (c - a).transpose();
      k.diagonal2.row(p) = (b - d).transpose();
      const double xc = a.x() + 0.75 * (d.x() - a.x()), yc = 0.5 * (a.y() + b.y());
      for (int m = 0; m < nm; ++m) {
        const ModeShape& f = modes[static_cast<std::size_t>(m)];
        k.diagonal1_modes.block(3 * p, m, 3, 1) = f(c.x(), c.y()) - f(a.x(), a.y());
        k.diagonal2_modes.block(3 * p, m, 3, 1) = f(b.x(), b.y()) - f(d.x(), d.y());
        k.collocation_modes.block(3 * p, m, 3, 1) = f(xc, yc);
      }
    }
  return k;
}

}  // namespace aerorom::test
