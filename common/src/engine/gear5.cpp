#include "engine/gear5.h"

namespace wetgran::engine {
namespace {
constexpr double kC0 = 3.0 / 20.0, kC1 = 251.0 / 360.0, kC3 = 11.0 / 18.0, kC4 = 1.0 / 6.0, kC5 = 1.0 / 60.0;
// extra[0..3] = q2..q5 in x, extra[4..7] = q2..q5 in y
void predict_axis(int n, double dt, double* r, double* v, double* q2, double* q3, double* q4, double* q5) {
  for (int i = 0; i < n; ++i) {
    const double q1 = dt * v[i];
    r[i] += q1 + q2[i] + q3[i] + q4[i] + q5[i];
    v[i] = (q1 + 2.0 * q2[i] + 3.0 * q3[i] + 4.0 * q4[i] + 5.0 * q5[i]) / dt;
    q2[i] += 3.0 * q3[i] + 6.0 * q4[i] + 10.0 * q5[i];
    q3[i] += 4.0 * q4[i] + 10.0 * q5[i];
    q4[i] += 5.0 * q5[i];
  }
}
void correct_axis(int n, double dt, const double* f, const double* inv_m, double* r, double* v, double* q2,
                  double* q3, double* q4, double* q5) {
  const double h = 0.5 * dt * dt, c1_dt = kC1 / dt;
  for (int i = 0; i < n; ++i) {
    const double d = h * f[i] * inv_m[i] - q2[i];
    r[i] += kC0 * d;
    v[i] += c1_dt * d;
    q2[i] += d;
    q3[i] += kC3 * d;
    q4[i] += kC4 * d;
    q5[i] += kC5 * d;
  }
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

void Gear5::predict(Particles& p, double dt) {
  auto& e = p.extra;
  predict_axis(p.size(), dt, p.x.data(), p.vx.data(), e[0].data(), e[1].data(), e[2].data(), e[3].data());
  predict_axis(p.size(), dt, p.y.data(), p.vy.data(), e[4].data(), e[5].data(), e[6].data(), e[7].data());
}

void Gear5::correct(Particles& p, double dt) {
  auto& e = p.extra;
  const double* im = p.inv_mass.data();
  correct_axis(p.size(), dt, p.fx.data(), im, p.x.data(), p.vx.data(), e[0].data(), e[1].data(), e[2].data(),
               e[3].data());
  correct_axis(p.size(), dt, p.fy.data(), im, p.y.data(), p.vy.data(), e[4].data(), e[5].data(), e[6].data(),
               e[7].data());
}

}  // namespace wetgran::engine
