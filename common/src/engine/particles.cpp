#include "engine/particles.h"

namespace wetgran::engine {

void Particles::resize(int n) {
  for (auto* v : {&x, &y, &vx, &vy, &fx, &fy, &radius, &mass, &inv_mass}) v->assign(n, 0.0);
  species.assign(n, kSmall);
}

namespace {
template <class Array>
void apply_order(Array& v, const std::vector<int>& order, Array& scratch) {
  scratch.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}
}  // namespace

void Particles::permute(const std::vector<int>& order) {
  DiskArray scratch;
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

void Particles::restore(StateReader& r, std::size_t disks, std::size_t extra_arrays) {
  for (auto* v : {&x, &y, &vx, &vy, &fx, &fy, &radius, &mass, &inv_mass}) r.get(*v, disks, "a particle array");
  r.get(species, disks, "a particle array");
  const auto n_extra = r.get<std::uint64_t>();
  if (n_extra != extra_arrays)
    StateReader::fail(std::to_string(n_extra) + " integrator arrays, not " + std::to_string(extra_arrays));
  extra.resize(n_extra);
  for (auto& v : extra) r.get(v, disks, "an integrator array");
}

}  // namespace wetgran::engine
