// The agent-side observers: each one's output on a hand-made episode, exactly, and its reset at
// the next episode; their composition; their canonical specs; the environment seen through them
// resuming mid-episode from its saved state; and bad specs refused naming the field.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pomdp_rl/degradation/observers.h"
#include "pomdp_rl/environment/observed_environment.h"
#include "error_of.h"

namespace base = pomdp_rl::base;
namespace degradation = pomdp_rl::degradation;
namespace environment = pomdp_rl::environment;
using Episode = std::vector<std::vector<double>>;

namespace {

// Two positions and a velocity.
const base::ObservationLayout kLayout = {{"a.pos", base::EntryKind::kPosition},
                                         {"b.pos", base::EntryKind::kPosition},
                                         {"c.vel", base::EntryKind::kVelocity}};

degradation::DegradationChain observer(const std::string& spec, const base::ObservationLayout& layout = kLayout) {
  return degradation::DegradationChain(degradation::parse_observer(spec), layout, 0, "train",
                                       degradation::observer_table());
}

// The chain's outputs for each observation of each episode, an episode begun before each.
std::vector<Episode> outputs(degradation::DegradationChain& chain, const std::vector<Episode>& episodes) {
  std::vector<Episode> result;
  for (const Episode& episode : episodes) {
    chain.begin_episode();
    result.emplace_back();
    for (const auto& o : episode) result.back().push_back(chain.apply(o));
  }
  return result;
}

const std::vector<Episode> kEpisodes = {{{1, 2, 3}, {2, 0, 5}, {4, 1, 0}}, {{8, 6, 4}, {0, 0, 0}}};

TEST(Observers, StackGivesTheLastKOldestFirstWithZerosBeforeTheEpisode) {
  auto chain = observer("stack:2");
  ASSERT_EQ(chain.output_layout().size(), 6u);
  EXPECT_EQ(chain.output_layout()[0].name, "a.pos@t-1");
  EXPECT_EQ(chain.output_layout()[5].name, "c.vel@t");
  EXPECT_EQ(chain.output_layout()[5].kind, base::EntryKind::kVelocity);
  const std::vector<Episode> expected = {{{0, 0, 0, 1, 2, 3}, {1, 2, 3, 2, 0, 5}, {2, 0, 5, 4, 1, 0}},
                                         {{0, 0, 0, 8, 6, 4}, {8, 6, 4, 0, 0, 0}}};
  EXPECT_EQ(outputs(chain, kEpisodes), expected);
}

TEST(Observers, FdAppendsThePositionsDifferencesOverDt) {
  auto chain = observer("fd:dt=0.5");
  ASSERT_EQ(chain.output_layout().size(), 5u);
  EXPECT_EQ(chain.output_layout()[3].name, "a.pos.fd");
  EXPECT_EQ(chain.output_layout()[4].kind, base::EntryKind::kVelocity);
  const std::vector<Episode> expected = {{{1, 2, 3, 0, 0}, {2, 0, 5, 2, -4}, {4, 1, 0, 4, 2}},
                                         {{8, 6, 4, 0, 0}, {0, 0, 0, -16, -12}}};
  EXPECT_EQ(outputs(chain, kEpisodes), expected);
}

TEST(Observers, EmaAveragesFromTheEpisodesFirstObservation) {
  auto chain = observer("ema:alpha=0.25");
  // y1 = 0.25 x1 + 0.75 x0, y2 = 0.25 x2 + 0.75 y1 (exact in binary).
  const std::vector<Episode> expected = {{{1, 2, 3}, {1.25, 1.5, 3.5}, {1.9375, 1.375, 2.625}},
                                         {{8, 6, 4}, {6, 4.5, 3}}};
  EXPECT_EQ(outputs(chain, kEpisodes), expected);
}

TEST(Observers, KfIsTheConstantVelocityKalmanFilter) {
  auto chain = observer("kf:q=0,r=1", {{"x", base::EntryKind::kPosition}});
  const std::vector<Episode> got = outputs(chain, {{{1}, {3}, {3}}, {{5}}});
  // z0 = 1: x = 1, v = 0, P = diag(1, 2). z1 = 3: predicted x = 1, P = [[3, 2], [2, 2]], gain
  // (3/4, 1/2): x = 2.5, v = 1, P = [[0.75, 0.5], [0.5, 1]]. z2 = 3: predicted x = 3.5,
  // P00 = 0.75 + 1 + 1 = 2.75, gain 2.75 / 3.75: x = 3.5 - 0.5 * 2.75 / 3.75.
  EXPECT_EQ(got[0][0][0], 1.0);
  EXPECT_EQ(got[0][1][0], 2.5);
  EXPECT_DOUBLE_EQ(got[0][2][0], 3.5 - 0.5 * 2.75 / 3.75);
  EXPECT_EQ(got[1][0][0], 5.0);  // a new episode starts from its first reading
  // With process noise the filter follows a ramp with no lag once it has its rate.
  auto ramp = observer("kf:q=0.01,r=0.01", {{"x", base::EntryKind::kPosition}});
  ramp.begin_episode();
  double x = 0;
  for (int t = 0; t < 200; ++t) x = ramp.apply({0.1 * t})[0];
  EXPECT_NEAR(x, 19.9, 1e-6);
}

TEST(Observers, HoldKeepsTheLastNonZeroValueOfEachEntry) {
  auto chain = observer("hold");
  const std::vector<Episode> episodes = {{{1, 0, 3}, {0, 0, 5}, {0, 2, 0}}, {{0, 1, 0}}};
  const std::vector<Episode> expected = {{{1, 0, 3}, {1, 0, 5}, {1, 2, 5}}, {{0, 1, 0}}};
  EXPECT_EQ(outputs(chain, episodes), expected);
}

TEST(Observers, ComposeInOrder) {
  auto composed = observer("hold+fd+stack:2");
  auto hold = observer("hold"), fd = observer("fd"), stack = observer("stack:2", fd.output_layout());
  EXPECT_EQ(composed.output_layout().size(), 10u);
  EXPECT_EQ(composed.spec(), "hold+fd:dt=1+stack:k=2");
  const std::vector<Episode> episodes = {{{1, 0, 3}, {0, 2, 5}, {4, 0, 0}}};
  std::vector<Episode> by_hand(1);
  for (auto* c : {&hold, &fd, &stack}) c->begin_episode();
  for (const auto& o : episodes[0]) by_hand[0].push_back(stack.apply(fd.apply(hold.apply(o))));
  EXPECT_EQ(outputs(composed, episodes), by_hand);
}

TEST(Observers, SpecsAreCanonicalWithPositionalValues) {
  EXPECT_EQ(degradation::resolved_observer("none"), "none");
  EXPECT_EQ(degradation::resolved_observer("stack:4"), "stack:k=4");
  EXPECT_EQ(degradation::resolved_observer("kf:0.02,0.5"), "kf:q=0.02,r=0.5");
  EXPECT_EQ(degradation::resolved_observer("kf:0.02,r=0.5+hold"), "kf:q=0.02,r=0.5+hold");
  EXPECT_EQ(degradation::resolved_observer("ema"), "ema:alpha=0.5");
  // Positional values serve the degradation stages too.
  EXPECT_EQ(degradation::resolved_variant("rn:0.2"), "rn:sigma=0.2");
}

TEST(Observers, BadSpecsNameTheFieldAndTheAllowedValues) {
  std::string allowed = "none";
  for (const auto& type : degradation::observer_types()) allowed += ", " + type.name;
  EXPECT_EQ(error_of([] { degradation::parse_observer("median"); }),
            "observer: unknown stage 'median' (allowed: " + allowed + ")");
  EXPECT_EQ(error_of([] { degradation::parse_observer("stack:0"); }), "stack:k must be an integer in [1, 100], got 0");
  EXPECT_EQ(error_of([] { degradation::parse_observer("ema:alpha=1.5"); }), "ema:alpha must be in (0, 1], got 1.5");
  EXPECT_EQ(error_of([] { degradation::parse_observer("ema:alpha=0"); }), "ema:alpha must be in (0, 1], got 0");
  EXPECT_EQ(error_of([] { degradation::parse_observer("kf:r=0"); }), "kf:r must be > 0, got 0");
  EXPECT_EQ(error_of([] { degradation::parse_observer("stack:2,3"); }),
            "observer: 'stack:2,3' gives 2 values, stage 'stack' has 1 parameter (expected key=value)");
  EXPECT_EQ(error_of([] { degradation::parse_observer("hold+"); }),
            "observer: 'hold+' has an empty stage (allowed: " + allowed + ", joined by '+')");
  EXPECT_EQ(error_of([] { degradation::parse_observer("stack:k=nan"); }),
            "observer: stack:k must be a decimal integer (digits only), got 'nan'");
  // fd needs positions: velocities only (or rv+... left none) is refused.
  const base::ObservationLayout velocities = {{"c.vel", base::EntryKind::kVelocity}};
  EXPECT_NE(error_of([&] { observer("fd", velocities); }).find("observer: fd: the observation has no position entry"),
            std::string::npos);
  // A degradation stage is not an observer, nor an observer a variant.
  EXPECT_NE(error_of([] { degradation::parse_observer("rn"); }).find("observer: unknown stage 'rn'"), std::string::npos);
  EXPECT_NE(error_of([] { degradation::parse_variant("stack:2"); }).find("variant: unknown stage 'stack'"),
            std::string::npos);
}

// The task seen through its variant and an observer: a state saved mid-episode and loaded into
// a fresh instance continues with the same observations the first one gives.
TEST(ObservedEnvironment, ResumesMidEpisodeFromItsState) {
  const auto make = [] {
    environment::EnvironmentConfig config;
    config.task = {"hopper", ""};
    config.variant = "rn+rsm";
    config.seed = 3;
    return environment::with_observer(std::make_unique<environment::Environment>(config),
                                      "hold+kf+fd:dt=0.008+ema+stack:3", 3, "train");
  };
  auto first = make();
  ASSERT_NE(dynamic_cast<environment::ObservedEnvironment*>(first.get()), nullptr);
  EXPECT_EQ(first->observation_layout().size(), 3 * (11 + 5));  // hopper: 11 entries, 5 of them positions
  const std::vector<double> action = {0.1, -0.2, 0.3};
  first->reset();
  for (int t = 0; t < 15; ++t) first->step(action);
  const std::string state = first->save_state();
  auto second = make();
  second->load_state(state);
  EXPECT_EQ(second->last().observation, first->last().observation);
  for (int t = 0; t < 30; ++t) {
    const environment::Transition& a = first->step(action);
    const environment::Transition& b = second->step(action);
    ASSERT_EQ(a.observation, b.observation) << "step " << t;
    if (a.terminated) break;
  }
  // "none" gives the environment itself.
  environment::EnvironmentConfig hopper;
  hopper.task = {"hopper", ""};
  auto plain = environment::with_observer(std::make_unique<environment::Environment>(hopper), "none", 0, "train");
  EXPECT_NE(dynamic_cast<environment::Environment*>(plain.get()), nullptr);
}

}  // namespace
