#include "engine/pair_forces.h"

#include <algorithm>
#include <cmath>

namespace wetgran::engine {

template <class Pow, bool kWet, bool kEnergy, bool kForces, bool kCollect>
void PairForces::loop(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* fx, double* fy,
                      std::uint8_t* bridged, std::vector<ContactRecord>* out, int begin, int end, PairSums& s) const {
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* rad = p.radius.data();
  const std::uint8_t* sp = p.species.data();
  const std::int32_t* start = nl.start.data();
  const std::int32_t* partner = nl.partner.data();
  const std::uint8_t* bflag = nl.bridged.data();
  const double sc = bridge_.rupture_gap, fc = bridge_.force, alpha = rep_.alpha;
  // Continue the caller's running sums, so that a sweep in blocks adds in the same order as one loop.
  double wxx = s.wxx, wxy = s.wxy, wyy = s.wyy, max_ov = s.max_overlap, elastic = s.elastic, capillary = s.capillary;
  std::int64_t formations = s.formations, ruptures = s.ruptures;

  for (int i = begin; i < end; ++i) {
    const double xi = x[i], yi = y[i], ri = rad[i];
    const int si = sp[i];
    double fxi = 0, fyi = 0;
    for (int k = start[i]; k < start[i + 1]; ++k) {
      const int j = partner[k];
      double dx = x[j] - xi, dy = y[j] - yi;
      box.min_image(dx, dy);
      const double r2 = dx * dx + dy * dy;
      const double contact = ri + rad[j];
      bool b = kWet && bflag[k];
      const double reach = b ? contact + sc : contact;
      if (r2 > reach * reach) {
        if (b) {  // gap beyond s_c: the bridge ruptures and takes eps with it
          if constexpr (kForces) bridged[k] = 0;
          ++ruptures;
        }
        continue;
      }
      const double r = std::sqrt(r2);
      const double delta = contact - r;
      double f = 0.0;
      if (delta > 0.0) {
        const double cij = rep_.c[si][sp[j]];
        f = Pow::force(cij, delta, alpha);
        max_ov = std::max(max_ov, delta);
        if constexpr (kEnergy) elastic += rep_.energy(cij, delta);
      }
      if constexpr (kWet) {
        if constexpr (kForces) {
          if (!b && delta >= 0.0) {  // touching (r <= R_i + R_j): a bridge forms
            b = true;
            bridged[k] = 1;
            ++formations;
          }
        }
        if (b) {
          f -= fc;
          if constexpr (kEnergy) capillary += bridge_.energy(-delta);
        }
      }
      const double f_over_r = f / r;
      const double ex = f_over_r * dx, ey = f_over_r * dy;  // force on j
      wxx += ex * dx;
      wxy += ex * dy;
      wyy += ey * dy;
      if constexpr (kForces) {
        fxi -= ex;
        fyi -= ey;
        fx[j] += ex;
        fy[j] += ey;
      }
      if constexpr (kCollect) out->push_back({i, j, f});
    }
    if constexpr (kForces) {
      fx[i] += fxi;
      fy[i] += fyi;
    }
  }
  s.wxx = wxx;
  s.wxy = wxy;
  s.wyy = wyy;
  s.max_overlap = max_ov;
  s.elastic = elastic;
  s.capillary = capillary;
  s.formations = formations;
  s.ruptures = ruptures;
}

template <bool kEnergy, bool kForces, bool kCollect>
PairSums PairForces::dispatch(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* fx,
                              double* fy, std::uint8_t* bridged, std::vector<ContactRecord>* out) const {
  PairSums s;
  dispatch_range<kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, 0, p.size(), s);
  return s;
}

template <bool kEnergy, bool kForces, bool kCollect>
void PairForces::dispatch_range(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* fx,
                                double* fy, std::uint8_t* bridged, std::vector<ContactRecord>* out, int begin, int end,
                                PairSums& s) const {
  if (hertz_) {
    return wet_ ? loop<PowHertz, true, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s)
                : loop<PowHertz, false, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s);
  }
  if (linear_) {
    return wet_ ? loop<PowLinear, true, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s)
                : loop<PowLinear, false, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s);
  }
  return wet_ ? loop<PowGeneral, true, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s)
              : loop<PowGeneral, false, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s);
}

PairSums PairForces::compute(Particles& p, const LeesEdwardsBox& box, NeighborList& nl, bool with_energy) const {
  std::fill(p.fx.begin(), p.fx.end(), 0.0);
  std::fill(p.fy.begin(), p.fy.end(), 0.0);
  if (with_energy) return dispatch<true, true, false>(p, box, nl, p.fx.data(), p.fy.data(), nl.bridged.data(), nullptr);
  return dispatch<false, true, false>(p, box, nl, p.fx.data(), p.fy.data(), nl.bridged.data(), nullptr);
}

void PairForces::add_forces(Particles& p, const LeesEdwardsBox& box, NeighborList& nl, int begin, int end,
                            PairSums& acc) const {
  dispatch_range<false, true, false>(p, box, nl, p.fx.data(), p.fy.data(), nl.bridged.data(), nullptr, begin, end, acc);
}

PairSums PairForces::energy_only(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl) const {
  return dispatch<true, false, false>(p, box, nl, nullptr, nullptr, nullptr, nullptr);
}

std::vector<ContactRecord> PairForces::contacts(const Particles& p, const LeesEdwardsBox& box,
                                                const NeighborList& nl) const {
  std::vector<ContactRecord> out;
  dispatch<false, false, true>(p, box, nl, nullptr, nullptr, nullptr, &out);
  return out;
}

}  // namespace wetgran::engine
