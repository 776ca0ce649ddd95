#include "engine/gear5.h"

#include "engine/target_clones.h"

namespace wetgran::engine {
namespace {
constexpr double kC0 = 3.0 / 20.0, kC1 = 251.0 / 360.0, kC3 = 11.0 / 18.0, kC4 = 1.0 / 6.0, kC5 = 1.0 / 60.0;
// One axis at a time: r, v, q2..q5 (x: extra[0..3], y: extra[4..7]). The arrays never alias; saying so
// (__restrict) lets the compiler vectorise the loops. Each loop is compiled three times, for AVX-512 (eight
// disks per instruction), AVX2 (four) and baseline x86-64 (SSE2, two), and the loader picks the one the CPU
// runs (target_clones). Every lane does the scalar expression's operations in its order, with no fused
// multiply-add (-ffp-contract=off on this file, common/CMakeLists.txt), so all three give the same bits.
struct Axis {
  double* __restrict r;
  double* __restrict v;
  double* __restrict q2;
  double* __restrict q3;
  double* __restrict q4;
  double* __restrict q5;
  const double* __restrict f;
};
WETGRAN_CLONES void predict_axis(const Axis a, int begin, int end, double dt, double inv_dt) {
  for (int i = begin; i < end; ++i) {
    const double q1 = dt * a.v[i], q2 = a.q2[i], q3 = a.q3[i], q4 = a.q4[i], q5 = a.q5[i];
    a.r[i] += q1 + q2 + q3 + q4 + q5;
    a.v[i] = (q1 + 2.0 * q2 + 3.0 * q3 + 4.0 * q4 + 5.0 * q5) * inv_dt;
    a.q2[i] = q2 + 3.0 * q3 + 6.0 * q4 + 10.0 * q5;
    a.q3[i] = q3 + 4.0 * q4 + 10.0 * q5;
    a.q4[i] = q4 + 5.0 * q5;
  }
}
WETGRAN_CLONES void correct_axis(const Axis a, const double* __restrict inv_mass, int begin, int end, double h,
                                       double c1_dt) {
  for (int i = begin; i < end; ++i) {
    const double d = h * inv_mass[i] * a.f[i] - a.q2[i];
    a.r[i] += kC0 * d;
    a.v[i] += c1_dt * d;
    a.q2[i] += d;
    a.q3[i] += kC3 * d;
    a.q4[i] += kC4 * d;
    a.q5[i] += kC5 * d;
  }
}
Axis axis_x(Particles& p) {
  auto& e = p.extra;
  return {p.x.data(), p.vx.data(), e[0].data(), e[1].data(), e[2].data(), e[3].data(), p.fx.data()};
}
Axis axis_y(Particles& p) {
  auto& e = p.extra;
  return {p.y.data(), p.vy.data(), e[4].data(), e[5].data(), e[6].data(), e[7].data(), p.fy.data()};
}
}  // namespace

void Gear5::init(Particles& p, double dt) {
  const int n = p.size();
  p.extra.assign(8, DiskArray(n, 0.0));
  for (int i = 0; i < n; ++i) {
    p.extra[0][i] = 0.5 * dt * dt * p.fx[i] * p.inv_mass[i];
    p.extra[4][i] = 0.5 * dt * dt * p.fy[i] * p.inv_mass[i];
  }
}

void Gear5::predict(Particles& p, double dt, int begin, int end) {
  predict_axis(axis_x(p), begin, end, dt, 1.0 / dt);
  predict_axis(axis_y(p), begin, end, dt, 1.0 / dt);
}

void Gear5::correct(Particles& p, double dt, int begin, int end) {
  const double h = 0.5 * dt * dt, c1_dt = kC1 / dt;
  correct_axis(axis_x(p), p.inv_mass.data(), begin, end, h, c1_dt);
  correct_axis(axis_y(p), p.inv_mass.data(), begin, end, h, c1_dt);
}

}  // namespace wetgran::engine
