#include "pomdp_rl/training/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/base/state_io.h"
#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/base/yaml_file.h"
#include "pomdp_rl/environment/observed_environment.h"
#include "pomdp_rl/training/provenance.h"
#include "pomdp_rl/training/trained_run.h"

namespace pomdp_rl {
namespace training {
namespace fs = std::filesystem;
namespace {

EnvironmentConfig environment_config(const TrainConfig& c, const std::string& role) {
  EnvironmentConfig e;
  e.task = {task_source(c), c.model_path};
  e.variant = c.variant;
  e.reward = c.reward;
  e.seed = c.seed;
  e.role = role;
  return e;
}

YAML::Node config_file_node(const TrainConfig& config) {
  YAML::Node node = to_yaml(config);
  node["format_version"] = Trainer::kFormatVersion;
  return node;
}

// The evaluations in a progress.csv (step, mean, std and mean length of each row).
std::vector<EvaluationResult> read_evaluations(const std::string& path) {
  std::ifstream in(path);
  std::vector<EvaluationResult> evaluations;
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string field[4];
    for (auto& f : field) std::getline(fields, f, ',');
    EvaluationResult r;
    r.step = std::stol(field[0]);
    r.return_mean = std::stod(field[1]);
    r.return_std = std::stod(field[2]);
    r.length_mean = std::stod(field[3]);
    evaluations.push_back(r);
  }
  return evaluations;
}

// Refuses a record that would not fit on the disk of `out` (its nearest existing folder), before
// anything is written.
void check_record_fits(const TrainConfig& config, const std::string& out, std::size_t columns) {
  if (config.record_every == 0 || out.empty()) return;
  const std::uint64_t needed = TrainingRecord::raw_bytes(config.steps, config.record_every, columns);
  fs::path where = fs::absolute(out);
  while (!fs::exists(where) && where.has_parent_path() && where != where.parent_path()) where = where.parent_path();
  std::error_code error;
  const fs::space_info space = fs::space(where, error);
  if (!error && needed > space.available) {
    char text[320];
    std::snprintf(text, sizeof(text),
                  "record_every: a record of every %ld steps of %ld needs up to %.1f MB, more than the %.1f MB free "
                  "on %s; record less often or free space",
                  config.record_every, config.steps, needed / 1e6, space.available / 1e6, where.c_str());
    throw std::invalid_argument(text);
  }
}

std::string format_duration(double seconds) {
  const long s = static_cast<long>(seconds);
  char text[32];
  std::snprintf(text, sizeof(text), "%ldh%02ldm%02lds", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

}  // namespace

AgentShape agent_shape(const EnvironmentInterface& env) {
  return {static_cast<int>(env.observation_layout().size()), static_cast<int>(env.task_spec().action_size()),
          env.task_spec().action_low, env.task_spec().action_high};
}

std::unique_ptr<EnvironmentInterface> make_in_process_environment(const TrainConfig& config,
                                                                  const std::string& role) {
  return std::make_unique<Environment>(environment_config(config, role));
}

std::unique_ptr<EnvironmentInterface> agent_environment(const TrainConfig& config, const std::string& role,
                                                        const EnvironmentFactory& environments) {
  return with_observer(environments(config, role), config.observer, config.seed, role);
}

Trainer::Trainer(const TrainConfig& config, const std::string& out, bool resume,
                 const EnvironmentFactory& environments, const std::string& note)
    : config_(config),
      env_(agent_environment(config, "train", environments)),
      eval_env_(agent_environment(config, "eval", environments)),
      agent_(make_agent(config, agent_shape(*env_))),
      random_action_stream_(RandomStream::derived(config.seed, kRandomActionsStream)),
      history_(agent_->history_length()) {
  const std::vector<std::string> record_columns =
      TrainingRecord::columns(env_->task_spec(), env_->observation_layout());
  if (!resume) check_record_fits(config, out, record_columns.size());
  const YAML::Node defaults = to_yaml(make_train_config(YAML::Load("{algo: " + config.algo + "}")));
  settings_ = resolved_settings(config);
  folder_ = std::make_unique<RunFolder>(out, config_file_node(config), defaults, resume, agent_->metric_names(),
                                        config.record_every, record_columns,
                                        new_provenance(config, new_run_id(), note), config.task_file);
  if (resume) resume_from_checkpoint();
  else start_episode();
}

void Trainer::start_episode() {
  observation_ = env_->reset();
  history_.clear();
  episode_return_ = episode_learning_return_ = 0;
}

// The paper's loop: act (uniformly at random for the first steps), step, learn when due, and
// evaluate every eval_every steps.
void Trainer::run(std::ostream* progress, const std::function<bool(const EvaluationResult&)>& stop_when) {
  if (folder_->complete()) {
    if (progress) *progress << "run in " << folder_->path() << " is already complete\n";
    return;
  }
  run_start_ = std::chrono::steady_clock::now();
  ProgressLine line{run_start_, run_start_, step_};
  while (step_ < config_.steps) {
    train_step();
    if (agent_->update_due(step_)) update();
    if (step_ % config_.eval_every == 0 || step_ == config_.steps) {
      const EvaluationResult& r = evaluate_and_log();
      if (stop_when && stop_when(r)) break;
    }
    if (stop_flag_ && *stop_flag_ && step_ < config_.steps) {
      if (checkpointed_step_ != step_) write_checkpoint();
      preempted_ = true;
      if (progress) *progress << "stopped at step " << step_ << " on request; checkpoint written" << std::endl;
      return;
    }
    if (progress) print_progress(*progress, line);
  }
  folder_->mark_complete(step_);
}

void Trainer::train_step() {
  const TaskSpec& spec = env_->task_spec();
  std::vector<double> action(spec.action_size());
  if (step_ < agent_->random_steps()) {
    for (std::size_t u = 0; u < action.size(); ++u)
      action[u] = random_action_stream_.uniform(spec.action_low[u], spec.action_high[u]);
  } else {
    action = agent_->act(observation_, history_, false);
    for (double a : action)
      if (!std::isfinite(a)) throw TrainingFault("non-finite action at step " + std::to_string(step_));
  }
  // The record holds the true observation the action was chosen on: copy it before the step.
  TrainingRecord* record = folder_->record();
  const bool recorded = record && record->due(step_);
  std::vector<double> true_observation;
  if (recorded) true_observation = env_->last().true_observation;
  const Transition& t = env_->step(action);
  if (recorded) record->add(step_, t.step - 1, true_observation, observation_, action, t.original_reward);
  agent_->observe(Experience{observation_, action, t.reward, t.observation, t.terminated, t.truncated});
  history_.push(observation_, action);
  observation_ = t.observation;
  episode_return_ += t.original_reward;
  episode_learning_return_ += t.reward;
  ++step_;
  if (t.terminated || t.truncated) {
    const EpisodeRecord episode{step_, episodes_, t.step, episode_return_, episode_learning_return_,
                                t.terminated, t.truncated, t.unstable};
    folder_->episodes().append({CsvTable::field(episode.end_step), CsvTable::field(episode.episode),
                                CsvTable::field(episode.length), CsvTable::field(episode.return_),
                                CsvTable::field(episode.learning_return), CsvTable::field(episode.terminated),
                                CsvTable::field(episode.truncated), CsvTable::field(episode.unstable)});
    if (listener_.on_episode) listener_.on_episode(episode);
    ++episodes_;
    train_return_sum_ += episode_return_;
    ++train_episodes_;
    start_episode();
  }
}

void Trainer::update() {
  last_metrics_ = agent_->update();
  for (const auto& m : last_metrics_)
    if (!std::isfinite(m.second))
      throw TrainingFault(m.first + " is not finite at step " + std::to_string(step_) +
                          "; the run stops, its last checkpoint (" + folder_->path() + "/checkpoint) is from before");
}

const EvaluationResult& Trainer::evaluate_and_log() {
  evaluations_.push_back(evaluate());
  const EvaluationResult& r = evaluations_.back();
  const double wall = wall_time();
  std::vector<std::string> row = {
      CsvTable::field(step_), CsvTable::field(r.return_mean), CsvTable::field(r.return_std),
      CsvTable::field(r.length_mean),
      CsvTable::field(train_episodes_ > 0 ? train_return_sum_ / train_episodes_ : std::nan("")),
      CsvTable::field(train_episodes_)};
  for (const auto& name : agent_->metric_names())
    row.push_back(CsvTable::field(last_metrics_.count(name) ? last_metrics_.at(name) : std::nan("")));
  row.push_back(CsvTable::field(wall));
  row.push_back(CsvTable::field(step_ / std::max(wall, 1e-9)));
  folder_->progress().append(row);
  folder_->progress().flush();
  folder_->episodes().flush();
  train_return_sum_ = 0;
  train_episodes_ = 0;
  if (checkpoint_every_ == 0 || step_ % checkpoint_every_ == 0 || step_ == config_.steps) write_checkpoint();
  if (listener_.on_evaluation) listener_.on_evaluation(r, last_metrics_);
  return r;
}

void Trainer::print_progress(std::ostream& out, ProgressLine& line) const {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - line.last_print).count() <= 10 && step_ != config_.steps) return;
  line.last_print = now;
  const double elapsed = std::chrono::duration<double>(now - line.start).count();
  const double rate = (step_ - line.start_step) / std::max(elapsed, 1e-9);
  char text[256];
  std::snprintf(text, sizeof(text), "step %ld/%ld (%.1f%%)  %.0f steps/s  ETA %s", step_, config_.steps,
                100.0 * step_ / config_.steps, rate, format_duration((config_.steps - step_) / rate).c_str());
  out << text;
  // The learning's own figure between evaluations: the mean original return of the training
  // episodes finished since the last evaluation (what progress.csv's next row will hold).
  if (train_episodes_ > 0)
    out << "  train return " << train_return_sum_ / train_episodes_ << " (" << train_episodes_ << " episodes)";
  if (!evaluations_.empty())
    out << "  last eval " << evaluations_.back().return_mean << " +- " << evaluations_.back().return_std
        << " at step " << evaluations_.back().step;
  out << std::endl;
}

double Trainer::wall_time() const {
  return wall_time_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start_).count();
}

EpisodeScore run_deterministic_episode(Agent& agent, EnvironmentInterface& env) {
  EpisodeScore score;
  EpisodeHistory history(agent.history_length());
  std::vector<double> obs = env.reset();
  for (;;) {
    const std::vector<double> action = agent.act(obs, history, true);
    const Transition& t = env.step(action);
    history.push(obs, action);
    obs = t.observation;
    score.original_return += t.original_reward;  // scored with the original reward
    if (t.terminated || t.truncated) {
      score.length = t.step;
      return score;
    }
  }
}

YAML::Node read_settings_file(const std::string& path) {
  YAML::Node settings = load_yaml_file(path, "config");  // a repeated key is refused, naming its lines
  // An empty file (or one of comments only) would train every default without a word.
  if (!settings.IsMap() || settings.size() == 0)
    throw std::invalid_argument("config: " + path + " holds no options (expected a map of option: value, such as "
                                "task: hopper)");
  // A results folder's config.yaml reruns the run, if this build writes its format.
  if (settings.IsMap() && settings["format_version"]) {
    const std::string version = YAML::Dump(settings["format_version"]);
    if (version != std::to_string(Trainer::kFormatVersion))
      throw std::invalid_argument("format_version: " + path + " has version " + version + ", this build reads " +
                                  std::to_string(Trainer::kFormatVersion));
    settings.remove("format_version");
  }
  return settings;
}

YAML::Node read_run_settings(const std::string& folder) {
  const std::string path = folder + "/config.yaml";
  if (!fs::exists(path)) throw std::invalid_argument(path + ": not found (not a results folder of the train tool?)");
  YAML::Node settings = load_yaml_file(path, "config");
  settings.remove("format_version");
  // The run's copy of its task file is where config.yaml says, in the folder.
  if (settings["task_file"] && settings["task_file"].IsScalar() && fs::path(settings["task_file"].Scalar()).is_relative())
    settings["task_file"] = (fs::path(folder) / settings["task_file"].Scalar()).string();
  return settings;
}

EvaluationResult Trainer::evaluate() {
  EvaluationResult r;
  r.step = step_;
  std::vector<double> returns;
  for (int e = 0; e < config_.eval_episodes; ++e) {
    const EpisodeScore score = run_deterministic_episode(*agent_, *eval_env_);
    r.length_mean += static_cast<double>(score.length) / config_.eval_episodes;
    returns.push_back(score.original_return);
  }
  for (double x : returns) r.return_mean += x / returns.size();
  for (double x : returns) r.return_std += (x - r.return_mean) * (x - r.return_mean) / returns.size();
  r.return_std = std::sqrt(r.return_std);
  r.returns = returns;
  return r;
}

void check_checkpoint_every(long steps, const TrainConfig& config) {
  if (steps < 0 || (steps > 0 && steps % config.eval_every != 0))
    throw std::invalid_argument("checkpoint-every: must be 0 (every evaluation) or a multiple of eval_every (" +
                                std::to_string(config.eval_every) + "), got " + std::to_string(steps));
}

void Trainer::set_checkpoint_every(long steps) {
  check_checkpoint_every(steps, config_);
  checkpoint_every_ = steps;
}

void Trainer::write_checkpoint() {
  const auto start = std::chrono::steady_clock::now();
  const std::string next = folder_->begin_checkpoint();
  try {
    agent_->save(next, last_checkpoint_);
    YAML::Node state;
    state["format_version"] = kFormatVersion;
    state["checkpoint_version"] = kCheckpointVersion;
    // Whose it is: the run (provenance.yaml's id) and its settings by content, checked on resume.
    state["run_id"] = folder_->run_id();
    state["provenance_crc32"] = provenance_digest(folder_->path());
    state["settings"] = settings_;
    state["step"] = step_;
    state["episodes"] = episodes_;
    state["train_return_sum"] = train_return_sum_;
    state["train_episodes"] = train_episodes_;
    state["wall_time_s"] = wall_time();
    state["random_actions"] = random_action_stream_.save_state();
    if (folder_->record()) state["record_bytes"] = folder_->record()->flush();  // the rows up to this step
    folder_->write_extents(state);  // the tables' rows up to this step (flushed by begin_checkpoint)
    write_file(next + "/train_env.state", env_->save_state());
    write_file(next + "/eval_env.state", eval_env_->save_state());
    write_file(next + "/episode.state", episode_state());
    write_file(next + "/" + kStateFile, YAML::Dump(state));
    // What this checkpoint wrote: its files but those linked from the last one.
    for (const auto& entry : fs::directory_iterator(next))
      if (entry.is_regular_file() && entry.hard_link_count() == 1) checkpoints_.bytes += entry.file_size();
    last_checkpoint_ = folder_->commit_checkpoint();
  } catch (...) {
    folder_->abandon_checkpoint();  // the last complete checkpoint stays, and nothing beside it
    throw;
  }
  checkpointed_step_ = step_;
  ++checkpoints_.count;
  checkpoints_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void Trainer::resume_from_checkpoint() {
  // What every reader of a run folder checks (trained_run.h), now under the folder's lock.
  const VerifiedCheckpoint found = verify_run_folder(folder_->path(), config_);
  const std::string& dir = found.dir;
  if (dir.empty()) {
    // Killed before the first evaluation: nothing to keep but the config; start over.
    folder_->resume_at(0, YAML::Node());
    start_episode();
    return;
  }
  folder_->resume_from(dir, found.manifest);
  const YAML::Node& state = found.state;
  last_checkpoint_ = dir;
  checkpointed_step_ = state["step"].as<long>();
  agent_->load(dir);
  step_ = state["step"].as<long>();
  episodes_ = state["episodes"].as<long>();
  train_return_sum_ = state["train_return_sum"].as<double>();
  train_episodes_ = state["train_episodes"].as<long>();
  wall_time_before_ = state["wall_time_s"].as<double>();
  random_action_stream_.load_state(state["random_actions"].as<std::string>());
  // The episode in progress goes on where it was: the resumed run is the uninterrupted one.
  if (!fs::exists(dir + "/episode.state"))
    throw std::invalid_argument("checkpoint: " + dir + " holds no episode state (written by an older build); "
                                "start the run again in a new folder");
  env_->load_state(load_text(dir + "/train_env.state"));
  eval_env_->load_state(load_text(dir + "/eval_env.state"));
  load_episode_state(load_text(dir + "/episode.state"), dir + "/episode.state");
  folder_->resume_at(step_, state);
  evaluations_ = read_evaluations(folder_->progress().path());
}

std::string Trainer::episode_state() const {
  StateWriter out;
  out.put_vector(observation_);
  out.put<std::uint64_t>(history_.pairs().size());
  for (const auto& [observation, action] : history_.pairs()) {
    out.put_vector(observation);
    out.put_vector(action);
  }
  out.put(episode_return_);
  out.put(episode_learning_return_);
  out.put<std::uint64_t>(last_metrics_.size());
  for (const auto& [name, value] : last_metrics_) {
    out.put_string(name);
    out.put(value);
  }
  return out.bytes();
}

void Trainer::load_episode_state(const std::string& bytes, const std::string& path) {
  StateReader in(bytes, path);
  observation_ = in.get_vector<double>();
  history_.clear();
  for (auto n = in.get<std::uint64_t>(); n > 0; --n) {
    const std::vector<double> observation = in.get_vector<double>();
    history_.push(observation, in.get_vector<double>());
  }
  episode_return_ = in.get<double>();
  episode_learning_return_ = in.get<double>();
  last_metrics_.clear();
  for (auto n = in.get<std::uint64_t>(); n > 0; --n) {
    const std::string name = in.get_string();
    last_metrics_[name] = in.get<double>();
  }
  in.expect_end();
}

}  // namespace training
}  // namespace pomdp_rl
