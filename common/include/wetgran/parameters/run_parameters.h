// The run parameters: the one table of what a run can be asked to simulate (name, type, default, allowed
// range, unit, meaning) and how each maps to a RunSpec field. run_spec_from_json, to_json, validate,
// wgsim's and wgclient's options, GET /v1/defaults, the OpenAPI schema RunParams and the table in
// docs/result-format.md all read it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "wetgran/parameters/parameter.h"

namespace wetgran {

struct RunSpec;
enum class Protocol;

struct RunParameter {
  Parameter info;
  std::function<nlohmann::json(const RunSpec&)> get;          // the field as canonical JSON
  std::function<void(RunSpec&, const nlohmann::json&)> set;  // from a value Parameter::read accepted
};

const std::vector<RunParameter>& run_parameter_table();
// The descriptions alone, in table order.
const std::vector<Parameter>& run_parameters();
// The run parameter `name`; throws std::logic_error when there is none (a programming error).
const Parameter& run_parameter(const std::string& name);
// Whether the parameter belongs to runs of protocol `p` (Parameter::protocol empty or naming p).
bool belongs_to(const Parameter& parameter, Protocol p);
// Whether the parameter is a protocol option: one of the settings that make the measurement what it is, so that
// runs differing in one are not samples of the same thing. Every run parameter is, except the point (phi, eps,
// L, shear_rate), the seed, the thread count (which does not change a result) and the protocol itself.
bool is_protocol_option(const Parameter& parameter);

}  // namespace wetgran
