#include "result_csv.h"

#include <algorithm>

#include "csv.h"
#include "format.h"

namespace wgclient {
namespace {

constexpr const char* kComponents[] = {"xx", "xy", "yx", "yy"};
constexpr const char* kEnergy[] = {"kinetic", "elastic", "capillary", "total", "work_shear", "dissipated", "residual"};

// What the snapshots hold, decided once from all of them (so every row has the same columns).
struct Layout {
  bool accepted = false;
  std::size_t stripes = 0, window_stripes = 0;
  bool window = false;
};

const nlohmann::json& snapshots_of(const nlohmann::json& result) {
  static const nlohmann::json empty = nlohmann::json::array();
  auto it = result.find("snapshots");
  return it != result.end() && it->is_array() ? *it : empty;
}

const nlohmann::json& at(const nlohmann::json& j, std::initializer_list<const char*> path) {
  static const nlohmann::json null;
  const nlohmann::json* p = &j;
  for (const char* k : path) {
    if (!p->is_object()) return null;
    auto it = p->find(k);
    if (it == p->end()) return null;
    p = &*it;
  }
  return *p;
}

Layout layout_of(const nlohmann::json& snaps) {
  Layout l;
  for (const auto& s : snaps) {
    l.accepted = l.accepted || s.contains("accepted");
    if (const auto& v = at(s, {"stripes", "v_y"}); v.is_array()) l.stripes = std::max(l.stripes, v.size());
    if (s.contains("window")) l.window = true;
    if (const auto& v = at(s, {"window", "v_y"}); v.is_array()) l.window_stripes = std::max(l.window_stripes, v.size());
  }
  return l;
}

std::string element(const nlohmann::json& arr, std::size_t i) {
  return arr.is_array() && i < arr.size() ? cell(arr[i]) : std::string();
}

}  // namespace

std::vector<std::string> result_csv_header(const nlohmann::json& result) {
  const Layout l = layout_of(snapshots_of(result));
  std::vector<std::string> h = {"strain", "time"};
  if (l.accepted) h.push_back("accepted");
  for (const char* part : {"stress", "kinetic", "contact"})
    for (const char* c : kComponents) h.push_back(std::string(part) + "_" + c);
  h.push_back("bridges");
  h.push_back("ruptures");
  for (const char* e : kEnergy) h.push_back(std::string("energy_") + e);
  for (std::size_t i = 0; i < l.stripes; ++i) h.push_back("v_y_" + std::to_string(i));
  if (l.window) {
    for (const char* c : kComponents) h.push_back(std::string("window_") + c);
    for (std::size_t i = 0; i < l.window_stripes; ++i) h.push_back("window_v_y_" + std::to_string(i));
    h.push_back("window_steps");
  }
  return h;
}

std::size_t write_result_csv(std::ostream& out, const nlohmann::json& result) {
  const auto& snaps = snapshots_of(result);
  const Layout l = layout_of(snaps);
  write_csv_row(out, result_csv_header(result));
  for (const auto& s : snaps) {
    std::vector<std::string> row = {cell(at(s, {"strain"})), cell(at(s, {"time"}))};
    if (l.accepted) row.push_back(cell(at(s, {"accepted"})));
    for (const char* c : kComponents) row.push_back(cell(at(s, {"stress", c})));
    for (const char* part : {"kinetic", "contact"})
      for (const char* c : kComponents) row.push_back(cell(at(s, {"stress", part, c})));
    row.push_back(cell(at(s, {"bridges"})));
    row.push_back(cell(at(s, {"ruptures"})));
    for (const char* e : kEnergy) row.push_back(cell(at(s, {"energy", e})));
    const auto& v_y = at(s, {"stripes", "v_y"});
    for (std::size_t i = 0; i < l.stripes; ++i) row.push_back(element(v_y, i));
    if (l.window) {
      for (const char* c : kComponents) row.push_back(cell(at(s, {"window", "stress", c})));
      const auto& wv = at(s, {"window", "v_y"});
      for (std::size_t i = 0; i < l.window_stripes; ++i) row.push_back(element(wv, i));
      row.push_back(cell(at(s, {"window", "steps"})));
    }
    write_csv_row(out, row);
  }
  return snaps.size();
}

}  // namespace wgclient
