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

}  // namespace wetgran::engine
