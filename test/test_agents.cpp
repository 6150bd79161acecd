// The agents' maths with values fixed by hand, LSTM history masking, and checkpoint round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "pomdp_rl/learning/lstm_sequence.h"
#include "pomdp_rl/agents/lstm_td3.h"
#include "pomdp_rl/agents/ppo.h"
#include "pomdp_rl/agents/sac.h"
#include "pomdp_rl/agents/td3.h"
#include "pomdp_rl/training/train_config.h"

namespace base = pomdp_rl::base;
namespace learning = pomdp_rl::learning;
namespace agents = pomdp_rl::agents;
namespace training = pomdp_rl::training;
namespace fs = std::filesystem;

namespace {

agents::AdvantageInputs three_steps(bool terminal) {
  agents::AdvantageInputs in;
  in.reward = {1, 1, 1};
  in.value = {0.5, 0.4, 0.3};
  in.next_value = {0.4, 0.3, 0.2};
  in.terminated = {false, false, terminal};
  in.path_end = {false, false, true};
  return in;
}

void expect_near(const std::vector<double>& actual, const std::vector<double>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) EXPECT_NEAR(actual[i], expected[i], 1e-12) << i;
}

TEST(Gae, MatchesHandComputedAdvantagesAndReturns) {
  // delta_t = r_t + gamma (1 - d_t) V(o_{t+1}) - V(o_t); A_t = delta_t + gamma lambda A_{t+1}
  const auto terminal = agents::gae_advantages(three_steps(true), 0.9, 0.8);
  expect_near(terminal.advantage, {0.86 + 0.72 * (0.87 + 0.72 * 0.7), 0.87 + 0.72 * 0.7, 0.7});
  expect_near(terminal.target, {1 + 0.9 * (1 + 0.9), 1 + 0.9, 1});
  // A path cut by the epoch boundary (or a truncation) bootstraps V of its last observation.
  const auto cut = agents::gae_advantages(three_steps(false), 0.9, 0.8);
  EXPECT_NEAR(cut.advantage[2], 1 + 0.9 * 0.2 - 0.3, 1e-12);
  EXPECT_NEAR(cut.target[2], 1 + 0.9 * 0.2, 1e-12);
  EXPECT_NEAR(cut.target[0], 1 + 0.9 * (1 + 0.9 * (1 + 0.9 * 0.2)), 1e-12);
}

TEST(Gae, PathsDoNotLeakIntoEachOther) {
  agents::AdvantageInputs in;
  in.reward = {1, 2, 3, 4};
  in.value = {0, 0, 0, 0};
  in.next_value = {0.5, 0.25, 0.125, 0.0625};
  in.terminated = {false, false, false, false};
  in.path_end = {false, true, false, true};  // a truncation after step 1
  const auto a = agents::gae_advantages(in, 1.0, 1.0);
  EXPECT_NEAR(a.target[0], 1 + 2 + 0.25, 1e-12);
  EXPECT_NEAR(a.target[2], 3 + 4 + 0.0625, 1e-12);
}

TEST(PpoNStep, OneStepReturnsAreTdTargets) {
  const auto a = agents::n_step_advantages(three_steps(true), 0.9, 1);
  expect_near(a.target, {1 + 0.9 * 0.4, 1 + 0.9 * 0.3, 1});
  expect_near(a.advantage, {0.86, 0.87, 0.7});
  const auto two = agents::n_step_advantages(three_steps(true), 0.9, 2);
  expect_near(two.target, {1 + 0.9 + 0.81 * 0.3, 1 + 0.9, 1});
  expect_near(two.advantage, {1 + 0.9 + 0.81 * 0.3 - 0.5, 1.5, 0.7});
}

TEST(Ppo, PolicyMeanIsTanhSquashedIntoTheBoundsByDefaultOrLinear) {
  const agents::AgentShape shape{3, 2, {-1.0, -2.0}, {1.0, 2.0}};
  EXPECT_EQ(training::make_train_config(YAML::Load("{algo: ppo}")).settings<agents::PpoConfig>().pi_output, "tanh");
  agents::PpoConfig config;
  config.hidden = {8, 8};
  agents::Ppo squashed(shape, config, 7);
  config.pi_output = "linear";
  agents::Ppo linear(shape, config, 7);  // same seed: the same network weights
  // Large inputs drive the linear mean outside the bounds; tanh keeps it inside.
  const auto obs = torch::tensor({{40.0f, -30.0f, 25.0f}, {0.1f, 0.2f, -0.3f}});
  torch::NoGradGuard no_grad;
  const auto raw = linear.mean_action(obs);
  const auto mean = squashed.mean_action(obs);
  const auto expected = torch::stack({torch::tanh(raw.select(1, 0)), 2.0 * torch::tanh(raw.select(1, 1))}, 1);
  EXPECT_TRUE(torch::allclose(mean, expected, 1e-6, 1e-6));
  EXPECT_LE(mean.abs().select(1, 0).max().item<float>(), 1.0f);
  EXPECT_LE(mean.abs().select(1, 1).max().item<float>(), 2.0f);
  // log pi at the mean: -sum(log_std) - (d / 2) log(2 pi), with log_std = -0.5 in both entries.
  const auto at_mean = squashed.log_prob(obs, mean);
  EXPECT_NEAR(at_mean[0].item<float>(), 1.0 - std::log(2.0 * M_PI), 1e-5);
  // The deterministic action is the mean.
  const std::vector<double> o = {0.1, 0.2, -0.3};
  const auto action = squashed.act(o, learning::EpisodeHistory(0), true);
  EXPECT_NEAR(action[0], mean[1][0].item<float>(), 1e-6);
  EXPECT_NEAR(action[1], mean[1][1].item<float>(), 1e-6);
  config.pi_output = "relu";
  try {
    agents::Ppo bad(shape, config, 7);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "pi_output: unknown output 'relu' (allowed: tanh, linear)");
  }
}

TEST(SquashedGaussian, LogProbabilityMatchesTheDensityComputedDirectly) {
  // log N(u; m, s) - log(1 - tanh(u)^2), summed over two dimensions (values from the formula).
  const auto u = torch::tensor({{0.3, -1.2}}, torch::kFloat64);
  const auto mean = torch::tensor({{0.1, -1.0}}, torch::kFloat64);
  const auto log_std = torch::log(torch::tensor({{0.5, 2.0}}, torch::kFloat64));
  EXPECT_NEAR(learning::squashed_gaussian_log_prob(u, mean, log_std).item<double>(), -0.6468175833694562, 1e-12);
  EXPECT_NEAR(learning::squashed_gaussian_log_prob(u.slice(1, 0, 1), mean.slice(1, 0, 1), log_std.slice(1, 0, 1))
                  .item<double>(),
              -0.2171098127928467, 1e-12);
  // Stable far in the tails, where 1 - tanh(u)^2 underflows: log(1 - tanh^2) -> 2 (log 2 - |u|).
  const auto far = torch::tensor({{40.0}}, torch::kFloat64);
  const double gaussian = -0.5 * 0 - 0 - 0.5 * std::log(2 * M_PI);
  EXPECT_NEAR(learning::squashed_gaussian_log_prob(far, far, torch::zeros({1, 1}, torch::kFloat64)).item<double>(),
              gaussian - 2 * (std::log(2.0) - 40), 1e-9);
}

// The written-out forward_pass and backward_pass against autograd on the same modules: the same
// values and the same gradients (parameters and, for a critic, its action), in float32 as the
// agents run and in float64, where rounding cannot hide a wrong formula.
std::vector<torch::Tensor> gradients_of(torch::nn::Module& module) {
  std::vector<torch::Tensor> g;
  for (const auto& p : module.parameters()) g.push_back(p.grad().clone());
  for (auto& p : module.parameters()) p.mutable_grad() = torch::Tensor();
  return g;
}

void expect_close(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b, double tolerance) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_TRUE(torch::allclose(a[i], b[i], tolerance, tolerance))
        << "tensor " << i << ": largest difference " << (a[i] - b[i]).abs().max().item<double>();
}

class WrittenOutPasses : public ::testing::TestWithParam<torch::Dtype> {
 protected:
  double tolerance() const { return GetParam() == torch::kFloat64 ? 1e-12 : 1e-6; }
  torch::Tensor randn(std::vector<long> sizes) const { return torch::randn(sizes, torch::dtype(GetParam())); }
  const int B = 64, obs = 11, act = 3;
  const std::vector<int> hidden = {256, 256};
  const learning::ActionScale scale{{-1.0, -0.4, 0.0}, {1.0, 0.4, 2.0}};
};

TEST_P(WrittenOutPasses, OfTheCriticEqualAutograd) {
  torch::manual_seed(1);
  auto critic = std::make_shared<learning::MlpCritic>(obs, act, hidden);
  critic->to(GetParam());
  const torch::Tensor o = randn({B, obs}), a = randn({B, act}), weights = randn({B});
  const torch::Tensor leaf = a.clone().requires_grad_(true);
  const torch::Tensor q = critic->forward(o, leaf);
  (q * weights).sum().backward();
  const torch::Tensor action_grad = leaf.grad();
  const auto expected = gradients_of(*critic);

  // To rounding: the written-out pass calls the BLAS directly, and in double its result is not
  // autograd's bit for bit (in float it is).
  EXPECT_TRUE(torch::allclose(critic->forward_pass(o, a), q.detach(), tolerance(), tolerance()));
  const torch::Tensor written_action_grad = critic->backward_pass(weights, true, true);
  EXPECT_TRUE(torch::allclose(written_action_grad, action_grad, tolerance(), tolerance()));
  expect_close(gradients_of(*critic), expected, tolerance());
  // Held fixed (as in the actor's update): the action's gradient alone, no parameter gradients.
  critic->forward_pass(o, a);
  EXPECT_TRUE(torch::allclose(critic->backward_pass(weights, false, true), action_grad, tolerance(), tolerance()));
  for (const auto& p : critic->parameters()) EXPECT_FALSE(p.grad().defined());
}

TEST_P(WrittenOutPasses, OfTheMlpActorEqualAutograd) {
  torch::manual_seed(2);
  auto actor = std::make_shared<learning::MlpActor>(obs, act, hidden, scale);
  actor->to(GetParam());
  const torch::Tensor o = randn({B, obs}), weights = randn({B, act});
  const torch::Tensor action = actor->forward(o);
  (action * weights).sum().backward();
  const auto expected = gradients_of(*actor);
  EXPECT_TRUE(torch::equal(actor->forward_pass(o), action.detach()));
  // Written, not added to: a second backward_pass leaves the same gradients.
  actor->backward_pass(weights);
  actor->backward_pass(weights);
  expect_close(gradients_of(*actor), expected, tolerance());
}

TEST_P(WrittenOutPasses, OfTheSquashedGaussianActorEqualAutogradInDoublePrecision) {
  torch::manual_seed(3);
  learning::SquashedGaussianActor actor(obs, act, hidden, scale);
  {
    // Push two log_std entries outside [-20, 2], where the clamp stops their gradient.
    torch::NoGradGuard no_grad;
    for (auto& p : actor->named_parameters())
      if (p.key() == "log_std.bias") p.value().copy_(torch::tensor({0.0, 30.0, -40.0}));
  }
  actor->to(GetParam());
  const torch::Tensor o = randn({B, obs}), eps = randn({B, act});
  const torch::Tensor action_weights = randn({B, act}), log_prob_weights = randn({B});
  const learning::SquashedSample sample = actor->forward(o, eps);
  const learning::SquashedSample written = actor->forward_pass(o, eps);
  EXPECT_TRUE(torch::equal(written.action, sample.action.detach()));
  EXPECT_TRUE(torch::equal(written.log_prob, sample.log_prob.detach()));
  actor->backward_pass(action_weights, log_prob_weights);
  const auto written_gradients = gradients_of(*actor);
  // The reference is autograd in float64 on the same weights: SAC's backward is derived (z = eps
  // exactly), while autograd's chain differentiates z = (u - mean) exp(-log_std), which in
  // float32 cancels terms as large as exp(20) at a clamped log_std of -20.
  actor->to(torch::kFloat64);
  const auto as_double = [](const torch::Tensor& t) { return t.to(torch::kFloat64); };
  const learning::SquashedSample reference = actor->forward(as_double(o), as_double(eps));
  ((reference.action * as_double(action_weights)).sum() + (reference.log_prob * as_double(log_prob_weights)).sum())
      .backward();
  std::vector<torch::Tensor> expected = gradients_of(*actor);
  for (auto& g : expected) g = g.to(GetParam());
  expect_close(written_gradients, expected, GetParam() == torch::kFloat64 ? 1e-6 : 1e-4);
  // Parameters: the trunk's two layers, then the mean's and log_std's weight and bias.
  ASSERT_EQ(written_gradients.size(), 8u);
  EXPECT_TRUE(torch::equal(written_gradients[7].narrow(0, 1, 2), torch::zeros({2}, GetParam())));  // clamped
  EXPECT_TRUE(torch::equal(written_gradients[6].narrow(0, 1, 2), torch::zeros({2, 256}, GetParam())));
}

// LSTM-TD3's networks take the autograd defaults, with the same semantics: gradients written.
TEST(WrittenOutPasses, AutogradDefaultsWriteTheGradientsAndTheActionsGradient) {
  torch::manual_seed(4);
  agents::LstmCritic critic(3, 2, 8);
  learning::PolicyInput in;
  in.observation = torch::randn({4, 3});
  in.history_observation = torch::randn({4, 2, 3});
  in.history_action = torch::randn({4, 2, 2});
  in.history_length = torch::tensor({2, 1, 0, 2}, torch::kInt64);
  const torch::Tensor a = torch::randn({4, 2}), weights = torch::randn({4});
  const torch::Tensor leaf = a.clone().requires_grad_(true);
  (critic.forward(in, leaf) * weights).sum().backward();
  const torch::Tensor action_grad = leaf.grad();
  const auto expected = gradients_of(critic);
  for (int twice = 0; twice < 2; ++twice) {
    critic.forward_pass(in, a);
    EXPECT_TRUE(torch::allclose(critic.backward_pass(weights, true, true), action_grad));
  }
  expect_close(gradients_of(critic), expected, 1e-6);
  critic.forward_pass(in, a);
  EXPECT_TRUE(torch::allclose(critic.backward_pass(weights, false, true), action_grad));
  for (const auto& p : critic.parameters()) EXPECT_FALSE(p.grad().defined());
}

INSTANTIATE_TEST_SUITE_P(Dtypes, WrittenOutPasses, ::testing::Values(torch::kFloat32, torch::kFloat64),
                         [](const ::testing::TestParamInfo<torch::Dtype>& info) {
                           return info.param == torch::kFloat32 ? "float32" : "float64";
                         });

learning::PolicyInput history_input(const std::vector<std::vector<float>>& steps, int H, long length,
                                float padding) {
  learning::PolicyInput in;
  in.observation = torch::zeros({1, 2});
  in.history_observation = torch::full({1, H, 2}, padding);
  in.history_action = torch::full({1, H, 1}, padding);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    in.history_observation[0][i] = torch::tensor({steps[i][0], steps[i][1]});
    in.history_action[0][i][0] = steps[i][2];
  }
  in.history_length = torch::full({1}, length, torch::kInt64);
  return in;
}

TEST(LstmTd3, HistoriesAreReadAtTheirTrueLengthAndEmptyOnesGiveZeros) {
  torch::manual_seed(0);
  agents::HistoryEncoder encoder(2, 1, 128);
  const std::vector<std::vector<float>> two = {{0.1f, 0.2f, 0.3f}, {0.4f, 0.5f, 0.6f}};
  // Padding content and the padded size never matter, only the true steps.
  const auto a = encoder->forward(history_input(two, 5, 2, 0.0f));
  const auto b = encoder->forward(history_input(two, 5, 2, 7.0f));
  const auto c = encoder->forward(history_input(two, 2, 2, 0.0f));
  EXPECT_TRUE(torch::allclose(a, b));
  EXPECT_TRUE(torch::allclose(a, c));
  // A step outside the length (the previous episode's, say) is not read.
  const auto d = encoder->forward(history_input({{9, 9, 9}, {0.1f, 0.2f, 0.3f}}, 5, 0, 0.0f));
  EXPECT_TRUE(torch::equal(d, torch::zeros_like(d)));
  const auto e = encoder->forward(history_input({{0.1f, 0.2f, 0.3f}, {9, 9, 9}}, 5, 1, 0.0f));
  const auto f = encoder->forward(history_input({{0.1f, 0.2f, 0.3f}}, 5, 1, 0.0f));
  EXPECT_TRUE(torch::allclose(e, f));
  EXPECT_FALSE(torch::allclose(a, f));
}

// lstm_last_output computes what torch::nn::LSTM computes, read at each row's length: the same
// values and the same gradients for the input and all four parameters.
TEST(LstmLastOutput, MatchesTorchLstmReadAtEachLengthInValueAndGradient) {
  torch::manual_seed(3);
  const int B = 7, H = 5, in = 6, W = 8;
  torch::nn::LSTM lstm(torch::nn::LSTMOptions(in, W).batch_first(true));
  const torch::Tensor length = torch::tensor({5, 3, 0, 1, 5, 2, 4}, torch::kInt64);
  const torch::Tensor weights = torch::randn({B, W});  // a loss that weighs every output differently
  auto gradients = [&](const torch::Tensor& out, const torch::Tensor& x) {
    for (auto& p : lstm->parameters()) p.mutable_grad() = torch::Tensor();
    (out * weights).sum().backward();
    std::vector<torch::Tensor> g{x.grad()};
    for (const auto& p : lstm->parameters()) g.push_back(p.grad());
    return g;
  };
  const torch::Tensor x0 = torch::randn({B, H, in});
  const torch::Tensor x = x0.clone().requires_grad_(true), x_ref = x0.clone().requires_grad_(true);
  const torch::Tensor out = learning::lstm_last_output(x, length, lstm);
  const auto g = gradients(out, x);
  const torch::Tensor all = std::get<0>(lstm->forward(x_ref));
  const torch::Tensor index = torch::clamp(length - 1, 0).view({-1, 1, 1}).expand({-1, 1, W});
  const torch::Tensor expected = all.gather(1, index).squeeze(1) * (length > 0).to(torch::kFloat).unsqueeze(1);
  const auto g_ref = gradients(expected, x_ref);
  EXPECT_TRUE(torch::allclose(out, expected, 1e-5, 1e-6));
  EXPECT_TRUE(torch::equal(out[2], torch::zeros({W})));  // length 0
  ASSERT_EQ(g.size(), 5u);
  for (std::size_t i = 0; i < g.size(); ++i) EXPECT_TRUE(torch::allclose(g[i], g_ref[i], 1e-5, 1e-6)) << i;
  // Steps past a row's length get no gradient.
  EXPECT_TRUE(torch::equal(g[0][1].narrow(0, 3, 2), torch::zeros({2, in})));
  EXPECT_THROW(learning::lstm_last_output(x, torch::full({B}, H + 1, torch::kInt64), lstm), std::invalid_argument);
}

agents::AgentShape shape() { return {3, 2, {-1.0, -2.0}, {1.0, 2.0}}; }

learning::ReplayBuffer terminal_batch_source() {
  learning::ReplayBuffer replay(10, 3, 2);
  replay.add({{0.1, 0.2, 0.3}, {0.5, -0.5}, 4.0, {0.2, 0.3, 0.4}, true, false});
  return replay;
}

TEST(CriticTargets, ATerminalTransitionTargetsExactlyItsReward) {
  const auto batch = terminal_batch_source().windows({0}, 5, 0.99);
  agents::Td3 td3(shape(), agents::Td3Config{}, 1);
  EXPECT_FLOAT_EQ(td3.critic_target(batch).item<float>(), 4.0f);
  agents::Sac sac(shape(), agents::SacConfig{}, 1);
  EXPECT_FLOAT_EQ(sac.critic_target(batch).item<float>(), 4.0f);
}

// Feeds the same transitions to an agent; returns the next exploring actions.
void feed(agents::Agent& agent, int steps) {
  base::RandomStream rng(3);
  std::vector<double> obs = {0, 0, 0};
  for (int t = 0; t < steps; ++t) {
    std::vector<double> next = {rng.normal(), rng.normal(), rng.normal()};
    agent.observe({obs, {rng.uniform(-1, 1), rng.uniform(-2, 2)}, rng.normal(), next, t % 17 == 16, false});
    obs = next;
  }
}

std::vector<std::vector<double>> next_actions(agents::Agent& agent, int count) {
  learning::EpisodeHistory history(agent.history_length());
  std::vector<std::vector<double>> actions;
  std::vector<double> obs = {0.3, -0.2, 0.1};
  for (int i = 0; i < count; ++i) {
    actions.push_back(agent.act(obs, history, false));
    history.push(obs, actions.back());
    obs[0] += 0.1;
  }
  return actions;
}

class CheckpointRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(CheckpointRoundTrip, ResumesToTheSameNextActionsAndUpdates) {
  YAML::Node settings;
  settings["algo"] = GetParam();
  if (GetParam().rfind("ppo", 0) == 0) {
    settings["steps_per_epoch"] = 100;
    settings["hidden"] = std::vector<int>{16, 16};
  } else {
    settings["update_after"] = 0;
    settings["update_every"] = 5;
    settings["batch_size"] = 8;
    settings["replay_size"] = 1000;
    if (GetParam() != "lstm_td3") settings["hidden"] = std::vector<int>{16, 16};
  }
  const training::TrainConfig config = training::make_train_config(settings);
  auto original = training::make_agent(config, shape());
  feed(*original, 100);
  original->update();
  const std::string dir = ::testing::TempDir() + "checkpoint_" + GetParam();
  fs::remove_all(dir);
  fs::create_directories(dir);
  original->save(dir, "");
  feed(*original, 0);

  auto restored = training::make_agent(config, shape());
  restored->load(dir);
  EXPECT_EQ(next_actions(*original, 5), next_actions(*restored, 5));
  feed(*original, 100);
  feed(*restored, 100);
  EXPECT_EQ(original->update(), restored->update());
  EXPECT_EQ(next_actions(*original, 3), next_actions(*restored, 3));
}

// Every algorithm of the registry.
std::vector<std::string> every_algorithm() {
  std::vector<std::string> names;
  for (const auto& type : training::algorithm_types()) names.push_back(type.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Agents, CheckpointRoundTrip, ::testing::ValuesIn(every_algorithm()));

// The bytes of every file under `dir`, by path relative to it.
std::map<std::string, std::string> files_under(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) {
      std::ifstream in(entry.path(), std::ios::binary);
      files[fs::relative(entry.path(), dir).string()] =
          std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
  return files;
}

// The updates' own loops (Adam, Polyak, the passes) are as repeatable as libtorch's ops: the same
// seed and data give the same bits again, at the paper's network sizes.
class RepeatedRun : public ::testing::TestWithParam<std::string> {};

TEST_P(RepeatedRun, GivesTheSameBitsAgain) {
  YAML::Node settings;
  settings["algo"] = GetParam();
  if (GetParam().rfind("ppo", 0) == 0) {
    settings["steps_per_epoch"] = 200;
  } else {
    settings["update_after"] = 0;
    settings["update_every"] = 10;
    settings["replay_size"] = 1000;
  }
  const training::TrainConfig config = training::make_train_config(settings);
  std::vector<std::map<std::string, std::string>> checkpoints;
  std::vector<std::vector<agents::Metrics>> metrics(2);
  std::vector<std::vector<std::vector<double>>> actions;
  for (int run = 0; run < 2; ++run) {
    auto agent = training::make_agent(config, shape());
    for (int u = 0; u < 3; ++u) {
      feed(*agent, 200);
      metrics[run].push_back(agent->update());
    }
    const std::string dir = ::testing::TempDir() + "repeat_" + GetParam() + "_" + std::to_string(run);
    fs::remove_all(dir);
    fs::create_directories(dir);
    agent->save(dir, "");
    checkpoints.push_back(files_under(dir));
    actions.push_back(next_actions(*agent, 3));
  }
  EXPECT_EQ(metrics[0], metrics[1]);
  EXPECT_EQ(actions[0], actions[1]);
  ASSERT_EQ(checkpoints[0].size(), checkpoints[1].size());
  for (const auto& [path, bytes] : checkpoints[0]) {
    // torch::optim's archives (PPO's optimisers) name each state by its parameter's address,
    // which differs from one agent to the next; FlatAdam's hold the values alone.
    const bool named_by_address = GetParam().rfind("ppo", 0) == 0 && path.find("optimizer") != std::string::npos;
    if (!named_by_address) {
      EXPECT_TRUE(bytes == checkpoints[1][path]) << path;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Agents, RepeatedRun, ::testing::ValuesIn(every_algorithm()));

}  // namespace

namespace {

TEST(Sac, AutomaticAlphaMovesTowardsTheTargetEntropyAndIsCheckpointed) {
  agents::SacConfig config;
  config.automatic_alpha = true;
  config.loop.update_after = 0;
  config.loop.update_every = 20;
  config.loop.batch_size = 16;
  config.loop.replay_size = 1000;
  config.loop.hidden = {16, 16};
  agents::Sac sac(shape(), config, 2);
  feed(sac, 200);
  const agents::Metrics m = sac.update();
  EXPECT_NE(sac.alpha(), 0.2);
  EXPECT_DOUBLE_EQ(m.at("alpha"), sac.alpha());
  const std::string dir = ::testing::TempDir() + "checkpoint_sac_automatic_alpha";
  fs::remove_all(dir);
  fs::create_directories(dir);
  sac.save(dir, "");
  agents::Sac restored(shape(), config, 2);
  restored.load(dir);
  EXPECT_DOUBLE_EQ(restored.alpha(), sac.alpha());
  EXPECT_EQ(sac.update(), restored.update());
}

}  // namespace

#include "pomdp_rl/learning/flat_adam.h"
#include "pomdp_rl/learning/parameters.h"

namespace {

// FlatAdam's step is one pass of its own (flat_adam.cpp), not torch::optim::Adam's eight ops, so
// the two round differently: libtorch fuses some multiply-adds, FlatAdam none. Given the same
// gradients, they agree to float rounding at every step.
TEST(FlatAdam, StepsAsTorchAdamDoesToFloatRoundingAndSurvivesAModuleLoad) {
  torch::manual_seed(5);
  learning::Mlp a(3, std::vector<int>{64}, 2, learning::Activation::kRelu);
  learning::Mlp b(3, std::vector<int>{64}, 2, learning::Activation::kRelu);
  learning::copy_parameters(*b, *a);
  const double lr = 1e-2;
  torch::optim::Adam reference(a->parameters(), torch::optim::AdamOptions(lr));
  learning::FlatAdam flat(b->parameters(), lr);
  // The largest difference of any parameter in units in the last place of its value, or of the
  // step (about lr) where the value is smaller: the two roundings a step makes.
  const auto largest_difference_in_ulps = [&] {
    double largest = 0;
    for (std::size_t i = 0; i < a->parameters().size(); ++i) {
      const torch::Tensor magnitude = a->parameters()[i].abs().clamp_min(lr);
      const torch::Tensor ulp = torch::nextafter(magnitude, torch::full_like(magnitude, INFINITY)) - magnitude;
      largest = std::max(largest, ((a->parameters()[i] - b->parameters()[i]).abs() / ulp).max().item<double>());
    }
    return largest;
  };
  int steps_taken = 0;
  // The same gradients to both, drawn independently of the parameters, so that a difference
  // cannot grow through the gradients: what remains is each step's rounding. Some are tiny, where
  // eps and the square root's rounding count most.
  auto train = [&](int steps) {
    for (int s = 0; s < steps; ++s) {
      for (std::size_t i = 0; i < a->parameters().size(); ++i) {
        const auto shape = a->parameters()[i].sizes();
        const torch::Tensor g = torch::randn(shape) * torch::pow(10.0, -8 * torch::rand(shape));
        a->parameters()[i].mutable_grad() = g.clone();
        b->parameters()[i].mutable_grad().copy_(g);
      }
      reference.step();
      flat.step();
      ++steps_taken;
      // The first step parts them by the roundings of its half-dozen operations (2 units seen),
      // and each later one adds its own to the state it carries (10 units after 40 steps seen).
      const double ulps = largest_difference_in_ulps();
      ASSERT_LE(ulps, 4 + steps_taken) << "step " << steps_taken;
      if (steps_taken == 1 || steps_taken == 40) std::printf("after %d steps: %.0f ulps at most\n", steps_taken, ulps);
    }
  };
  train(20);
  // A module load gives the parameters new storage; regather() takes them back.
  const std::string path = ::testing::TempDir() + "flat_adam_module.pt";
  learning::save_module(*b, path);
  learning::load_module(*b, path);
  flat.regather();
  train(20);
}

// Polyak averaging as one pass: the value libtorch's mul_ and add_ give, to a unit in the last
// place (libtorch fuses the multiply-add, the pass does not).
TEST(PolyakUpdate, AveragesAsLibtorchDoesToFloatRounding) {
  torch::manual_seed(6);
  const torch::Tensor source = torch::randn({70000});
  torch::Tensor target = torch::randn({70000});
  const torch::Tensor expected = target * 0.995 + source * (1.0 - 0.995);
  learning::polyak_update(target, source, 0.995);
  const torch::Tensor magnitude = expected.abs();
  const torch::Tensor ulp = torch::nextafter(magnitude, torch::full_like(magnitude, INFINITY)) - magnitude;
  EXPECT_LE(((target - expected).abs() / ulp).max().item<double>(), 1.0);
  torch::Tensor shorter = torch::zeros({10});
  EXPECT_THROW(learning::polyak_update(shorter, source, 0.995), std::logic_error);
}

}  // namespace
