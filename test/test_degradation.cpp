// The partial-observability transforms: exact RV indices, rates within binomial bounds, noise
// moments, delay order, determinism for a seed, independence of the stages' streams, parsing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/tasks/tasks.h"

namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;
namespace degradation = pomdp_rl::degradation;

namespace {

std::vector<int> range(int first, int last) {
  std::vector<int> v;
  for (int i = first; i <= last; ++i) v.push_back(i);
  return v;
}

base::ObservationLayout layout_of(int n) {
  base::ObservationLayout layout;
  for (int i = 0; i < n; ++i) layout.push_back({"e" + std::to_string(i), base::EntryKind::kPosition});
  return layout;
}

std::string error_of(const std::string& spec) {
  try {
    degradation::parse_variant(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// The indices RV keeps: for every registered task, exactly its non-velocity entries; and where
// the figures are known, the indices themselves: the paper's for its four robots (protocol.md:
// HalfCheetah keeps 0-7), for Humanoid its 22 positions and the body blocks other than cvel
// (cinert, qfrc_actuator and cfrc_ext).
TEST(RemoveVelocity, KeepsExactlyThePaperIndices) {
  std::vector<int> humanoid = range(0, 21);
  for (int i : range(45, 184)) humanoid.push_back(i);
  for (int i : range(269, 375)) humanoid.push_back(i);
  const std::map<std::string, std::vector<int>> expected = {
      {"ant", range(0, 12)}, {"half_cheetah", range(0, 7)}, {"hopper", range(0, 4)},
      {"walker2d", range(0, 7)}, {"humanoid", humanoid}, {"inverted_pendulum", range(0, 1)}};
  for (const auto& name : tasks::task_names()) {
    auto task = tasks::make_task({name, ""});
    auto rv = degradation::make_stage({"rv", {}});
    const auto& layout = task->spec().observation_layout;
    const auto out = rv->configure(layout);
    std::vector<double> indices, kept;
    for (std::size_t i = 0; i < layout.size(); ++i) indices.push_back(i);
    rv->apply(indices, kept);
    std::vector<double> non_velocity;
    for (std::size_t i = 0; i < layout.size(); ++i)
      if (layout[i].kind != base::EntryKind::kVelocity) non_velocity.push_back(i);
    EXPECT_EQ(kept, non_velocity) << name;
    if (expected.count(name)) {
      EXPECT_EQ(kept, std::vector<double>(expected.at(name).begin(), expected.at(name).end())) << name;
    }
    for (std::size_t i = 0; i < out.size(); ++i)
      EXPECT_EQ(out[i].kind, layout[static_cast<std::size_t>(kept[i])].kind) << name;
    for (const auto& entry : out) EXPECT_NE(entry.kind, base::EntryKind::kVelocity) << name;
  }
  const auto& names = tasks::task_names();
  for (const auto& e : expected) EXPECT_NE(std::find(names.begin(), names.end(), e.first), names.end()) << e.first;
}

TEST(RemoveVelocity, SelectsByKindNotByPosition) {
  base::ObservationLayout layout = {{"a", base::EntryKind::kPosition},
                                    {"b", base::EntryKind::kVelocity},
                                    {"c", base::EntryKind::kOther},
                                    {"d", base::EntryKind::kPosition},
                                    {"e", base::EntryKind::kVelocity}};
  degradation::DegradationChain chain(degradation::parse_variant("rv"), layout);
  EXPECT_EQ(chain.output_layout().size(), 3u);
  EXPECT_EQ(chain.apply({1, 2, 3, 4, 5}), (std::vector<double>{1, 3, 4}));
  EXPECT_EQ(chain.output_layout()[2].name, "d");
}

TEST(Flicker, ZeroesWholeVectorsAtRatePWithinBinomialBounds) {
  degradation::DegradationChain chain(degradation::parse_variant("flk:p=0.2"), layout_of(5), 42);
  const std::vector<double> in = {1, 2, 3, 4, 5};
  const int n = 20000;
  int zeroed = 0;
  for (int i = 0; i < n; ++i) {
    const auto& out = chain.apply(in);
    if (out == std::vector<double>(5, 0.0)) ++zeroed;
    else ASSERT_EQ(out, in);  // never partly zeroed
  }
  const double sd = std::sqrt(n * 0.2 * 0.8);
  EXPECT_NEAR(zeroed, n * 0.2, 5 * sd);
}

TEST(SensorMissing, ZeroesEachEntryIndependentlyAtRateP) {
  degradation::DegradationChain chain(degradation::parse_variant("rsm:p=0.1"), layout_of(11), 43);
  const std::vector<double> in(11, 1.0);
  const int n = 20000;
  std::vector<int> missing(11, 0);
  int all_missing_pairs = 0;  // entries 0 and 1 both missing: p^2 if independent
  for (int i = 0; i < n; ++i) {
    const auto& out = chain.apply(in);
    for (int j = 0; j < 11; ++j) missing[j] += out[j] == 0.0;
    all_missing_pairs += out[0] == 0.0 && out[1] == 0.0;
  }
  for (int j = 0; j < 11; ++j) EXPECT_NEAR(missing[j], n * 0.1, 5 * std::sqrt(n * 0.1 * 0.9)) << j;
  EXPECT_NEAR(all_missing_pairs, n * 0.01, 5 * std::sqrt(n * 0.01 * 0.99));
}

TEST(GaussianNoise, HasZeroMeanAndTheGivenStandardDeviation) {
  degradation::DegradationChain chain(degradation::parse_variant("rn:sigma=0.1"), layout_of(4), 44);
  const std::vector<double> in = {0.5, -1.0, 2.0, 0.0};
  const int n = 20000;
  std::vector<double> mean(4, 0.0), square(4, 0.0);
  for (int i = 0; i < n; ++i) {
    const auto& out = chain.apply(in);
    for (int j = 0; j < 4; ++j) {
      const double noise = out[j] - in[j];
      mean[j] += noise / n;
      square[j] += noise * noise / n;
    }
  }
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(mean[j], 0.0, 5 * 0.1 / std::sqrt(n)) << j;
    EXPECT_NEAR(std::sqrt(square[j]), 0.1, 5 * 0.1 / std::sqrt(2.0 * n)) << j;
  }
}

TEST(Delay, DeliversObservationTMinusKRepeatingTheFirstAtEpisodeStart) {
  degradation::DegradationChain chain(degradation::parse_variant("dly:k=3"), layout_of(1));
  for (int episode = 0; episode < 2; ++episode) {
    chain.begin_episode();
    std::vector<double> seen;
    for (int t = 0; t < 8; ++t) seen.push_back(chain.apply({100.0 * episode + t})[0]);
    const double b = 100.0 * episode;
    EXPECT_EQ(seen, (std::vector<double>{b, b, b, b, b + 1, b + 2, b + 3, b + 4})) << episode;
  }
  degradation::DegradationChain none(degradation::parse_variant("dly:k=0"), layout_of(1));
  EXPECT_EQ(none.apply({5.0})[0], 5.0);
  EXPECT_EQ(none.apply({6.0})[0], 6.0);
}

TEST(Chain, SameSeedGivesTheSameSequenceAndAnotherSeedDoesNot) {
  const auto stages = degradation::parse_variant("rn+flk+rsm");
  degradation::DegradationChain a(stages, layout_of(6), 9), b(stages, layout_of(6), 9), c(stages, layout_of(6), 10);
  const std::vector<double> in = {1, 2, 3, 4, 5, 6};
  bool differs = false;
  for (int i = 0; i < 200; ++i) {
    const auto out_a = a.apply(in);
    ASSERT_EQ(out_a, b.apply(in));
    differs = differs || out_a != c.apply(in);
  }
  EXPECT_TRUE(differs);
}

TEST(Chain, EachStageHasItsOwnStream) {
  // Changing what one stage draws leaves every other stage's draws unchanged.
  const std::vector<double> in(3, 1.0);
  degradation::DegradationChain a(degradation::parse_variant("rn:sigma=1+flk:p=0.5"), layout_of(3), 5);
  degradation::DegradationChain b(degradation::parse_variant("rn:sigma=1+flk:p=0"), layout_of(3), 5);
  degradation::DegradationChain c(degradation::parse_variant("rn:sigma=1+rsm:p=0.5"), layout_of(3), 5);
  for (int i = 0; i < 100; ++i) {
    a.apply(in);
    b.apply(in);
    c.apply(in);
    // the chains' first stages saw the same input and must have drawn the same noise
    ASSERT_EQ(a.stage(0).random_stream().save_state(), b.stage(0).random_stream().save_state());
    ASSERT_EQ(a.stage(0).random_stream().save_state(), c.stage(0).random_stream().save_state());
  }
  // Two noise stages in one chain draw uncorrelated noise.
  degradation::DegradationChain twice(degradation::parse_variant("rn:sigma=1+rn:sigma=1"), layout_of(1), 5);
  const int n = 10000;
  double s01 = 0, s0 = 0, s1 = 0;
  for (int i = 0; i < n; ++i) {
    const double x0 = twice.stage(0).random_stream().normal();
    const double x1 = twice.stage(1).random_stream().normal();
    s01 += x0 * x1;
    s0 += x0 * x0;
    s1 += x1 * x1;
  }
  EXPECT_LT(std::abs(s01 / std::sqrt(s0 * s1)), 5.0 / std::sqrt(n));
  // The evaluation instance draws from other streams than the training one.
  degradation::DegradationChain train(degradation::parse_variant("rn"), layout_of(1), 5, "train");
  degradation::DegradationChain eval(degradation::parse_variant("rn"), layout_of(1), 5, "eval");
  EXPECT_NE(train.apply({0.0}), eval.apply({0.0}));
}

TEST(Chain, ComposesInOrder) {
  auto task = tasks::make_task({"hopper", ""});
  degradation::DegradationChain chain(degradation::parse_variant("rv+flk:p=1"), task->spec().observation_layout);
  EXPECT_EQ(chain.output_layout().size(), 5u);
  EXPECT_EQ(chain.apply(std::vector<double>(11, 1.0)), std::vector<double>(5, 0.0));
  EXPECT_EQ(chain.spec(), "rv+flk:p=1");
}

TEST(Parse, ShortSpecsWithDefaults) {
  EXPECT_TRUE(degradation::parse_variant("mdp").empty());
  const auto stages = degradation::parse_variant("rv+flk:p=0.3+rn+rsm+dly:k=2");
  ASSERT_EQ(stages.size(), 5u);
  EXPECT_EQ(stages[1].params.at("p"), 0.3);
  EXPECT_EQ(stages[2].params.at("sigma"), 0.1);
  EXPECT_EQ(stages[3].params.at("p"), 0.1);
  EXPECT_EQ(stages[4].params.at("k"), 2);
  degradation::DegradationChain chain(degradation::parse_variant("flk"), layout_of(1));
  EXPECT_EQ(chain.spec(), "flk:p=0.2");
}

TEST(Parse, BadSpecsNameTheFieldAndTheAllowedValues) {
  std::string allowed = "mdp";  // and every registered stage, in the registry's order
  for (const auto& type : degradation::stage_types()) allowed += ", " + type.name;
  EXPECT_EQ(error_of("xyz"), "variant: unknown stage 'xyz' (allowed: " + allowed + ")");
  EXPECT_EQ(degradation::allowed_stage_names(), allowed);
  EXPECT_EQ(error_of("flk:q=0.1"), "variant: stage 'flk' has no parameter 'q' (allowed: p)");
  EXPECT_NE(error_of("flk:p=abc").find("flk:p must be a finite decimal number"), std::string::npos);
  EXPECT_EQ(error_of("dly:k=0x10"), "variant: dly:k must be a decimal integer (digits only), got '0x10'");
  // An integer parameter as strictly as --set takes integers: no exponent.
  EXPECT_EQ(error_of("dly:k=1e3"), "variant: dly:k must be a decimal integer (digits only), got '1e3'");
  EXPECT_EQ(error_of("mdp+rv").rfind("variant: 'mdp' stands alone (no stage at all) and is not a stage of a chain, as in "
                                     "'mdp+rv'; leave it out (allowed stages: ", 0), 0u) << error_of("mdp+rv");
  EXPECT_EQ(error_of("rn:sigma=inf"), "variant: rn:sigma must be a finite decimal number, got 'inf'");
  EXPECT_EQ(error_of("rn:sigma= 0.1"), "variant: rn:sigma must be a finite decimal number, got ' 0.1'");
  // A value without a key is the parameter at its place: "flk:p" gives p the value 'p'.
  EXPECT_EQ(error_of("flk:p"), "variant: flk:p must be a finite decimal number, got 'p'");
  EXPECT_EQ(error_of("flk:0.1,0.2"), "variant: 'flk:0.1,0.2' gives 2 values, stage 'flk' has 1 parameter (expected key=value)");
  EXPECT_EQ(error_of("rv:1"), "variant: 'rv:1' gives 1 value, stage 'rv' has 0 parameters (expected key=value)");
  EXPECT_THROW(degradation::make_stage(degradation::parse_variant("flk:p=1.5")[0]), std::invalid_argument);
  try {
    degradation::DegradationChain chain(degradation::parse_variant("rsm:p=-0.1"), layout_of(1));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rsm:p must be in [0, 1]"), std::string::npos) << e.what();
  }
  try {
    degradation::DegradationChain chain(degradation::parse_variant("rn:sigma=-0.5"), layout_of(1));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rn:sigma must be >= 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(degradation::DegradationChain(degradation::parse_variant("dly:k=-1"), layout_of(1)), std::invalid_argument);
  EXPECT_THROW(degradation::DegradationChain(degradation::parse_variant("dly:k=1.5"), layout_of(1)), std::invalid_argument);
  EXPECT_EQ(error_of("bias:tau=0.5"), "bias:tau must be >= 1, got 0.5");
  EXPECT_THROW(degradation::make_stage({"dly", {}})->set_parameter("k", 2), std::logic_error);
}

TEST(Quantize, RoundsEachEntryToTheNearestMultipleOfStep) {
  degradation::DegradationChain chain(degradation::parse_variant("qnt:step=0.25"), layout_of(5));
  EXPECT_EQ(chain.apply({0.1, 0.13, -0.38, 1.0, 0.125}), (std::vector<double>{0.0, 0.25, -0.5, 1.0, 0.25}));
  degradation::DegradationChain none(degradation::parse_variant("qnt:step=0"), layout_of(2));
  EXPECT_EQ(none.apply({0.123456789, -7.5}), (std::vector<double>{0.123456789, -7.5}));
  EXPECT_EQ(error_of("qnt:step=-0.1"), "qnt:step must be >= 0, got -0.1");
  EXPECT_EQ(degradation::parse_variant("qnt")[0].params.at("step"), 0.01);
}

TEST(Bias, IsAnOrnsteinUhlenbeckOffsetWithStdSigmaAndCorrelationTimeTau) {
  const double sigma = 0.2, tau = 20, a = std::exp(-1.0 / tau);
  degradation::DegradationChain chain(degradation::parse_variant("bias:sigma=0.2,tau=20"), layout_of(2), 7);
  const int episodes = 4000, length = 41;
  double first = 0, last = 0, lag1 = 0, lag_tau = 0, cross = 0, mean = 0;
  for (int e = 0; e < episodes; ++e) {
    chain.begin_episode();
    std::vector<double> b0, b1;
    for (int t = 0; t < length; ++t) {
      const auto& out = chain.apply({1.0, -2.0});
      b0.push_back(out[0] - 1.0);
      b1.push_back(out[1] + 2.0);
    }
    first += b0[0] * b0[0] / episodes;
    last += b0[length - 1] * b0[length - 1] / episodes;
    lag1 += b0[10] * b0[11] / episodes;
    lag_tau += b0[10] * b0[30] / episodes;
    cross += b0[10] * b1[10] / episodes;
    mean += b1[length - 1] / episodes;
  }
  const double var = sigma * sigma, tolerance = 5 * var * std::sqrt(2.0 / episodes);
  EXPECT_NEAR(first, var, tolerance);  // each episode starts from the stationary law
  EXPECT_NEAR(last, var, tolerance);   // and stays in it
  EXPECT_NEAR(lag1, a * var, tolerance);
  EXPECT_NEAR(lag_tau, std::exp(-1.0) * var, tolerance);
  EXPECT_NEAR(cross, 0.0, tolerance);  // one process per entry, independent
  EXPECT_NEAR(mean, 0.0, 5 * sigma / std::sqrt(episodes));
}

// Every registered stage: its defaults build and round-trip through spec(), its ranges are
// enforced at both ends, its run-time parameters change in place, and an episode interrupted by
// a checkpoint goes on as it would have.
TEST(Registry, EveryStageKeepsItsRangesSpecAndEpisodeState) {
  const std::vector<double> in = {0.3, -1.2, 2.5, 0.0, 0.7};
  for (const auto& type : degradation::stage_types()) {
    SCOPED_TRACE(type.name);
    const auto stage = degradation::make_stage({type.name, {}});
    EXPECT_EQ(stage->name(), type.name);
    const auto round_trip = degradation::parse_variant(stage->spec());
    ASSERT_EQ(round_trip.size(), 1u);
    EXPECT_EQ(degradation::make_stage(round_trip[0])->spec(), stage->spec());
    for (const auto& p : type.parameters) {
      SCOPED_TRACE(p.name);
      const auto with = [&](double value) { return degradation::StageSpec{type.name, {{p.name, value}}}; };
      EXPECT_NO_THROW(degradation::make_stage(with(p.min)));
      EXPECT_THROW(degradation::make_stage(with(p.min - 0.5)), std::invalid_argument);
      if (std::isfinite(p.max)) {
        EXPECT_NO_THROW(degradation::make_stage(with(p.max)));
        EXPECT_THROW(degradation::make_stage(with(p.max + 0.5)), std::invalid_argument);
      }
      EXPECT_THROW(degradation::make_stage(with(std::nan(""))), std::invalid_argument);
      if (p.integer) {
        EXPECT_THROW(degradation::make_stage(with(p.min + 0.5)), std::invalid_argument);
      }
      const double other = p.integer ? p.default_value + 1 : p.default_value * 0.5 + p.min * 0.5 + 0.01;
      if (p.run_time) {
        stage->set_parameter(p.name, other);
        EXPECT_EQ(stage->parameters().at(p.name), other);
        stage->set_parameter(p.name, p.default_value);
      } else {
        EXPECT_THROW(stage->set_parameter(p.name, other), std::logic_error);
      }
    }
    degradation::DegradationChain original(degradation::parse_variant(type.name), layout_of(5), 11);
    original.begin_episode();
    for (int t = 0; t < 7; ++t) original.apply(in);
    base::StateWriter writer;
    original.stage(0).save_episode(writer);
    degradation::DegradationChain resumed(degradation::parse_variant(type.name), layout_of(5), 0);
    base::StateReader reader(writer.bytes(), "stage");
    resumed.stage(0).load_episode(reader);
    resumed.stage(0).random_stream().load_state(original.stage(0).random_stream().save_state());
    for (int t = 0; t < 20; ++t) ASSERT_EQ(resumed.apply(in), original.apply(in)) << t;
  }
}

TEST(Parse, YamlFilesWithAStringOrAListOfStages) {
  const std::string list_path = ::testing::TempDir() + "variant_list.yaml";
  std::ofstream(list_path) << "stages:\n  - {stage: rv}\n  - {stage: rn, sigma: 0.05}\n";
  const auto stages = degradation::parse_variant(list_path);
  ASSERT_EQ(stages.size(), 2u);
  EXPECT_EQ(stages[0].name, "rv");
  EXPECT_EQ(stages[1].params.at("sigma"), 0.05);
  const std::string string_path = ::testing::TempDir() + "variant_string.yaml";
  std::ofstream(string_path) << "variant: rv+flk:p=0.2\n";
  EXPECT_EQ(degradation::parse_variant(string_path).size(), 2u);
  const std::string bad_path = ::testing::TempDir() + "variant_bad.yaml";
  std::ofstream(bad_path) << "stages:\n  - {stage: rn, sigma: loud}\n";
  EXPECT_THROW(degradation::parse_variant(bad_path), std::invalid_argument);
  EXPECT_THROW(degradation::parse_variant("/nonexistent/variant.yaml"), std::invalid_argument);
}

}  // namespace

// The variant by content: every stage with every parameter, defaults included; a YAML file gives
// the stages it holds, so a run can keep its variant without the file.
TEST(Parse, ResolvedVariantGivesEveryParameter) {
  EXPECT_EQ(degradation::resolved_variant("mdp"), "mdp");
  EXPECT_EQ(degradation::resolved_variant("rn"), "rn:sigma=0.1");
  EXPECT_EQ(degradation::resolved_variant("rv+flk"), "rv+flk:p=0.2");
  const std::string path = testing::TempDir() + "/variant_resolved.yaml";
  std::ofstream(path) << "stages:\n  - {stage: rn, sigma: 0.123456789012345}\n";
  EXPECT_EQ(degradation::resolved_variant(path), "rn:sigma=0.123456789012345");
  std::ofstream(path) << "stages:\n  - {stage: rn, sigma: 0.1, sigma: 0.5}\n";
  EXPECT_NE(error_of(path).find("key 'sigma' is given twice (lines 2 and 2)"), std::string::npos) << error_of(path);
  std::ofstream(path) << "variant: rn\nsgima: 0.5\n";
  EXPECT_NE(error_of(path).find("unknown key 'sgima' (allowed: variant, stages)"), std::string::npos) << error_of(path);
}

// Numbers as the tools write them, and nothing else.
TEST(StrictNumber, ReadsDecimalFiniteNumbersOnly) {
  EXPECT_EQ(base::strict_real("0.1"), 0.1);
  EXPECT_EQ(base::strict_real("-3"), -3.0);
  EXPECT_EQ(base::strict_real("1e-4"), 1e-4);
  EXPECT_EQ(base::strict_real(".5"), 0.5);
  for (const char* bad : {"", " 5", "5 ", "0x10", ".inf", "inf", "nan", "1e999", "1,5", "+", "e5"})
    EXPECT_FALSE(base::strict_real(bad).has_value()) << "'" << bad << "'";
  EXPECT_EQ(base::strict_integer("-7"), -7);
  for (const char* bad : {"1e3", "1.0", " 5", "0x10", "99999999999999999999"})
    EXPECT_FALSE(base::strict_integer(bad).has_value()) << "'" << bad << "'";
  EXPECT_EQ(base::strict_unsigned("18446744073709551615"), 18446744073709551615ull);
  EXPECT_FALSE(base::strict_unsigned("-1").has_value());
  EXPECT_FALSE(base::strict_unsigned("18446744073709551616").has_value());
}
