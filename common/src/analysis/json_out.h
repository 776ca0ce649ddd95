// Writing analysis documents: a number that is not finite is written as null, never as NaN or a guess.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "wetgran/analysis/aggregate.h"

namespace wetgran::analysis::json_out {

inline nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
inline nlohmann::json num(const std::optional<double>& v) { return v ? num(*v) : nlohmann::json(nullptr); }

// The error of an estimate from fewer than 2 runs is null.
inline nlohmann::json err(const Estimate& e) { return e.has_err() ? num(e.err) : nlohmann::json(nullptr); }

}  // namespace wetgran::analysis::json_out
