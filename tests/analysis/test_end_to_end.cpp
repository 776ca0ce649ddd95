// End to end on the real engine: short wgsim runs at three shear rates, digested from their result JSON
// and fitted. Small and short (L = 10, strain 2: about a second in all); the physics check is only the
// sign of the arrest stress, which such runs already show.
//
// The filter is "amplitude" (the default, given explicitly here). In a box of L = 10 the central stripes
// hold ~10 disks, and the literal "local" test (|u_k - w_k| <= 0.3 |w_k| with |w_4| = gd L/20) rejects
// nearly every snapshot of such runs (measured: 0-1 of 20 per run), so it would leave nothing to fit.
// docs/analysis.md has the numbers at L = 20 too.
#include <gtest/gtest.h>

#include <future>
#include <nlohmann/json.hpp>
#include <vector>

#include "wetgran/analysis.h"
#include "wetgran/engine.h"
#include "wetgran/run/run_result.h"

namespace wa = wetgran::analysis;

TEST(EndToEnd, ShortEngineRunsFitToAPositiveArrestStress) {
  std::vector<wetgran::RunSpec> specs;
  for (double gd : {0.05, 0.1, 0.2})
    for (std::uint64_t seed : {1, 2}) {
      wetgran::RunSpec s;
      s.phi = 0.78;
      s.eps = 0.05;
      s.L = 10;
      s.shear_rate = gd;
      s.seed = seed;
      s.strain = 2;
      s.strain_skip = 0.5;
      s.snapshots = 20;
      s.frame = false;
      specs.push_back(s);
    }
  // Two at a time: the runs are independent and the engine is single-threaded.
  std::vector<nlohmann::json> results(specs.size());
  for (std::size_t i = 0; i < specs.size(); i += 2) {
    auto second =
        std::async(std::launch::async, [&, i] { return wetgran::to_json(wetgran::run_simulation(specs[i + 1])); });
    results[i] = wetgran::to_json(wetgran::run_simulation(specs[i]));
    results[i + 1] = second.get();
  }

  for (const wa::FilterOptions& filter : {wa::FilterOptions{wa::FilterMode::Amplitude, 0.3, false},
                                          wa::FilterOptions{wa::FilterMode::Amplitude, 0.3, true}}) {
    std::vector<wa::RunDigest> digests;
    for (std::size_t i = 0; i < results.size(); ++i) {
      ASSERT_EQ(results[i]["status"], "ok") << results[i].value("error", "");
      digests.push_back(wa::digest_run(results[i], filter, "run" + std::to_string(i)));
      EXPECT_EQ(digests.back().snapshots(), filter.use_window ? 19 : 20) << i;  // the first has no window
    }
    wa::FitOptions opt;
    opt.filter = filter;
    nlohmann::json doc;
    ASSERT_NO_THROW(doc = wa::to_json(wa::fit_point(digests, opt))) << wa::to_json(digests[0]).dump();
    EXPECT_GT(doc["sigma_a"].get<double>(), 0) << doc["components"]["xy"].dump();
    EXPECT_TRUE(doc["theory"]["defined"].get<bool>());
    EXPECT_GT(doc["theory"]["nu_measured"].get<double>(), 0);
    EXPECT_GT(doc["error_vs_cpu"]["cpu_seconds_spent"].get<double>(), 0);
    std::cout << "[ e2e " << wa::profile_source(filter) << " ] sigma_a = " << doc["sigma_a"] << " +- "
              << doc["sigma_a_err"] << ", ratio_na = " << doc["theory"]["ratio_na"] << ", nu measured "
              << doc["theory"]["nu_measured"] << " vs " << doc["theory"]["nu"]
              << ", band p = " << doc["shear_band_probability"] << ", snapshots " << doc["snapshots"] << "\n";
  }
}
