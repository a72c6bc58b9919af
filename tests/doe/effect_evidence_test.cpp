// Evidence for a missing effect (issue 16) on synthetic data with a known truth: a small
// "simulator" gives the calibrated set's response and each candidate's change, the measured data
// are the truth plus fixed noise, and weigh_evidence must recover what was hidden.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cstdio>
#include <memory>

#include "doe/effect_evidence.hpp"

namespace soilcal::doe {
namespace {

const std::vector<double> kStress_kPa = {50, 100, 200, 300};  // observables 1-4; 0 is the AoR
constexpr double kSpecimenSd_kPa = 1.5, kSeedSd_kPa = 1.0, kAorSpecimenSd_deg = 2.0, kAorSeedSd_deg = 1.5;
constexpr int kSpecimens = 3, kSeeds = 3;

/// The calibrated set: tau = 5 kPa + 0.6 sigma, AoR 36 deg.
std::vector<double> base_response() {
  std::vector<double> y{36.0};
  for (double s : kStress_kPa) y.push_back(5.0 + 0.6 * s);
  return y;
}

/// A candidate's change of [AoR, tau(50..300)] at parameter value v.
using Change = std::function<std::vector<double>(double v)>;

struct Candidate {
  std::string name;
  std::vector<double> values;
  std::size_t base_index;
  Change change;
};

Candidate bonds() {  // a cohesion, slightly nonlinear in the bond strength, little AoR
  return {"bonds", {0, 100, 200}, 0, [](double v) {
            const double c = 0.08 * v + 1e-4 * v * v;
            return std::vector<double>{0.01 * v, c, c, c, c};
          }};
}
Candidate sliding() {  // a friction slope
  return {"sliding_friction", {0.3, 0.5, 0.7}, 1, [](double v) {
            std::vector<double> d{10 * (v - 0.5)};
            for (double s : kStress_kPa) d.push_back(0.6 * s * (v - 0.5));
            return d;
          }};
}
Candidate surface_energy() {  // mostly the AoR
  return {"surface_energy", {0, 5, 10}, 0, [](double v) {
            const double c = 0.2 * v;
            return std::vector<double>{1.5 * v, c, c, c, c};
          }};
}
Candidate rolling() {  // AoR strongly, the slope weakly
  return {"rolling_friction", {0.05, 0.1, 0.2}, 1, [](double v) {
            std::vector<double> d{40 * (v - 0.1)};
            for (double s : kStress_kPa) d.push_back(0.3 * s * (v - 0.1));
            return d;
          }};
}
std::vector<Candidate> catalogue() { return {bonds(), sliding(), surface_energy(), rolling()}; }

CandidateSignature signature(const Candidate& c, double se = 0.3) {
  CandidateSignature s{c.name, c.name + "_value", false, c.values, c.base_index, {}, {}, 4, {}};
  const auto base = base_response();
  for (double v : c.values) {
    const auto d = c.change(v);
    std::vector<double> mean;
    for (std::size_t i = 0; i < d.size(); ++i) mean.push_back(base[i] + d[i]);
    s.mean.push_back(mean);
    s.standard_error.emplace_back(d.size(), se);
  }
  return s;
}
std::vector<CandidateSignature> signatures(const std::vector<Candidate>& cs) {
  std::vector<CandidateSignature> out;
  for (const auto& c : cs) out.push_back(signature(c));
  return out;
}

/// Measured = calibrated + hidden change + fixed noise (in units of each mean's SE).
std::vector<Observable> measured(const std::vector<double>& hidden_change) {
  const std::vector<double> noise = {0.4, -0.6, 0.3, -0.2, 0.5};
  const auto base = base_response();
  std::vector<Observable> out;
  for (std::size_t i = 0; i < base.size(); ++i) {
    const bool aor = i == 0;
    const double sd = aor ? kAorSpecimenSd_deg : kSpecimenSd_kPa;
    Observable o{aor ? "aor" : "direct_shear",
                 aor ? 0.0 : kStress_kPa[i - 1],
                 {base[i] + hidden_change[i] + noise[i] * sd / std::sqrt(kSpecimens), sd, kSpecimens},
                 {base[i], aor ? kAorSeedSd_deg : kSeedSd_kPa, kSeeds}};
    out.push_back(o);
  }
  return out;
}

/// n replicates ~ N(mean, sd^2) (GSL).
std::vector<double> draw(gsl_rng* rng, double mean, double sd, int n) {
  std::vector<double> x;
  for (int k = 0; k < n; ++k) x.push_back(mean + gsl_ran_gaussian(rng, sd));
  return x;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(EffectEvidence, AiccFormulaIsPinned) {
  // Burnham & Anderson 2002, Sec. 2.4: -2 lnL + 2k + 2k(k+1)/(n-k-1).
  EXPECT_DOUBLE_EQ(aicc(-10.0, 0, 5), 20.0);
  EXPECT_NEAR(aicc(-10.0, 1, 5), 20.0 + 2.0 + 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(aicc(-10.0, 2, 6), 20.0 + 4.0 + 12.0 / 3.0, 1e-12);
  EXPECT_THROW(aicc(-10.0, 1, 2), std::invalid_argument);
  // The base model's log-likelihood with sigma = 1 (sd 2 over 4 specimens, one seed), r = 1, -2,
  // 0.5. Gaussian: lnL = -1/2 sum r^2 - n/2 ln(2 pi). Student t with nu = 3 df: per observable
  // ln Gamma(2) - ln Gamma(3/2) - 1/2 ln(3 pi) - 2 ln(1 + r^2/3), Gamma(3/2) = sqrt(pi)/2.
  std::vector<Observable> obs;
  for (double r : {1.0, -2.0, 0.5})
    obs.push_back({"direct_shear", 100.0 + obs.size(), {10.0 + r, 2.0, 4}, {10.0, 0.0, 1}});
  EvidenceOptions opt;
  opt.bootstrap_replicates = 0;
  opt.likelihood = ResidualLikelihood::gaussian;
  const EvidenceReport gauss = weigh_evidence(obs, {}, opt);
  const double ll = -0.5 * (1.0 + 4.0 + 0.25) - 1.5 * std::log(2.0 * M_PI);
  EXPECT_NEAR(gauss.base_log_likelihood, ll, 1e-12);
  EXPECT_NEAR(gauss.base_aicc, -2.0 * ll, 1e-12);
  opt.likelihood = ResidualLikelihood::student_t;
  const EvidenceReport t = weigh_evidence(obs, {}, opt);
  double ll_t = 0;
  for (double r : {1.0, -2.0, 0.5})
    ll_t += -std::log(std::sqrt(M_PI) / 2) - 0.5 * std::log(3 * M_PI) - 2 * std::log(1 + r * r / 3);
  EXPECT_NEAR(t.base_log_likelihood, ll_t, 1e-12);
  EXPECT_NEAR(t.base_aicc, -2.0 * ll_t, 1e-12);
}

TEST(EffectEvidence, OneLevelTestKeepsItsWelchP) {
  // chi2(1) quantile of p mapped back by chi2(1) is p again: a one-level test's p is its Welch p.
  const ResidualCheck rc = check_residual({{"aor", 0, {40.0, 2.0, 3}, {36.0, 1.5, 3}}});
  EXPECT_NEAR(rc.tests.at(0).p, rc.observables.at(0).p, 1e-9);
  EXPECT_NEAR(rc.joint_p, rc.observables.at(0).p, 1e-9);
  EXPECT_GT(rc.observables.at(0).p, 0.01);
  EXPECT_LT(rc.observables.at(0).p, 0.1);
}

TEST(EffectEvidence, APooledSdCarriesItsDegreesOfFreedom) {
  // Two specimens and two seeds, residual 10 with SE 2 (sd 2 each side): Welch-Satterthwaite
  // df = (2 + 2)^2 / (2^2/df_m + 2^2/df_s) is 2 with each sd's own df (1) and 16 when each sd
  // was pooled over levels with 8 df. The t is the same, the p much smaller.
  const Observable own{"direct_shear", 100, {10.0, 2.0, 2}, {0.0, 2.0, 2}};
  const Observable pooled{"direct_shear", 100, {10.0, 2.0, 2, 8}, {0.0, 2.0, 2, 8}};
  const TTestResult a = residual_t_test(own), b = residual_t_test(pooled);
  EXPECT_NEAR(a.t, 5.0, 1e-12);
  EXPECT_NEAR(b.t, 5.0, 1e-12);
  EXPECT_NEAR(a.df, 2.0, 1e-12);
  EXPECT_NEAR(b.df, 16.0, 1e-12);
  EXPECT_GT(a.p, 0.03);  // t(2): 0.038
  EXPECT_LT(b.p, 2e-4);  // t(16): 1.3e-4
  EXPECT_DOUBLE_EQ(sd_df(pooled.measured), 8.0);
  EXPECT_DOUBLE_EQ(sd_df(own.measured), 1.0);
}

TEST(EffectEvidence, StrongDistinctEffectIsIdentifiedWithItsValue) {
  const double hidden = 150;
  const EvidenceReport r = weigh_evidence(measured(bonds().change(hidden)), signatures(catalogue()));
  ASSERT_EQ(r.outcome, EvidenceOutcome::identified) << r.reason;
  ASSERT_EQ(r.winner, 0);
  const auto& w = r.candidates.front();
  EXPECT_EQ(w.name, "bonds");
  EXPECT_NEAR(w.value, hidden, 0.25 * hidden);
  EXPECT_FALSE(w.at_bound);
  EXPECT_GE(r.candidates[1].delta_aicc, 6.0);
  EXPECT_GT(w.explained_fraction, 0.9);
  EXPECT_LT(w.explained_interval.low, w.explained_fraction + 1e-9);
  EXPECT_GT(w.explained_interval.high, w.explained_interval.low);
  EXPECT_LE(w.value_interval.low, hidden);
  EXPECT_GE(w.value_interval.high, hidden);
  EXPECT_GT(r.winner_margin.low, 0.0);
  EXPECT_LT(w.likelihood_ratio_p, 1e-6);
  EXPECT_GT(w.selection_frequency, 0.9);
}

TEST(EffectEvidence, NothingHiddenIsNothingToAdd) {
  const EvidenceReport r = weigh_evidence(measured(std::vector<double>(5, 0.0)), signatures(catalogue()));
  EXPECT_FALSE(r.residual.significant);
  EXPECT_EQ(r.outcome, EvidenceOutcome::nothing_to_add) << r.reason;
  EXPECT_TRUE(r.residual.failed_tests.empty());
}

TEST(EffectEvidence, LookAlikeCandidatesAreUndeterminedAndSeparatedWhereTheyDiffer) {
  Candidate twin = bonds();  // the same cohesion but 12 % more of it at 300 kPa
  twin.name = "bonds_twin";
  twin.change = [](double v) {
    auto d = bonds().change(v);
    d[4] *= 1.12;
    return d;
  };
  const EvidenceReport r = weigh_evidence(measured(bonds().change(150)), signatures({bonds(), twin, sliding()}));
  ASSERT_EQ(r.outcome, EvidenceOutcome::undetermined) << r.reason;
  EXPECT_TRUE(contains(r.contenders, "bonds"));
  EXPECT_TRUE(contains(r.contenders, "bonds_twin"));
  EXPECT_FALSE(contains(r.contenders, "sliding_friction"));
  ASSERT_EQ(r.separations.size(), 1u);
  EXPECT_EQ(r.separations[0].a, "bonds");
  EXPECT_EQ(r.separations[0].b, "bonds_twin");
  const SeparationPoint& p = r.separations[0].points.front();
  EXPECT_EQ(p.test, "direct_shear");
  EXPECT_DOUBLE_EQ(p.normal_stress_kPa, 300.0);
  EXPECT_TRUE(p.reachable);
  EXPECT_GT(p.replicates_for_power, kSpecimens);  // today's 3 do not separate them
}

TEST(EffectEvidence, ExtraStressesInsideTheRangeOnly) {
  EvidenceOptions opt;
  opt.separation.extra_normal_stresses_kPa = {250};
  Candidate twin = bonds();
  twin.name = "bonds_twin";
  twin.change = [](double v) {
    auto d = bonds().change(v);
    d[4] *= 1.12;
    return d;
  };
  const auto obs = measured(bonds().change(150));
  const EvidenceReport r = weigh_evidence(obs, signatures({bonds(), twin}), opt);
  ASSERT_EQ(r.outcome, EvidenceOutcome::undetermined) << r.reason;
  ASSERT_FALSE(r.separations.empty());
  const auto& points = r.separations[0].points;
  const auto extra = std::find_if(points.begin(), points.end(), [](const auto& p) { return !p.measured; });
  ASSERT_NE(extra, points.end());
  EXPECT_DOUBLE_EQ(extra->normal_stress_kPa, 250.0);
  EXPECT_LT(extra->z, points.front().z);  // between 200 and 300 kPa: less than at 300
  opt.separation.extra_normal_stresses_kPa = {400};
  EXPECT_THROW(weigh_evidence(obs, signatures({bonds(), twin}), opt), std::invalid_argument);
}

TEST(EffectEvidence, ACandidateAtItsBoundDoesNotWin) {
  // Hidden friction 0.9, beyond the simulated 0.3-0.7: the fit stops at 0.7.
  const EvidenceReport r = weigh_evidence(measured(sliding().change(0.9)), signatures(catalogue()));
  EXPECT_NE(r.outcome, EvidenceOutcome::identified) << r.reason;
  const auto s = std::find_if(r.candidates.begin(), r.candidates.end(),
                              [](const auto& c) { return c.name == "sliding_friction"; });
  ASSERT_NE(s, r.candidates.end());
  EXPECT_TRUE(s->at_bound);
  EXPECT_NEAR(s->value, 0.7, 1e-3);
  EXPECT_TRUE(contains(r.contenders, "sliding_friction"));
  EXPECT_NE(r.reason.find("extend"), std::string::npos) << r.reason;
}

TEST(EffectEvidence, WrongAorAloneIsASignificantResidual) {
  auto obs = measured(std::vector<double>(5, 0.0));
  obs[0].measured.mean = 46.0;  // 10 deg above the calibrated set, sd 2 over 3 specimens
  const ResidualCheck rc = check_residual(obs);
  EXPECT_TRUE(rc.significant);
  ASSERT_EQ(rc.failed_tests, std::vector<std::string>{"aor"});
  ASSERT_EQ(rc.tests.size(), 2u);
  EXPECT_FALSE(rc.tests[1].significant);  // direct shear is fine
  EXPECT_TRUE(rc.observables[0].significant);
  const EvidenceReport r = weigh_evidence(obs, signatures(catalogue()));
  EXPECT_NE(r.outcome, EvidenceOutcome::nothing_to_add) << r.reason;
  EXPECT_NE(r.reason.find("aor"), std::string::npos) << r.reason;
}

TEST(EffectEvidence, WeakEffectIsUndeterminedWithTheHiddenOneAmongTheContenders) {
  // Bonds at 30 add ~2.5 kPa, 2.4 residual SE: the data cannot tell a cohesion from a slope.
  const EvidenceReport r = weigh_evidence(measured(bonds().change(30)), signatures(catalogue()));
  ASSERT_TRUE(r.residual.significant);
  ASSERT_EQ(r.outcome, EvidenceOutcome::undetermined) << r.reason;
  EXPECT_TRUE(contains(r.contenders, "bonds"));
  EXPECT_FALSE(contains(r.contenders, "surface_energy"));
  // Cohesion against either slope differs most at the lowest stress.
  ASSERT_EQ(r.separations.size(), r.contenders.size() - 1);
  for (const auto& s : r.separations) EXPECT_DOUBLE_EQ(s.points.front().normal_stress_kPa, 50.0) << s.b;
}

TEST(EffectEvidence, SeparationPicksTheTestWhereContendersDiffer) {
  // Rolling and sliding friction both add a slope to the envelope; only the AoR tells them apart.
  const EvidenceReport r = weigh_evidence(measured(rolling().change(0.15)), signatures(catalogue()));
  ASSERT_EQ(r.outcome, EvidenceOutcome::undetermined) << r.reason;
  EXPECT_TRUE(contains(r.contenders, "rolling_friction"));
  EXPECT_TRUE(contains(r.contenders, "sliding_friction"));
  ASSERT_EQ(r.separations.size(), 1u);
  const SeparationPoint& p = r.separations[0].points.front();
  EXPECT_EQ(p.test, "aor");
  EXPECT_TRUE(p.reachable);
  EXPECT_GT(p.replicates_for_power, kSpecimens);
}

TEST(EffectEvidence, SignificantResidualNoCandidateFitsIsUnexplained) {
  // A zigzag over the normal stresses: no candidate's monotone signature makes it.
  const EvidenceReport r = weigh_evidence(measured({0, 6, -6, 6, -6}), signatures(catalogue()));
  EXPECT_TRUE(r.residual.significant);
  EXPECT_EQ(r.outcome, EvidenceOutcome::unexplained) << r.reason;
  for (const auto& c : r.candidates) {
    EXPECT_FALSE(c.explains) << c.name;
    EXPECT_TRUE(c.ruled_out) << c.name;  // sharp signatures (SE 0.3): none can hide a 6 kPa zigzag
  }
}

TEST(EffectEvidence, ASignatureTooNoisyToRuleOutMakesItUndeterminedNotUnexplained) {
  // Bonds at 150 hidden, every signature from one noisy seed (SE 40 kPa, 40 deg): the shared
  // sigma swamps the 14 kPa residual, so no candidate explains it, yet none can be ruled out
  // either: the data cannot tell, which is undetermined, not "nothing fits".
  auto sigs = signatures(catalogue());
  for (auto& sig : sigs)
    for (auto& row : sig.standard_error) std::fill(row.begin(), row.end(), 40.0);
  const EvidenceReport r = weigh_evidence(measured(bonds().change(150)), sigs);
  ASSERT_TRUE(r.residual.significant);
  for (const auto& c : r.candidates) EXPECT_FALSE(c.explains) << c.name;
  ASSERT_EQ(r.outcome, EvidenceOutcome::undetermined) << r.reason;
  EXPECT_TRUE(contains(r.contenders, "bonds"));
  EXPECT_NE(r.reason.find("too noisy"), std::string::npos) << r.reason;
  EXPECT_EQ(r.separations.size(), r.contenders.size() - 1);
  for (const auto& c : r.candidates) EXPECT_TRUE(c.precision.too_noisy) << c.name;
}

TEST(EffectEvidence, OnlyTheNoisySignatureStaysAContenderForAResidualNoneFits) {
  // The zigzag again, bonds' signature now noisy (SE 20 kPa): the sharp ones are ruled out, bonds
  // are not.
  auto sigs = signatures(catalogue());
  for (auto& row : sigs[0].standard_error) std::fill(row.begin(), row.end(), 20.0);
  const EvidenceReport r = weigh_evidence(measured({0, 6, -6, 6, -6}), sigs);
  ASSERT_TRUE(r.residual.significant);
  ASSERT_EQ(r.outcome, EvidenceOutcome::undetermined) << r.reason;
  EXPECT_EQ(r.contenders, std::vector<std::string>{"bonds"});
  EXPECT_TRUE(r.separations.empty());
  for (const auto& c : r.candidates) EXPECT_EQ(c.ruled_out, c.name != "bonds") << c.name;
}

TEST(EffectEvidence, AnAorResidualBondsCannotReachRulesThemOut) {
  // The AoR 10 deg high, bonds alone offered: they move the heap by at most 2 deg over their
  // range, known to SE 1 deg, so even their noisiest value leaves the AoR failing: unexplained.
  auto obs = measured(std::vector<double>(5, 0.0));
  obs[0].measured.mean = 46.0;
  auto sigs = signatures({bonds()});
  for (auto& row : sigs[0].standard_error) std::fill(row.begin(), row.end(), 1.0);
  const EvidenceReport r = weigh_evidence(obs, sigs);
  EXPECT_EQ(r.outcome, EvidenceOutcome::unexplained) << r.reason;
  EXPECT_TRUE(r.candidates[0].ruled_out);
  // A signature so noisy (SE 10 deg) that bonds might yet move the heap 10 deg cannot rule out.
  for (auto& row : sigs[0].standard_error) std::fill(row.begin(), row.end(), 10.0);
  const EvidenceReport noisy = weigh_evidence(obs, sigs);
  EXPECT_EQ(noisy.outcome, EvidenceOutcome::undetermined) << noisy.reason;
  EXPECT_FALSE(noisy.candidates[0].ruled_out);
}

TEST(EffectEvidence, StudentTDoesNotTrustTwoSpecimenSds) {
  // The quick preset: 2 specimens a level, one seed, specimen sds of 0.9-20.6 kPa. The
  // Gaussian takes each sd as known and calls bonds certain (LR p ~ 1e-16) on data whose residual
  // test is not significant; the t with the residual's df (1 here) does not.
  const std::vector<double> sds = {0.9, 12.0, 20.6, 6.0};
  auto obs = measured(bonds().change(60));
  for (std::size_t j = 1; j < obs.size(); ++j) {
    obs[j].measured.n = 2;
    obs[j].measured.sd = sds[j - 1];
    obs[j].simulated.n = 1;
  }
  obs[1].measured.mean += 1.2;
  obs[4].measured.mean += 6.0;
  EvidenceOptions opt;
  opt.bootstrap_replicates = 20;
  const EvidenceReport t = weigh_evidence(obs, signatures({bonds()}), opt);
  opt.likelihood = ResidualLikelihood::gaussian;
  const EvidenceReport gauss = weigh_evidence(obs, signatures({bonds()}), opt);
  EXPECT_FALSE(t.residual.significant);
  EXPECT_LT(gauss.candidates[0].likelihood_ratio_p, 1e-10);
  EXPECT_GT(t.candidates[0].likelihood_ratio_p, 1e-5);
}

TEST(EffectEvidence, SameSeedSameInterval) {
  const auto obs = measured(bonds().change(150));
  const auto sigs = signatures(catalogue());
  EvidenceOptions opt;
  opt.bootstrap_replicates = 100;
  opt.seed = 7;
  const EvidenceReport a = weigh_evidence(obs, sigs, opt), b = weigh_evidence(obs, sigs, opt);
  opt.seed = 8;
  const EvidenceReport c = weigh_evidence(obs, sigs, opt);
  EXPECT_EQ(a.candidates[0].explained_interval.low, b.candidates[0].explained_interval.low);
  EXPECT_EQ(a.candidates[0].explained_interval.high, b.candidates[0].explained_interval.high);
  EXPECT_EQ(a.candidates[0].value_interval.low, b.candidates[0].value_interval.low);
  EXPECT_NE(a.candidates[0].value_interval.low, c.candidates[0].value_interval.low);
  opt.bootstrap_replicates = 0;  // AICc alone: the strong case still decides, without intervals
  const EvidenceReport none = weigh_evidence(obs, sigs, opt);
  EXPECT_EQ(none.outcome, EvidenceOutcome::identified);
  EXPECT_EQ(none.candidates[0].explained_interval.high, 0.0);
}

TEST(EffectEvidence, SignaturePrecisionIsFlaggedAgainstTheResidual) {
  const auto obs = measured(bonds().change(150));
  auto sigs = signatures({bonds()});
  const EvidenceReport sharp = weigh_evidence(obs, sigs);
  EXPECT_FALSE(sharp.candidates[0].precision.too_noisy);
  for (auto& row : sigs[0].standard_error) std::fill(row.begin(), row.end(), 3.0);  // 4 seeds, SE 3 kPa
  const EvidenceReport blurred = weigh_evidence(obs, sigs);
  const SignaturePrecision& p = blurred.candidates[0].precision;
  EXPECT_TRUE(p.too_noisy);
  EXPECT_GT(p.worst_ratio, 1.0 / 3.0);
  EXPECT_GT(p.seeds_needed, 4);
}

TEST(EffectEvidence, SignatureFromSeedReplicates) {
  const SampleSummary m = summarise({1.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(m.mean, 2.0);
  EXPECT_DOUBLE_EQ(m.sd, 1.0);
  EXPECT_EQ(m.n, 3);
  // Two observables; the second value's AoR ran one seed: its SE falls back to 1.5 deg.
  const CandidateSignature s = signature_from_replicates("bonds", "bond_strength_Pa", false, {0, 100}, 0,
                                                         {{{36, 37}, {60, 61, 62}}, {{38}, {70, 72, 74}}}, {1.5, 1.0});
  EXPECT_DOUBLE_EQ(s.mean[1][0], 38.0);
  EXPECT_DOUBLE_EQ(s.standard_error[1][0], 1.5);
  EXPECT_DOUBLE_EQ(s.standard_error[1][1], 2.0 / std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(s.standard_error[0][0], std::sqrt(0.5) / std::sqrt(2.0));
  EXPECT_EQ(s.seeds, 1);
  EXPECT_THROW(signature_from_replicates("b", "p", false, {0, 100}, 0, {{{36, 37}}, {{38}}}), std::invalid_argument);
}

TEST(EffectEvidence, SeedPairedSignaturesAreSharper) {
  // Common random numbers: seed j shifts every value's run alike (sd 1 kPa / 1.5 deg), the
  // parameter's own scatter is 0.1. Paired differences see only the latter.
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), 3);
  const Candidate c = bonds();
  const auto base = base_response();
  constexpr int kPairedSeeds = 4;
  std::vector<std::vector<double>> seed_shift(base.size());
  for (std::size_t i = 0; i < base.size(); ++i) seed_shift[i] = draw(rng.get(), 0.0, i == 0 ? 1.5 : 1.0, kPairedSeeds);
  std::vector<std::vector<std::vector<double>>> reps;
  for (double v : c.values) {
    const auto d = c.change(v);
    std::vector<std::vector<double>> row;
    for (std::size_t i = 0; i < d.size(); ++i) {
      auto x = draw(rng.get(), base[i] + d[i], 0.1, kPairedSeeds);
      for (int j = 0; j < kPairedSeeds; ++j) x[j] += seed_shift[i][j];
      row.push_back(x);
    }
    reps.push_back(row);
  }
  const auto paired = signature_from_replicates(c.name, "v", false, c.values, c.base_index, reps, {}, true);
  const auto independent = signature_from_replicates(c.name, "v", false, c.values, c.base_index, reps);
  ASSERT_EQ(paired.change_standard_error.size(), 3u);
  EXPECT_EQ(paired.change_standard_error[0][1], 0.0);  // the base
  EXPECT_LT(paired.change_standard_error[2][1], 0.15);
  EXPECT_GT(std::hypot(independent.standard_error[2][1], independent.standard_error[0][1]), 0.3);
  const SignatureCurve curve(paired, base.size());
  EXPECT_DOUBLE_EQ(curve.variance(1, 200.0), std::pow(paired.change_standard_error[2][1], 2));

  const auto obs = measured(bonds().change(150));
  const EvidenceReport sharp = weigh_evidence(obs, {paired});
  const EvidenceReport blurred = weigh_evidence(obs, {independent});
  EXPECT_LT(sharp.candidates[0].precision.worst_ratio, blurred.candidates[0].precision.worst_ratio / 2);
  EXPECT_LT(sharp.candidates[0].value_interval.high - sharp.candidates[0].value_interval.low,
            blurred.candidates[0].value_interval.high - blurred.candidates[0].value_interval.low);
}

TEST(EffectEvidence, BadInputNamesTheField) {
  auto obs = measured(std::vector<double>(5, 0.0));
  auto sigs = signatures(catalogue());
  sigs[1].mean[2].pop_back();
  try {
    weigh_evidence(obs, sigs);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sliding_friction"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mean[2]"), std::string::npos) << e.what();
  }
  sigs = signatures({bonds()});
  sigs[0].values.back() = INFINITY;  // GSL would abort on it
  EXPECT_THROW(weigh_evidence(obs, sigs), std::invalid_argument);
  sigs = signatures({bonds(), bonds()});
  EXPECT_THROW(weigh_evidence(obs, sigs), std::invalid_argument);
  obs[3].measured.n = 1;
  EXPECT_THROW(check_residual(obs), std::invalid_argument);
}

// ---- a study, not a CI test: how often does the decision name a wrong effect? ----------------
// Run: doe_evidence_tests --gtest_also_run_disabled_tests --gtest_filter='*DecisionErrorRates*'
// Each trial draws 3 specimens a level, 3 seeds of the calibrated set and 4 seeds per signature
// value from the synthetic truth (GSL mt19937, seed = trial), and tallies the outcomes.

std::vector<Observable> drawn_measurement(gsl_rng* rng, const std::vector<double>& hidden) {
  const auto base = base_response();
  std::vector<Observable> out;
  for (std::size_t i = 0; i < base.size(); ++i) {
    const bool aor = i == 0;
    out.push_back({aor ? "aor" : "direct_shear", aor ? 0.0 : kStress_kPa[i - 1],
                   summarise(draw(rng, base[i] + hidden[i], aor ? kAorSpecimenSd_deg : kSpecimenSd_kPa, kSpecimens)),
                   summarise(draw(rng, base[i], aor ? kAorSeedSd_deg : kSeedSd_kPa, kSeeds))});
  }
  return out;
}

CandidateSignature drawn_signature(gsl_rng* rng, const Candidate& c, int seeds) {
  const auto base = base_response();
  std::vector<std::vector<std::vector<double>>> reps;
  for (double v : c.values) {
    const auto d = c.change(v);
    std::vector<std::vector<double>> row;
    for (std::size_t i = 0; i < d.size(); ++i)
      row.push_back(draw(rng, base[i] + d[i], i == 0 ? kAorSeedSd_deg : kSeedSd_kPa, seeds));
    reps.push_back(row);
  }
  return signature_from_replicates(c.name, c.name + "_value", false, c.values, c.base_index, reps);
}

TEST(EffectEvidence, DISABLED_DecisionErrorRates) {
  struct Scenario {
    const char* label;
    std::string truth;  // "" = nothing hidden
    double value;
  };
  const std::vector<Scenario> scenarios = {{"nothing", "", 0},
                                           {"bonds 150", "bonds", 150},
                                           {"bonds 30", "bonds", 30},
                                           {"sliding 0.6", "sliding_friction", 0.6},
                                           {"rolling 0.15", "rolling_friction", 0.15},
                                           {"surface 5", "surface_energy", 5}};
  const auto cat = catalogue();
  constexpr int kTrials = 100;
  struct Config {
    ResidualLikelihood model;
    double support;
  };
  for (const Config cfg : {Config{ResidualLikelihood::student_t, 2.0}, Config{ResidualLikelihood::student_t, 0.0},
                           Config{ResidualLikelihood::gaussian, 2.0}}) {
    std::printf(
        "%s likelihood, support_delta_aicc %g, %d trials a row\n%-13s %6s %6s %6s %6s %7s %6s  value within 25%%\n",
        cfg.model == ResidualLikelihood::student_t ? "Student-t" : "Gaussian", cfg.support, kTrials, "hidden", "id ok",
        "id BAD", "und in", "und out", "nothing", "unexpl");
    for (const auto& sc : scenarios) {
      int id_ok = 0, id_bad = 0, und_in = 0, und_out = 0, nothing = 0, unexplained = 0, within = 0;
      for (int trial = 0; trial < kTrials; ++trial) {
        std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
        gsl_rng_set(rng.get(), 1000 + trial);
        std::vector<double> hidden(5, 0.0);
        for (const auto& c : cat)
          if (c.name == sc.truth) hidden = c.change(sc.value);
        const auto obs = drawn_measurement(rng.get(), hidden);
        std::vector<CandidateSignature> sigs;
        for (const auto& c : cat) sigs.push_back(drawn_signature(rng.get(), c, 4));
        EvidenceOptions opt;
        opt.bootstrap_replicates = 100;
        opt.seed = trial;
        opt.likelihood = cfg.model;
        opt.support_delta_aicc = cfg.support;
        const EvidenceReport r = weigh_evidence(obs, sigs, opt);
        const bool right = !r.candidates.empty() && r.candidates[0].name == sc.truth;
        if (r.outcome == EvidenceOutcome::identified) {
          (right ? id_ok : id_bad)++;
          within += right && std::abs(r.candidates[0].value - sc.value) <= 0.25 * std::abs(sc.value);
        }
        if (r.outcome == EvidenceOutcome::undetermined) (contains(r.contenders, sc.truth) ? und_in : und_out)++;
        nothing += r.outcome == EvidenceOutcome::nothing_to_add;
        unexplained += r.outcome == EvidenceOutcome::unexplained;
      }
      std::printf("%-13s %6d %6d %6d %6d %7d %6d  %d/%d\n", sc.label, id_ok, id_bad, und_in, und_out, nothing,
                  unexplained, within, id_ok);
    }
  }
}

}  // namespace
}  // namespace soilcal::doe
