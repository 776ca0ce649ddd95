// The neighbour list's contents and order after a build in a sheared, bridged state: every pair within
// the list radius exactly once (half list, minimum image under the Lees-Edwards offset), the bridges
// carried over, and the order the pair loop relies on (neighbor_list.h): pairs grouped by blocks of
// owners, bridged pairs first within a block, owners ascending within each group; and the displacement
// check against its definition.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include "engine/random.h"
#include "hand_made.h"

using namespace wetgran;
using wetgran::testing::World;

TEST(NeighborList, BuildHoldsEveryPairInRangeOnceByBlockBridgedFirst) {
  const double L = 45.0, shear_rate = 0.2, eps = 0.05, skin = 0.3, dt = 1e-3;  // N ~ 1,600: 7 blocks
  World w(wetgran::testing::sheared_packing(L, 0.8, shear_rate, 3), L, shear_rate, eps, dt);
  w.run(1500);  // bridges form and break; the box offset has moved
  ASSERT_GT(w.nl.bridge_count(), w.p.size() / 2) << "a wet sheared state";
  const int n = w.p.size();
  ASSERT_GT(n, 4 * engine::NeighborList::kBlock);

  std::set<std::pair<int, int>> bridges_before;
  for (std::size_t k = 0; k < w.nl.partner.size(); ++k)
    if (w.nl.bridged[k]) bridges_before.insert({w.nl.owner[k], w.nl.partner[k]});
  w.nl.build(w.p, w.box, w.n * dt, false);
  ASSERT_EQ(w.nl.lost_bridges(), 0);

  // Contents against all pairs by brute force, with the same separation and radius as the build.
  std::set<std::pair<int, int>> expected, listed, bridges_after;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      double dx = w.p.x[j] - w.p.x[i], dy = w.p.y[j] - w.p.y[i];
      w.box.min_image(dx, dy);
      const double rl = w.p.radius[i] + w.p.radius[j] + eps + skin;
      if (dx * dx + dy * dy < rl * rl) expected.insert({i, j});
    }
  }
  for (std::size_t k = 0; k < w.nl.partner.size(); ++k) {
    ASSERT_LT(w.nl.owner[k], w.nl.partner[k]) << "pair " << k;
    ASSERT_TRUE(listed.insert({w.nl.owner[k], w.nl.partner[k]}).second) << "pair " << k << " listed twice";
    if (w.nl.bridged[k]) bridges_after.insert({w.nl.owner[k], w.nl.partner[k]});
  }
  EXPECT_EQ(listed, expected);
  EXPECT_EQ(bridges_after, bridges_before) << "bridges are carried over a build";

  // Order: block c holds exactly the pairs of owners [c kBlock, (c+1) kBlock), bridged ones first.
  const int kb = engine::NeighborList::kBlock, blocks = (n + kb - 1) / kb;
  ASSERT_EQ(static_cast<int>(w.nl.block_start.size()), blocks + 1);
  EXPECT_EQ(w.nl.block_start[0], 0);
  EXPECT_EQ(w.nl.block_start[blocks], static_cast<int>(w.nl.partner.size()));
  for (int c = 0; c < blocks; ++c) {
    int bridged_in_block = 0;
    for (int k = w.nl.block_start[c]; k < w.nl.block_start[c + 1]; ++k) {
      ASSERT_EQ(w.nl.owner[k] / kb, c) << "pair " << k;
      bridged_in_block += w.nl.bridged[k];
      if (k > w.nl.block_start[c]) {
        ASSERT_LE(w.nl.bridged[k], w.nl.bridged[k - 1]) << "block " << c << ": an open pair before a bridged one";
        if (w.nl.bridged[k] == w.nl.bridged[k - 1]) {
          ASSERT_LE(w.nl.owner[k - 1], w.nl.owner[k]) << "pair " << k;
        }
      }
    }
    EXPECT_GT(bridged_in_block, 0) << "block " << c;
  }
}

// A build that re-sorts the disks searches each cell as an index range; one that does not, cell item by cell
// item. On disks already in cell order both must give the same list, pair by pair, and the same term index,
// whose groups are each block's disks ordered by term count, then index (neighbor_list.h).
TEST(NeighborList, ReSortedSearchGivesTheItemByItemListAndTermIndex) {
  const double L = 45.0, shear_rate = 0.2, eps = 0.05, dt = 1e-3;
  World w(wetgran::testing::sheared_packing(L, 0.8, shear_rate, 5), L, shear_rate, eps, dt);
  w.run(1500);
  const double t = w.n * dt;
  ASSERT_TRUE(w.nl.build(w.p, w.box, t, true));  // the disks in cell order
  engine::NeighborList item_by_item = w.nl;
  engine::Particles same = w.p;
  ASSERT_TRUE(w.nl.build(w.p, w.box, t, true));           // index ranges (the re-sort is the identity)
  ASSERT_TRUE(item_by_item.build(same, w.box, t, false));  // items one by one
  ASSERT_EQ(w.p.x, same.x) << "a second re-sort of sorted disks keeps their order";
  ASSERT_GT(w.nl.bridge_count(), w.p.size() / 2);
  EXPECT_EQ(w.nl.owner, item_by_item.owner);
  EXPECT_EQ(w.nl.partner, item_by_item.partner);
  EXPECT_EQ(w.nl.bridged, item_by_item.bridged);
  EXPECT_EQ(w.nl.block_start, item_by_item.block_start);
  EXPECT_EQ(w.nl.incidence, item_by_item.incidence);
  EXPECT_EQ(w.nl.lost_bridges(), 0);

  const engine::NeighborList& nl = w.nl;
  const int n = w.p.size(), kb = engine::NeighborList::kBlock;
  std::vector<int> terms(n, 0);
  for (std::size_t k = 0; k < nl.partner.size(); ++k) {
    ++terms[nl.owner[k]];
    ++terms[nl.partner[k]];
  }
  std::set<int> widths;
  for (int c = 0; c * kb < n; ++c) {
    const int i0 = c * kb, i1 = std::min(n, i0 + kb);
    std::vector<int> expected(i1 - i0);
    for (int i = i0; i < i1; ++i) expected[i - i0] = i;
    std::stable_sort(expected.begin(), expected.end(), [&](int a, int b) { return terms[a] < terms[b]; });
    const std::vector<int> got(nl.term_disk.begin() + i0, nl.term_disk.begin() + i1);
    EXPECT_EQ(got, expected) << "block " << c;
    // The block's groups: runs of equal term counts, in that order.
    int d = i0;
    for (int g = nl.term_block_groups[c]; g < nl.term_block_groups[c + 1]; ++g) {
      for (int m = 0; m < nl.term_group_disks[g]; ++m, ++d) {
        ASSERT_EQ(terms[nl.term_disk[d]], nl.term_group_width[g]);
      }
      widths.insert(nl.term_group_width[g]);
    }
    EXPECT_EQ(d, i1) << "block " << c << ": its groups cover its disks";
  }
  EXPECT_GE(widths.size(), 4u) << "disks of several term counts";
  // Each disk's terms in ascending list position.
  for (int d = 0, at = 0; d < n; ++d) {
    const int i = nl.term_disk[d];
    for (int m = 0; m < terms[i]; ++m, ++at) {
      const int term = nl.incidence[at], k = term / 2;
      ASSERT_EQ(term % 2 ? nl.owner[k] : nl.partner[k], i) << "disk " << i;
      if (m > 0) {
        ASSERT_LT(nl.incidence[at - 1], term) << "disk " << i;
      }
    }
  }
}

TEST(NeighborList, BuildRefusesPositionsOutsideTheBoxAndKeepsTheList) {
  // A position the wrap could not bring back (a disk that moved more than L in one step, or NaN) must be
  // reported, never turned into a cell index; the last good list stays as it was.
  const double L = 20.0;
  World w(wetgran::testing::make_disks({{5.0, 5.0, 0, 0, false}, {5.9, 5.0, 0, 0, true}, {12.0, 12.0, 0, 0, false}}),
          L, 0.1, 0.05, 1e-3);
  const auto pairs = w.nl.partner.size();
  ASSERT_EQ(pairs, 1u);
  const std::int64_t builds = w.nl.builds();
  for (double bad : {-30.0, L, 1e300, std::nan(""), std::numeric_limits<double>::infinity()}) {
    engine::Particles p = w.p;
    p.x[2] = bad;
    EXPECT_FALSE(w.nl.build(p, w.box, 0.0, true)) << bad;
    EXPECT_EQ(w.nl.bad_disk(), 2) << bad;
    EXPECT_EQ(w.nl.partner.size(), pairs);
    p = w.p;
    p.y[0] = bad;
    EXPECT_FALSE(w.nl.build(p, w.box, 0.0, false)) << bad;
    EXPECT_EQ(w.nl.bad_disk(), 0) << bad;
  }
  EXPECT_EQ(w.nl.builds(), builds);
  EXPECT_TRUE(w.nl.build(w.p, w.box, 0.0, false));
  EXPECT_EQ(w.nl.bad_disk(), -1);
}

TEST(NeighborList, DynamicsReportsADiskThatLeftTheBox) {
  World w(wetgran::testing::make_disks({{5.0, 5.0, 0, 0, false}, {12.0, 12.0, 0, 0, false}}), 20.0, 0.1, 0.05, 1e-3);
  w.p.vx[1] = 1e9;  // 1e6 D in one step: far beyond one box length
  const auto rep = w.dyn.step(w.p, 1);
  EXPECT_NE(rep.failure.find("outside the box"), std::string::npos) << rep.failure;
}

TEST(NeighborList, LargestDisplacementIsTheScalarMaximumOverAnyRangeAndKeepsNonFiniteValues) {
  // max_displacement2 against the definition, disk by disk (u in the sheared frame since the build, uy to its
  // nearest periodic copy): over ranges of every length and start (the vector loop's tail), with disks moved
  // across the box's y boundary and a sheared offset; a NaN position gives NaN, an infinite one +inf.
  const double L = 45.0, shear_rate = 0.2, dt = 1e-3;
  World w(wetgran::testing::sheared_packing(L, 0.8, shear_rate, 3), L, shear_rate, 0.05, dt);
  w.run(300);
  const int n = w.p.size();
  const double t = w.n * dt;
  engine::Random rng(11);
  engine::Particles moved = w.p;
  const engine::Particles at_build = [&] {
    engine::Particles q = w.p;
    w.nl.build(q, w.box, t, false);
    return q;
  }();
  for (int i = 0; i < n; ++i) {
    moved.x[i] = at_build.x[i] + 0.1 * (rng.uniform() - 0.5);
    moved.y[i] = std::fmod(at_build.y[i] + 0.1 * (rng.uniform() - 0.5) + L, L);  // some cross y = 0 or L
  }
  const double t_later = t + 50 * dt, shear_dt = w.box.strain_since(t, 0.0, t_later);
  const auto expected_u2 = [&](int i) {
    const double ux = moved.x[i] - at_build.x[i];
    const double uy = w.box.wrap_periodic(moved.y[i] - at_build.y[i] - shear_dt * (at_build.x[i] - 0.5 * L));
    return ux * ux + uy * uy;
  };
  for (int begin : {0, 3, 250}) {
    for (int len = 0; len <= 21; ++len) {
      double expected = 0.0;
      for (int i = begin; i < begin + len; ++i) expected = std::max(expected, expected_u2(i));
      EXPECT_EQ(w.nl.max_displacement2(moved, w.box, t_later, begin, begin + len), expected)
          << "disks [" << begin << ", " << begin + len << ")";
    }
  }
  EXPECT_GT(w.nl.max_displacement2(moved, w.box, t_later, 0, n), 0.0);
  for (int bad : {0, 6, 7, 8, 20}) {
    engine::Particles q = moved;
    q.y[bad] = std::nan("");
    EXPECT_TRUE(std::isnan(w.nl.max_displacement2(q, w.box, t_later, 0, 21))) << "NaN at disk " << bad;
    q.y[bad] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(w.nl.max_displacement2(q, w.box, t_later, 0, 21), std::numeric_limits<double>::infinity())
        << "inf at disk " << bad;
  }
}
