// Deterministic random numbers from the run's seed. std::mt19937_64's sequence is fixed by the C++
// standard; the distributions here are written out (not std::*_distribution, whose output may differ
// between standard libraries) so a seed means the same disks everywhere.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "wetgran/units.h"

namespace wetgran::engine {

class Random {
 public:
  explicit Random(std::uint64_t seed) : gen_(seed ^ 0x9E3779B97F4A7C15ULL) {}
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {  // Box-Muller, one value per call
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * units::kPi * u2);
  }

 private:
  std::mt19937_64 gen_;
};

}  // namespace wetgran::engine
