// The grid of a sweep (POST /v1/sweeps, wgclient sweep): the run parameters a sweep takes as one value or
// a list, per protocol. The sweep's runs are the product of these lists (in this order, then the seeds);
// every other run parameter is one value applied to all of them.
#pragma once

#include <string>
#include <vector>

#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_spec.h"

namespace wetgran {

// The state point and the box, then the protocol's drive: shear_rate for shear; force_amplitude,
// force_start and ramp_time for cosine; stress, stress_start and ramp_time for stress.
inline const std::vector<std::string>& sweep_grid_parameters(Protocol p) {
  static const std::vector<std::string> shear = {"phi", "eps", "shear_rate", "L"};
  static const std::vector<std::string> cosine = {"phi", "eps", "L", "force_amplitude", "force_start", "ramp_time"};
  static const std::vector<std::string> stress = {"phi", "eps", "L", "stress", "stress_start", "ramp_time"};
  return p == Protocol::Cosine ? cosine : p == Protocol::Stress ? stress : shear;
}

// The grid parameters of every protocol, each once (the options and schema properties that take lists).
inline const std::vector<std::string>& sweep_grid_parameters_all() {
  static const std::vector<std::string> all = [] {
    std::vector<std::string> out;
    for (const auto& word : run_parameter("protocol").words)
      for (const auto& name : sweep_grid_parameters(protocol_from_string(word))) {
        bool seen = false;
        for (const auto& o : out) seen = seen || o == name;
        if (!seen) out.push_back(name);
      }
    return out;
  }();
  return all;
}

}  // namespace wetgran
