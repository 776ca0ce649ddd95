#include "engine/gear5.h"

namespace wetgran::engine {
namespace {
constexpr double kC0 = 3.0 / 20.0, kC1 = 251.0 / 360.0, kC3 = 11.0 / 18.0, kC4 = 1.0 / 6.0, kC5 = 1.0 / 60.0;
// Both axes in one pass: x, v, q2..q5 of x in extra[0..3], of y in extra[4..7].
struct Axis {
  double *r, *v, *q2, *q3, *q4, *q5;
  const double* f;
};
inline void predict_one(Axis& a, int i, double dt, double inv_dt) {
  const double q1 = dt * a.v[i], q2 = a.q2[i], q3 = a.q3[i], q4 = a.q4[i], q5 = a.q5[i];
  a.r[i] += q1 + q2 + q3 + q4 + q5;
  a.v[i] = (q1 + 2.0 * q2 + 3.0 * q3 + 4.0 * q4 + 5.0 * q5) * inv_dt;
  a.q2[i] = q2 + 3.0 * q3 + 6.0 * q4 + 10.0 * q5;
  a.q3[i] = q3 + 4.0 * q4 + 10.0 * q5;
  a.q4[i] = q4 + 5.0 * q5;
}
inline void correct_one(Axis& a, int i, double h_inv_m, double c1_dt) {
  const double d = h_inv_m * a.f[i] - a.q2[i];
  a.r[i] += kC0 * d;
  a.v[i] += c1_dt * d;
  a.q2[i] += d;
  a.q3[i] += kC3 * d;
  a.q4[i] += kC4 * d;
  a.q5[i] += kC5 * d;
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
  p.extra.assign(8, std::vector<double>(n, 0.0));
  for (int i = 0; i < n; ++i) {
    p.extra[0][i] = 0.5 * dt * dt * p.fx[i] * p.inv_mass[i];
    p.extra[4][i] = 0.5 * dt * dt * p.fy[i] * p.inv_mass[i];
  }
}

void Gear5::predict(Particles& p, double dt, int begin, int end) {
  Axis ax = axis_x(p), ay = axis_y(p);
  const double inv_dt = 1.0 / dt;
  for (int i = begin; i < end; ++i) {
    predict_one(ax, i, dt, inv_dt);
    predict_one(ay, i, dt, inv_dt);
  }
}

void Gear5::correct(Particles& p, double dt, int begin, int end) {
  Axis ax = axis_x(p), ay = axis_y(p);
  const double h = 0.5 * dt * dt, c1_dt = kC1 / dt;
  const double* im = p.inv_mass.data();
  for (int i = begin; i < end; ++i) {
    correct_one(ax, i, h * im[i], c1_dt);
    correct_one(ay, i, h * im[i], c1_dt);
  }
}

}  // namespace wetgran::engine
