#include "engine/particles.h"

namespace wetgran::engine {

void Particles::resize(int n) {
  for (auto* v : {&x, &y, &vx, &vy, &fx, &fy, &radius, &mass, &inv_mass}) v->assign(n, 0.0);
  species.assign(n, kSmall);
}

namespace {
template <class T>
void apply_order(std::vector<T>& v, const std::vector<int>& order, std::vector<T>& scratch) {
  scratch.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}
}  // namespace

void Particles::permute(const std::vector<int>& order) {
  std::vector<double> scratch;
  for (auto* v : {&x, &y, &vx, &vy, &fx, &fy, &radius, &mass, &inv_mass}) apply_order(*v, order, scratch);
  for (auto& v : extra) apply_order(v, order, scratch);
  std::vector<std::uint8_t> s8;
  apply_order(species, order, s8);
}

void Particles::save(StateWriter& w) const {
  for (const auto* v : {&x, &y, &vx, &vy, &fx, &fy, &radius, &mass, &inv_mass}) w.put(*v);
  w.put(species);
  w.put<std::uint64_t>(extra.size());
  for (const auto& v : extra) w.put(v);
}

void Particles::restore(StateReader& r) {
  for (auto* v : {&x, &y, &vx, &vy, &fx, &fy, &radius, &mass, &inv_mass}) r.get(*v);
  r.get(species);
  const auto n_extra = r.get<std::uint64_t>();
  if (n_extra > r.left()) StateReader::fail("integrator arrays");
  extra.resize(n_extra);
  for (auto& v : extra) r.get(v);
  const std::size_t n = x.size();
  for (const auto* v : {&y, &vx, &vy, &fx, &fy, &radius, &mass, &inv_mass})
    if (v->size() != n) StateReader::fail("particle arrays of different lengths");
  if (species.size() != n) StateReader::fail("particle arrays of different lengths");
  for (const auto& v : extra)
    if (v.size() != n) StateReader::fail("integrator arrays of another length than the particles'");
}

}  // namespace wetgran::engine
