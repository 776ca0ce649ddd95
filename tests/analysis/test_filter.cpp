// Uniform-shear filter on hand-made profiles, inside and outside +-30 %, in both modes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "synthetic.h"
#include "wetgran/analysis/filter.h"
#include "wetgran/run/run_spec.h"

namespace wa = wetgran::analysis;

namespace {

constexpr double kFig3Rate = 0.02, kFig3L = 20;  // the paper's Fig. 3 case
const wa::FilterOptions kLocal{wa::FilterMode::Local, 0.3, false};
const wa::FilterOptions kAmplitude{wa::FilterMode::Amplitude, 0.3, false};

std::vector<double> vec(const synth::Profile& p) { return {p.begin(), p.end()}; }

// The ideal profile with stripe k shifted by `delta` (D/tau).
std::vector<double> shifted(int k, double delta) {
  auto p = synth::ideal_profile(kFig3Rate, kFig3L);
  p[static_cast<std::size_t>(k)] += delta;
  return vec(p);
}

double w(int k) { return kFig3Rate * ((k + 0.5) * kFig3L / 10 - kFig3L / 2); }  // ideal stripe velocity (docs/analysis.md)
constexpr double kAmp = kFig3Rate * kFig3L / 2;

}  // namespace

TEST(Filter, IdealProfileIsAcceptedInBothModes) {
  const auto p = vec(synth::ideal_profile(kFig3Rate, kFig3L));
  EXPECT_TRUE(wa::accept_profile(p, kFig3Rate, kFig3L, kLocal));
  EXPECT_TRUE(wa::accept_profile(p, kFig3Rate, kFig3L, kAmplitude));
}

TEST(Filter, IdealStripeVelocityIsTheLinearProfileAtStripeCentres) {
  for (int k = 0; k < 10; ++k) EXPECT_DOUBLE_EQ(wa::ideal_stripe_velocity(k, kFig3Rate, kFig3L), w(k)) << k;
  EXPECT_DOUBLE_EQ(w(4), -kFig3Rate * kFig3L / 20);  // the central stripes sit at +-gd L/20
}

TEST(Filter, LocalModeOuterStripeAtTheThreshold) {
  for (int sign : {-1, 1}) {
    EXPECT_TRUE(wa::accept_profile(shifted(0, sign * 0.29 * std::abs(w(0))), kFig3Rate, kFig3L, kLocal)) << sign;
    EXPECT_FALSE(wa::accept_profile(shifted(0, sign * 0.31 * std::abs(w(0))), kFig3Rate, kFig3L, kLocal)) << sign;
    EXPECT_TRUE(wa::accept_profile(shifted(9, sign * 0.29 * std::abs(w(9))), kFig3Rate, kFig3L, kLocal)) << sign;
    EXPECT_FALSE(wa::accept_profile(shifted(9, sign * 0.31 * std::abs(w(9))), kFig3Rate, kFig3L, kLocal)) << sign;
  }
}

// Literal reading: the central stripes are judged against their own small |w_k| = gd L/20.
TEST(Filter, LocalModeCentralStripesUseTheirOwnSmallScale) {
  for (int k : {4, 5}) {
    EXPECT_TRUE(wa::accept_profile(shifted(k, 0.29 * std::abs(w(k))), kFig3Rate, kFig3L, kLocal)) << k;
    EXPECT_FALSE(wa::accept_profile(shifted(k, 0.31 * std::abs(w(k))), kFig3Rate, kFig3L, kLocal)) << k;
    // 0.05 gd L/2 is 45 % of |w_4|: rejected locally although it is a tiny amplitude deviation.
    EXPECT_FALSE(wa::accept_profile(shifted(k, 0.05 * kAmp), kFig3Rate, kFig3L, kLocal)) << k;
    EXPECT_TRUE(wa::accept_profile(shifted(k, 0.05 * kAmp), kFig3Rate, kFig3L, kAmplitude)) << k;
  }
}

TEST(Filter, AmplitudeModeUsesOneScaleForAllStripes) {
  for (int k : {0, 4, 5, 9}) {
    EXPECT_TRUE(wa::accept_profile(shifted(k, 0.29 * kAmp), kFig3Rate, kFig3L, kAmplitude)) << k;
    EXPECT_FALSE(wa::accept_profile(shifted(k, -0.31 * kAmp), kFig3Rate, kFig3L, kAmplitude)) << k;
  }
  // 0.29 gd L/2 at the outer stripe is 32 % of |w_0| = 0.45 gd L: local mode rejects it.
  EXPECT_FALSE(wa::accept_profile(shifted(0, 0.29 * kAmp), kFig3Rate, kFig3L, kLocal));
  EXPECT_TRUE(wa::accept_profile(shifted(0, 0.2 * kAmp), kFig3Rate, kFig3L, kLocal));  // 22 % of |w_0|
}

TEST(Filter, ShearBandIsRejectedInBothModes) {
  const auto band = vec(synth::banded_profile(kFig3Rate, kFig3L));
  EXPECT_FALSE(wa::accept_profile(band, kFig3Rate, kFig3L, kLocal));
  EXPECT_FALSE(wa::accept_profile(band, kFig3Rate, kFig3L, kAmplitude));
}

TEST(Filter, ThresholdIsAParameter) {
  const auto p = shifted(0, 0.4 * std::abs(w(0)));
  EXPECT_FALSE(wa::accept_profile(p, kFig3Rate, kFig3L, kLocal));
  wa::FilterOptions loose = kLocal;
  loose.threshold = 0.5;
  EXPECT_TRUE(wa::accept_profile(p, kFig3Rate, kFig3L, loose));
  EXPECT_NEAR(wa::profile_deviation(p, kFig3Rate, kFig3L, wa::FilterMode::Local), 0.4, 1e-12);
  EXPECT_NEAR(wa::profile_deviation(p, kFig3Rate, kFig3L, wa::FilterMode::Amplitude), 0.4 * 0.9, 1e-12);
}

TEST(Filter, NonFiniteVelocityIsRejectedAndWrongLengthThrows) {
  auto p = vec(synth::ideal_profile(kFig3Rate, kFig3L));
  p[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(wa::accept_profile(p, kFig3Rate, kFig3L, kLocal));
  EXPECT_FALSE(wa::accept_profile(p, kFig3Rate, kFig3L, kAmplitude));
  EXPECT_THROW(wa::accept_profile(std::vector<double>(9, 0.0), kFig3Rate, kFig3L, kLocal), std::invalid_argument);
}

TEST(Filter, UnshearedBoxHasNoScale) {
  EXPECT_TRUE(wa::accept_profile(std::vector<double>(10, 0.0), 0.0, kFig3L, kLocal));
  auto p = std::vector<double>(10, 0.0);
  p[0] = 1e-3;
  EXPECT_FALSE(wa::accept_profile(p, 0.0, kFig3L, kLocal));
  EXPECT_FALSE(wa::accept_profile(p, 0.0, kFig3L, kAmplitude));
}

TEST(Filter, ModeNamesRoundTripAndBadNamesNameTheField) {
  EXPECT_EQ(wa::filter_mode_from_string("local"), wa::FilterMode::Local);
  EXPECT_EQ(wa::filter_mode_from_string("amplitude"), wa::FilterMode::Amplitude);
  EXPECT_EQ(wa::to_string(wa::FilterMode::Amplitude), "amplitude");
  try {
    wa::filter_mode_from_string("Local ");
    FAIL() << "accepted a bad mode";
  } catch (const wetgran::ValidationError& e) {
    EXPECT_EQ(e.field(), "filter");
  }
  wa::FilterOptions bad = kLocal;
  bad.threshold = 0;
  EXPECT_THROW(wa::validate(bad), wetgran::ValidationError);
}

TEST(Filter, OptionsRoundTripThroughJson) {
  const wa::FilterOptions opt{wa::FilterMode::Amplitude, 0.25, true};
  EXPECT_EQ(wa::filter_options_from_json(wa::to_json(opt)), opt);
  EXPECT_EQ(wa::to_json(opt)["profiles"], "window");
}

// amplitude by default (the calibration of docs/analysis.md), local selectable.
TEST(Filter, DefaultIsTheCalibratedAmplitudeReading) {
  EXPECT_EQ(wa::FilterOptions{}.mode, wa::FilterMode::Amplitude);
  EXPECT_EQ(wa::FilterOptions{}.threshold, 0.3);
  EXPECT_FALSE(wa::FilterOptions{}.use_window);
}
