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

constexpr double kGd = 0.02, kL = 20;  // the paper's Fig. 3 case
const wa::FilterOptions kLocal{wa::FilterMode::Local, 0.3, false};
const wa::FilterOptions kAmplitude{wa::FilterMode::Amplitude, 0.3, false};

std::vector<double> vec(const synth::Profile& p) { return {p.begin(), p.end()}; }

// The ideal profile with stripe k shifted by `delta` (D/tau).
std::vector<double> shifted(int k, double delta) {
  auto p = synth::ideal_profile(kGd, kL);
  p[static_cast<std::size_t>(k)] += delta;
  return vec(p);
}

double w(int k) { return kGd * ((k + 0.5) * kL / 10 - kL / 2); }  // ideal stripe velocity (docs/analysis.md)
constexpr double kAmp = kGd * kL / 2;

}  // namespace

TEST(Filter, IdealProfileIsAcceptedInBothModes) {
  const auto p = vec(synth::ideal_profile(kGd, kL));
  EXPECT_TRUE(wa::accept_profile(p, kGd, kL, kLocal));
  EXPECT_TRUE(wa::accept_profile(p, kGd, kL, kAmplitude));
}

TEST(Filter, IdealStripeVelocityIsTheLinearProfileAtStripeCentres) {
  for (int k = 0; k < 10; ++k) EXPECT_DOUBLE_EQ(wa::ideal_stripe_velocity(k, kGd, kL), w(k)) << k;
  EXPECT_DOUBLE_EQ(w(4), -kGd * kL / 20);  // the central stripes sit at +-gd L/20
}

TEST(Filter, LocalModeOuterStripeAtTheThreshold) {
  for (int sign : {-1, 1}) {
    EXPECT_TRUE(wa::accept_profile(shifted(0, sign * 0.29 * std::abs(w(0))), kGd, kL, kLocal)) << sign;
    EXPECT_FALSE(wa::accept_profile(shifted(0, sign * 0.31 * std::abs(w(0))), kGd, kL, kLocal)) << sign;
    EXPECT_TRUE(wa::accept_profile(shifted(9, sign * 0.29 * std::abs(w(9))), kGd, kL, kLocal)) << sign;
    EXPECT_FALSE(wa::accept_profile(shifted(9, sign * 0.31 * std::abs(w(9))), kGd, kL, kLocal)) << sign;
  }
}

// Literal reading: the central stripes are judged against their own small |w_k| = gd L/20.
TEST(Filter, LocalModeCentralStripesUseTheirOwnSmallScale) {
  for (int k : {4, 5}) {
    EXPECT_TRUE(wa::accept_profile(shifted(k, 0.29 * std::abs(w(k))), kGd, kL, kLocal)) << k;
    EXPECT_FALSE(wa::accept_profile(shifted(k, 0.31 * std::abs(w(k))), kGd, kL, kLocal)) << k;
    // 0.05 gd L/2 is 45 % of |w_4|: rejected locally although it is a tiny amplitude deviation.
    EXPECT_FALSE(wa::accept_profile(shifted(k, 0.05 * kAmp), kGd, kL, kLocal)) << k;
    EXPECT_TRUE(wa::accept_profile(shifted(k, 0.05 * kAmp), kGd, kL, kAmplitude)) << k;
  }
}

TEST(Filter, AmplitudeModeUsesOneScaleForAllStripes) {
  for (int k : {0, 4, 5, 9}) {
    EXPECT_TRUE(wa::accept_profile(shifted(k, 0.29 * kAmp), kGd, kL, kAmplitude)) << k;
    EXPECT_FALSE(wa::accept_profile(shifted(k, -0.31 * kAmp), kGd, kL, kAmplitude)) << k;
  }
  // 0.29 gd L/2 at the outer stripe is 32 % of |w_0| = 0.45 gd L: local mode rejects it.
  EXPECT_FALSE(wa::accept_profile(shifted(0, 0.29 * kAmp), kGd, kL, kLocal));
  EXPECT_TRUE(wa::accept_profile(shifted(0, 0.2 * kAmp), kGd, kL, kLocal));  // 22 % of |w_0|
}

TEST(Filter, ShearBandIsRejectedInBothModes) {
  const auto band = vec(synth::banded_profile(kGd, kL));
  EXPECT_FALSE(wa::accept_profile(band, kGd, kL, kLocal));
  EXPECT_FALSE(wa::accept_profile(band, kGd, kL, kAmplitude));
}

TEST(Filter, ThresholdIsAParameter) {
  const auto p = shifted(0, 0.4 * std::abs(w(0)));
  EXPECT_FALSE(wa::accept_profile(p, kGd, kL, kLocal));
  wa::FilterOptions loose = kLocal;
  loose.threshold = 0.5;
  EXPECT_TRUE(wa::accept_profile(p, kGd, kL, loose));
  EXPECT_NEAR(wa::profile_deviation(p, kGd, kL, wa::FilterMode::Local), 0.4, 1e-12);
  EXPECT_NEAR(wa::profile_deviation(p, kGd, kL, wa::FilterMode::Amplitude), 0.4 * 0.9, 1e-12);
}

TEST(Filter, NonFiniteVelocityIsRejectedAndWrongLengthThrows) {
  auto p = vec(synth::ideal_profile(kGd, kL));
  p[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(wa::accept_profile(p, kGd, kL, kLocal));
  EXPECT_FALSE(wa::accept_profile(p, kGd, kL, kAmplitude));
  EXPECT_THROW(wa::accept_profile(std::vector<double>(9, 0.0), kGd, kL, kLocal), std::invalid_argument);
}

TEST(Filter, UnshearedBoxHasNoScale) {
  EXPECT_TRUE(wa::accept_profile(std::vector<double>(10, 0.0), 0.0, kL, kLocal));
  auto p = std::vector<double>(10, 0.0);
  p[0] = 1e-3;
  EXPECT_FALSE(wa::accept_profile(p, 0.0, kL, kLocal));
  EXPECT_FALSE(wa::accept_profile(p, 0.0, kL, kAmplitude));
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
