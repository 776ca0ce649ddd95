// fuzz_json_readers: bytes -> JSON -> every reader of user JSON, each on the same document:
//   * wetgran::run_spec_from_json (POST /v1/runs, wgsim --job): the to_json of an accepted spec must keep
//     every value given, and read back to the same spec_hash;
//   * analysis::filter_options_from_json, analysis::digest_from_json (digests as stored), and
//     analysis::digest_run on the document as a result (wgsim fit) under the four stored filter variants;
//     accepted filters and digests must round-trip through to_json;
//   * the sweep reader and the run reader of the daemon, which are private to Api: through Api::handle
//     with the bytes as the body of POST /v1/sweeps and POST /v1/runs (fuzz_daemon.h);
//   * the analysis query options of GET /v1/fits and /v1/shear-bands (filter, threshold, window,
//     bootstrap, ...): the members of a JSON object become the query string.
// Success and the project's own error (wetgran::ValidationError) are the only allowed outcomes of a
// reader; any other exception is a finding, and so is an API response that check_response rejects.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>

#include <nlohmann/json.hpp>

#include "fuzz_daemon.h"
#include "http/http_message.h"
#include "store/ingest.h"
#include "response_check.h"
#include "store/store.h"
#include "wetgran/analysis.h"
#include "wetgran/run/run_spec.h"

namespace {

using namespace wetgran;
using nlohmann::json;

[[noreturn]] void unexpected(const char* reader, const std::exception& e, const std::string& input) {
  fuzz::fail(std::string(reader) + " threw " + typeid(e).name() + ": " + e.what(), input);
}

void run_spec_reader(const json& j, const std::string& input) {
  RunSpec spec;
  try {
    spec = run_spec_from_json(j);
  } catch (const ValidationError&) {
    return;
  } catch (const std::exception& e) {
    unexpected("run_spec_from_json", e, input);
  }
  const json echo = to_json(spec);
  for (const auto& [key, value] : j.items())  // every given value is kept as given (2 == 2.0 in nlohmann)
    if (!echo.contains(key) || echo[key] != value)
      fuzz::fail("to_json of an accepted spec changes '" + key + "'", input + "\n--- to_json:\n" + echo.dump());
  RunSpec again;
  try {
    again = run_spec_from_json(echo);
  } catch (const std::exception& e) {
    fuzz::fail(std::string("an accepted spec does not read back from its to_json: ") + e.what(),
               input + "\n--- to_json:\n" + echo.dump());
  }
  if (spec_hash(again) != spec_hash(spec) || canonical_string(again) != canonical_string(spec))
    fuzz::fail("an accepted spec reads back from its to_json to another spec_hash",
               input + "\n--- first:\n" + canonical_string(spec) + "\n--- read back:\n" + canonical_string(again));
}

void filter_reader(const json& j, const std::string& input) {
  analysis::FilterOptions f;
  try {
    f = analysis::filter_options_from_json(j);
  } catch (const ValidationError&) {
    return;
  } catch (const std::exception& e) {
    unexpected("filter_options_from_json", e, input);
  }
  try {
    if (!(analysis::filter_options_from_json(analysis::to_json(f)) == f))
      fuzz::fail("accepted filter options read back different from their to_json", input);
  } catch (const std::exception& e) {
    fuzz::fail(std::string("accepted filter options do not read back from their to_json: ") + e.what(), input);
  }
}

void digest_reader(const json& j, const std::string& input) {
  analysis::RunDigest d;
  try {
    d = analysis::digest_from_json(j);
  } catch (const ValidationError&) {
    return;
  } catch (const std::exception& e) {
    unexpected("digest_from_json", e, input);
  }
  const std::string first = analysis::to_json(d).dump();
  try {
    const std::string second = analysis::to_json(analysis::digest_from_json(json::parse(first))).dump();
    if (second != first)
      fuzz::fail("an accepted digest reads back different from its to_json",
                 input + "\n--- " + first + "\n--- " + second);
  } catch (const std::exception& e) {
    fuzz::fail(std::string("an accepted digest does not read back from its to_json: ") + e.what(), input);
  }
}

void result_reader(const json& j, const std::string& input) {
  for (int v = 0; v < kDigestVariants; ++v) {
    try {
      (void)analysis::digest_run(j, digest_variant_filter(v), "fuzz");
    } catch (const ValidationError&) {
    } catch (const std::exception& e) {
      unexpected("digest_run", e, input);
    }
  }
}

server::HttpRequest request(std::string method, std::string target, std::string body = {}) {
  server::HttpRequest r;
  r.method = std::move(method);
  r.target = std::move(target);
  r.body = std::move(body);
  r.remote = "fuzz";
  r.headers = {{"host", "fuzz"}, {"authorization", std::string("Bearer ") + fuzz::kToken}};
  if (!r.body.empty()) r.headers.emplace_back("content-type", "application/json");
  return r;
}

void call(const server::HttpRequest& r) {
  const server::HttpResponse resp = fuzz::FuzzDaemon::instance().api().handle(r);
  std::string_view encoding;
  for (const auto& [name, value] : resp.headers)
    if (name == "Content-Encoding") encoding = value;
  fuzz::check_response({resp.status, resp.content_type, resp.body, encoding, false},
                       r.method + " " + r.target + "\n\n" + r.body);
}

std::string percent_encode(const std::string& s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    const bool unreserved = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                            c == '-' || c == '.' || c == '_' || c == '~';
    if (unreserved) {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

// {"eps": 0.05, "filter": "local"} -> "eps=0.05&filter=local" (strings as they are, anything else as JSON).
std::string query_of(const json& j) {
  std::string q;
  for (const auto& [k, v] : j.items()) {
    if (!q.empty()) q += '&';
    q += percent_encode(k) + '=' +
         percent_encode(v.is_string() ? v.get<std::string>() : v.dump(-1, ' ', false, json::error_handler_t::replace));
  }
  return q;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::FuzzDaemon::instance();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  call(request("POST", "/v1/sweeps", input));
  call(request("POST", "/v1/runs", input));
  const json j = json::parse(input, nullptr, false);
  if (j.is_discarded()) return 0;
  run_spec_reader(j, input);
  filter_reader(j, input);
  digest_reader(j, input);
  result_reader(j, input);
  if (j.is_object()) {
    const std::string q = query_of(j);
    call(request("GET", "/v1/fits?" + q));
    call(request("GET", "/v1/shear-bands?" + q));
  }
  return 0;
}
