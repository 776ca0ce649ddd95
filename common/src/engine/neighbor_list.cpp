#include "engine/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <utility>

#include "engine/summation_order.h"
#include "engine/target_clones.h"

namespace wetgran::engine {

NeighborList::NeighborList(double extra_range, double skin, double max_radius)
    : extra_range_(extra_range), skin_(skin), r_list_max_(2.0 * max_radius + extra_range + skin) {}

std::int64_t NeighborList::bridge_count() const {
  return std::accumulate(bridged.begin(), bridged.end(), std::int64_t{0});
}

void NeighborList::collect_bridges(int n, const std::vector<int>* new_index_of_old) {
  // CSR by the lower index, each owner's partners ascending: a counting sort by owner, then each owner's few
  // partners sorted in place.
  carry_start_.assign(n + 1, 0);
  auto ends = [&](std::size_t k) {
    int a = owner[k], b = partner[k];
    if (new_index_of_old) {
      a = (*new_index_of_old)[a];
      b = (*new_index_of_old)[b];
    }
    return std::pair<int, int>(std::min(a, b), std::max(a, b));
  };
  std::size_t count = 0;
  for (std::size_t k = 0; k < partner.size(); ++k) {
    if (!bridged[k]) continue;
    ++carry_start_[ends(k).first + 1];
    ++count;
  }
  for (int i = 0; i < n; ++i) carry_start_[i + 1] += carry_start_[i];
  carry_partner_.resize(count);
  std::vector<std::int32_t> fill(carry_start_.begin(), carry_start_.end() - 1);
  for (std::size_t k = 0; k < partner.size(); ++k) {
    if (!bridged[k]) continue;
    const auto [a, b] = ends(k);
    carry_partner_[fill[a]++] = b;
  }
  for (int i = 0; i < n; ++i)
    std::sort(carry_partner_.begin() + carry_start_[i], carry_partner_.begin() + carry_start_[i + 1]);
}

void NeighborList::build_cells(const Particles& p, const LeesEdwardsBox& box) {
  const int n = p.size();
  nc_ = static_cast<int>(std::floor(box.L() / r_list_max_));
  if (nc_ < 3) {
    nc_ = 0;
    return;
  }
  cell_scale_ = nc_ / box.L();
  const int ncell = nc_ * nc_;
  cell_of_.resize(n);
  cell_start_.assign(ncell + 1, 0);
  for (int i = 0; i < n; ++i) {
    const int cx = std::min(static_cast<int>(p.x[i] * cell_scale_), nc_ - 1);
    const int cy = std::min(static_cast<int>(p.y[i] * cell_scale_), nc_ - 1);
    cell_of_[i] = cx * nc_ + cy;
    ++cell_start_[cell_of_[i] + 1];
  }
  for (int c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) cell_items_[fill[cell_of_[i]]++] = i;
}

bool NeighborList::build(Particles& p, const LeesEdwardsBox& box, double t, bool resort) {
  const int n = p.size();
  // The cell indices below come from the positions: check them before anything is changed.
  const double L = box.L();
  bad_disk_ = -1;
  for (int i = 0; i < n; ++i) {
    if (!(p.x[i] >= 0.0 && p.x[i] < L && p.y[i] >= 0.0 && p.y[i] < L)) {  // false for NaN too
      bad_disk_ = i;
      return false;
    }
  }
  if (n != disks_) {  // first build (of this system): no bridges yet
    disks_ = n;
    owner.clear();
    partner.clear();
    bridged.clear();
  }
  build_cells(p, box);
  if (resort && nc_ > 0) {
    // cell_items_ lists particles cell by cell: that order is the new order.
    std::vector<int> new_index_of_old(n);
    for (int k = 0; k < n; ++k) new_index_of_old[cell_items_[k]] = k;
    collect_bridges(n, &new_index_of_old);
    const std::vector<int> order = cell_items_;
    p.permute(order);
    // The cells of the permuted disks: the same cells, each now the index range of its disks.
    for (int k = 0; k < n; ++k) cell_items_[k] = cell_of_[order[k]];
    cell_of_.swap(cell_items_);
    std::iota(cell_items_.begin(), cell_items_.end(), 0);
  } else {
    collect_bridges(n, nullptr);
  }

  const int nblocks = (n + kBlock - 1) / kBlock;
  block_start.assign(nblocks + 1, 0);
  owner.clear();
  partner.clear();
  bridged.clear();
  open_owner_.clear();
  open_partner_.clear();
  std::int64_t carried_found = 0;
  const double* const x = p.x.data();
  const double* const y = p.y.data();
  const double* const radius = p.radius.data();
  const std::int32_t* const carry_start = carry_start_.data();
  const std::int32_t* const carry_partner = carry_partner_.data();
  // Candidate j of owner i: kept (appended to near_) when within the list radius. The test has no branch
  // (the kept count grows by the comparison), since about four candidates in five are rejected in no
  // predictable pattern.
  near_.resize(static_cast<std::size_t>(std::max(n, 1)));
  std::int32_t* const near = near_.data();
  int kept = 0;
  auto consider = [&](int i, int j) {
    double dx = x[j] - x[i], dy = y[j] - y[i];
    box.min_image(dx, dy);
    const double rl = radius[i] + radius[j] + extra_range_ + skin_;
    near[kept] = j;
    kept += !(dx * dx + dy * dy >= rl * rl);
  };
  // Owner i's kept partners, in the order considered: bridged ones to the list, the others to the block's
  // open pairs.
  auto take = [&](int i) {
    const int c0 = carry_start[i], c1 = carry_start[i + 1];
    for (int m = 0; m < kept; ++m) {
      const int j = near[m];
      bool b = false;
      for (int k = c0; k < c1; ++k) {
        if (carry_partner[k] == j) {
          b = true;
          ++carried_found;
          break;
        }
      }
      if (b) {
        owner.push_back(i);
        partner.push_back(j);
        bridged.push_back(1);
      } else {
        open_owner_.push_back(i);
        open_partner_.push_back(j);
      }
    }
    kept = 0;
  };
  // The block's open pairs go after its bridged ones (see header).
  auto close_block = [&](int c) {
    owner.insert(owner.end(), open_owner_.begin(), open_owner_.end());
    partner.insert(partner.end(), open_partner_.begin(), open_partner_.end());
    bridged.insert(bridged.end(), open_partner_.size(), 0);
    open_owner_.clear();
    open_partner_.clear();
    block_start[c + 1] = static_cast<std::int32_t>(partner.size());
  };

  // After a re-sort the disks are in cell order, so each cell's disks are the index range
  // [cell_start_[c], cell_start_[c + 1]) and its partners j > i of disk i a range too.
  const bool cells_are_ranges = resort;
  for (int i = 0; i < n; ++i) {
    if (i > 0 && i % kBlock == 0) close_block(i / kBlock - 1);
    if (nc_ == 0) {
      for (int j = i + 1; j < n; ++j) consider(i, j);
      take(i);
      continue;
    }
    const int cx = cell_of_[i] / nc_;
    for (int dcx = -1; dcx <= 1; ++dcx) {
      int ncx = cx + dcx;
      double yshift = 0.0;  // where, in the neighbour column's own coordinates, disk i's row sits
      if (ncx < 0) {
        ncx += nc_;
        yshift = box.offset();
      } else if (ncx >= nc_) {
        ncx -= nc_;
        yshift = -box.offset();
      }
      double ys = y[i] + yshift;
      ys -= L * std::floor(ys / L);
      const int cy = std::min(static_cast<int>(ys * cell_scale_), nc_ - 1);
      for (int dcy = -1; dcy <= 1; ++dcy) {
        int ncy = cy + dcy;  // periodic in y
        if (ncy < 0) {
          ncy += nc_;
        } else if (ncy >= nc_) {
          ncy -= nc_;
        }
        const int c = ncx * nc_ + ncy;
        if (cells_are_ranges) {
          for (int j = std::max(cell_start_[c], i + 1); j < cell_start_[c + 1]; ++j) consider(i, j);
        } else {
          for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            const int j = cell_items_[k];
            if (j > i) consider(i, j);
          }
        }
      }
    }
    take(i);
  }
  if (n > 0) close_block(nblocks - 1);
  // Every carried bridge must have been found; a miss means a disk moved farther than the skin allows.
  lost_bridges_ = static_cast<std::int64_t>(carry_partner_.size()) - carried_found;
  index_terms(n);

  x0_ = p.x;
  y0_ = p.y;
  t0_ = t;
  offset0_ = box.offset();
  strain0_ = box.strain();
  ++builds_;
  return true;
}

void NeighborList::index_terms(int n) {
  const std::size_t pairs = partner.size();
  term_count_.assign(n, 0);
  for (std::size_t k = 0; k < pairs; ++k) {
    ++term_count_[owner[k]];
    ++term_count_[partner[k]];
  }
  // The disks of each block by term count (then by index): the groups, and where each disk's terms start.
  const int nblocks = (n + kBlock - 1) / kBlock;
  term_disk.resize(n);
  term_first_.assign(n, 0);
  term_group_width.clear();
  term_group_disks.clear();
  term_block_groups.assign(nblocks + 1, 0);
  term_block_start.assign(nblocks + 1, 0);
  std::int32_t next_term = 0;
  for (int c = 0; c < nblocks; ++c) {
    const int i0 = c * kBlock, i1 = std::min(n, i0 + kBlock);
    // By term count, then by index: a counting sort over the block's disks in ascending index.
    const int widest = *std::max_element(term_count_.begin() + i0, term_count_.begin() + i1);
    width_start_.assign(static_cast<std::size_t>(widest) + 2, 0);
    for (int i = i0; i < i1; ++i) ++width_start_[term_count_[i] + 1];
    for (std::size_t w = 1; w < width_start_.size(); ++w) width_start_[w] += width_start_[w - 1];
    for (int i = i0; i < i1; ++i) term_disk[i0 + width_start_[term_count_[i]]++] = i;
    for (int d = i0; d < i1; ++d) {
      const std::int32_t i = term_disk[d], w = term_count_[i];
      if (d == i0 || w != term_group_width.back()) {
        term_group_width.push_back(w);
        term_group_disks.push_back(0);
      }
      ++term_group_disks.back();
      term_first_[i] = next_term;
      next_term += w;
    }
    term_block_groups[c + 1] = static_cast<std::int32_t>(term_group_width.size());
    term_block_start[c + 1] = next_term;
  }
  incidence.resize(next_term);
  // In ascending k, so that each disk's terms are in list order.
  for (std::size_t k = 0; k < pairs; ++k) {
    const auto term = static_cast<std::int32_t>(2 * k);
    incidence[term_first_[owner[k]]++] = term + 1;
    incidence[term_first_[partner[k]]++] = term;
  }
  pair_force.assign(static_cast<std::size_t>(kPairForceStride) * pairs, 0.0);
}

namespace {

// The largest |u|^2 = ux^2 + uy^2 of disks [begin, end), u the displacement since the build in the sheared
// frame, uy to its nearest periodic copy (LeesEdwardsBox::wrap_periodic, its branches as selects); NaN if any
// is NaN (a non-finite position), +inf if any is infinite. Eight disks at a time in GCC vector-extension lanes
// (compiled per instruction set, WETGRAN_CLONES), each lane the scalar expression, the last vector padded with
// copies of the last disk; a maximum does not depend on the order in which it is taken. No function takes or
// returns a vector, so no clone's calling convention depends on its instruction set.
WETGRAN_CLONES double largest_u2(const double* x, const double* y, const double* x0, const double* y0, int begin,
                                 int end, double shear_dt, double half_L, double L) {
  using V = double __attribute__((vector_size(64)));
  using Mask = std::int64_t __attribute__((vector_size(64)));
  constexpr int kLanes = sizeof(V) / sizeof(double);
  V lane = {};
  Mask nan = {};
  for (int i = begin; i < end; i += kLanes) {
    V vx, vy, vx0, vy0;
    if (i + kLanes <= end) {
      std::memcpy(&vx, x + i, sizeof(V));
      std::memcpy(&vy, y + i, sizeof(V));
      std::memcpy(&vx0, x0 + i, sizeof(V));
      std::memcpy(&vy0, y0 + i, sizeof(V));
    } else {
      for (int l = 0; l < kLanes; ++l) {
        const int k = std::min(i + l, end - 1);
        vx[l] = x[k];
        vy[l] = y[k];
        vx0[l] = x0[k];
        vy0[l] = y0[k];
      }
    }
    const V ux = vx - vx0;
    V uy = vy - vy0 - shear_dt * (vx0 - half_L);
    uy = uy > half_L ? uy - L : uy;  // |uy| < 2.5 L: at most two images either way
    uy = uy > half_L ? uy - L : uy;
    uy = uy < -half_L ? uy + L : uy;
    uy = uy < -half_L ? uy + L : uy;
    const V u2 = ux * ux + uy * uy;
    lane = u2 > lane ? u2 : lane;
    nan |= u2 != u2;
  }
  double m = 0.0;
  bool any_nan = false;
  for (int l = 0; l < kLanes; ++l) {
    m = lane[l] > m ? lane[l] : m;
    any_nan = any_nan || nan[l] != 0;
  }
  return any_nan ? std::numeric_limits<double>::quiet_NaN() : m;
}

}  // namespace

double NeighborList::max_displacement2(const Particles& p, const LeesEdwardsBox& box, double t, int begin,
                                       int end) const {
  return largest_u2(p.x.data(), p.y.data(), x0_.data(), y0_.data(), begin, end, box.strain_since(t0_, strain0_, t),
                    0.5 * box.L(), box.L());
}

bool NeighborList::rebuild_due(double max_u2, const LeesEdwardsBox& box, double t) const {
  const double margin = skin_ - std::abs(box.strain_since(t0_, strain0_, t)) * r_list_max_;
  return margin <= 0.0 || 4.0 * max_u2 >= margin * margin;
}

bool NeighborList::needs_rebuild(const Particles& p, const LeesEdwardsBox& box, double t) const {
  return rebuild_due(max_displacement2(p, box, t, 0, p.size()), box, t);
}

void NeighborList::on_crossing(int i, int shift, const LeesEdwardsBox& box) {
  // Shift the reference by the same image as the disk so that u stays continuous (see header).
  x0_[i] -= shift * box.L();
  y0_[i] -= shift * offset0_;
}

void NeighborList::save(StateWriter& w) const {
  w.put(owner);
  w.put(partner);
  w.put(block_start);
  w.put(bridged);
  w.put(x0_);
  w.put(y0_);
  w.put(t0_);
  w.put(offset0_);
  w.put(disks_);
  w.put(builds_);
}

void NeighborList::restore(StateReader& r, int disks) {
  r.get(owner);
  r.get(partner);
  r.get(block_start);
  r.get(bridged);
  r.get(x0_);
  r.get(y0_);
  r.get(t0_);
  r.get(offset0_);
  r.get(disks_);
  r.get(builds_);
  bad_disk_ = -1;
  lost_bridges_ = 0;
  const std::size_t pairs = partner.size();
  if (disks_ != disks || x0_.size() != static_cast<std::size_t>(disks) || y0_.size() != x0_.size())
    StateReader::fail("a neighbour list of another disk count");
  if (owner.size() != pairs || bridged.size() != pairs ||
      block_start.size() != static_cast<std::size_t>((disks + kBlock - 1) / kBlock + 1))
    StateReader::fail("neighbour-list arrays of different lengths");
  for (std::size_t c = 0; c + 1 < block_start.size(); ++c)
    if (block_start[c] > block_start[c + 1]) StateReader::fail("neighbour-list blocks out of order");
  if (block_start.front() != 0 || static_cast<std::size_t>(block_start.back()) != pairs)
    StateReader::fail("neighbour-list blocks that do not cover the pairs");
  for (std::size_t k = 0; k < pairs; ++k)
    if (owner[k] < 0 || owner[k] >= partner[k] || partner[k] >= disks || bridged[k] > 1)
      StateReader::fail("a neighbour pair outside the disks");
  index_terms(disks);
}

}  // namespace wetgran::engine
