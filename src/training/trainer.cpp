#include "pomdp_rl/training/trainer.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <sstream>

#include "pomdp_rl/core/state_io.h"

namespace pomdp_rl {
namespace core {
namespace fs = std::filesystem;
namespace {

EnvironmentConfig environment_config(const TrainConfig& c, const std::string& role) {
  EnvironmentConfig e;
  e.task = {c.task, c.model_path};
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

// Keeps the header and the whole rows whose first column (a step) is at most `step`. A row cut
// off by a kill (no newline, or fewer columns than the header) goes, whatever its first field.
void truncate_csv(const std::string& path, long step) {
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  std::string kept;
  long columns = -1;
  for (std::size_t begin = 0, end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1) {
    const std::string line = text.substr(begin, end - begin);
    const long fields = std::count(line.begin(), line.end(), ',') + 1;
    if (columns < 0) {
      columns = fields;
      kept += line + "\n";
      continue;
    }
    if (fields == columns && std::stol(line.substr(0, line.find(','))) <= step) kept += line + "\n";
  }
  save_text(kept, path);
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
  if (config.record_every == 0) return;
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

FolderLock::FolderLock(const std::string& folder) {
  const std::string path = folder + "/.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::invalid_argument("out: cannot write in " + folder + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = "";
    const ssize_t n = ::pread(fd_, holder, sizeof(holder) - 1, 0);
    holder[std::max<ssize_t>(n, 0)] = '\0';
    ::close(fd_);
    fd_ = -1;
    std::string pid(holder);
    pid.erase(pid.find_last_not_of(" \n") + 1);
    throw std::invalid_argument("out: " + folder + " is being written by another run (process " +
                                (pid.empty() ? std::string("unknown") : pid) +
                                " holds its lock); wait for it to end or use another folder");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size()))
    throw std::invalid_argument("out: cannot write in " + folder + ": " + std::strerror(errno));
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

Trainer::Trainer(const TrainConfig& config, const std::string& out, bool resume,
                 const EnvironmentFactory& environments)
    : config_(config),
      out_(out),
      env_(environments(config, "train")),
      eval_env_(environments(config, "eval")),
      agent_(make_agent(config, agent_shape(*env_))),
      random_action_stream_(RandomStream::derived(config.seed, "train/random_actions")),
      history_(agent_->history_length()) {
  if (out.empty()) throw std::invalid_argument("out: a results folder is required");
  if (fs::exists(out) && !fs::is_directory(out))
    throw std::invalid_argument("out: " + out + " is a file, not a results folder");
  const std::string config_path = out + "/config.yaml";
  const std::string wanted = YAML::Dump(config_file_node(config));
  const std::vector<std::string> record_columns =
      TrainingRecord::columns(env_->task_spec(), env_->observation_layout());
  if (!resume) check_record_fits(config, out, record_columns.size());
  const auto open_record = [&] {
    if (config.record_every > 0)
      record_ = std::make_unique<TrainingRecord>(out, config.record_every, record_columns);
  };
  if (resume) {
    if (!fs::exists(config_path)) throw std::invalid_argument("out: no run to resume in " + out);
    lock_ = std::make_unique<FolderLock>(out);
    const YAML::Node existing = YAML::LoadFile(config_path);
    const YAML::Node mine = config_file_node(config);
    for (const auto& kv : mine) {
      const std::string key = kv.first.as<std::string>();
      if (!existing[key] || YAML::Dump(existing[key]) != YAML::Dump(kv.second))
        throw std::invalid_argument(key + ": the run in " + out + " has " +
                                    (existing[key] ? YAML::Dump(existing[key]) : std::string("no value")) +
                                    ", this config " + YAML::Dump(kv.second) +
                                    " (a checkpoint resumes only its own config and version)");
    }
    open_record();
    resume_from_checkpoint();
    progress_csv_.open(out + "/progress.csv", std::ios::app);
    episodes_csv_.open(out + "/episodes.csv", std::ios::app);
  } else {
    const auto holds_a_run = [&] {
      if (fs::exists(config_path))
        throw std::invalid_argument("out: " + out + " already holds a run; use --resume or another folder");
    };
    holds_a_run();
    std::error_code error;
    fs::create_directories(out, error);
    if (error) throw std::invalid_argument("out: cannot create " + out + ": " + error.message());
    lock_ = std::make_unique<FolderLock>(out);
    holds_a_run();  // a run that started here while this one was being set up
    save_text(wanted, config_path);
    open_record();
    progress_csv_.open(out + "/progress.csv", std::ios::trunc);
    progress_csv_ << "step,eval_return_mean,eval_return_std,eval_length_mean,train_return_mean,train_episodes";
    for (const auto& name : agent_->metric_names()) progress_csv_ << "," << name;
    progress_csv_ << ",wall_time_s,wall_steps_per_s\n";
    episodes_csv_.open(out + "/episodes.csv", std::ios::trunc);
    episodes_csv_ << "end_step,episode,length,return,learning_return,terminated,truncated,unstable\n";
    progress_csv_.flush();
    episodes_csv_.flush();
    start_episode();
  }
}

void Trainer::start_episode() {
  observation_ = env_->reset();
  history_.clear();
  episode_return_ = episode_learning_return_ = 0;
}

void Trainer::run(std::ostream* progress, const std::function<bool(const EvaluationResult&)>& stop_when) {
  if (fs::exists(out_ + "/COMPLETE")) {
    if (progress) *progress << "run in " << out_ << " is already complete\n";
    return;
  }
  run_start_ = std::chrono::steady_clock::now();
  const auto start = run_start_;
  const long start_step = step_;
  auto last_print = start;
  const TaskSpec& spec = env_->task_spec();
  std::vector<double> action(spec.action_size());
  while (step_ < config_.steps) {
    if (step_ < agent_->random_steps()) {
      for (std::size_t u = 0; u < action.size(); ++u)
        action[u] = random_action_stream_.uniform(spec.action_low[u], spec.action_high[u]);
    } else {
      action = agent_->act(observation_, history_, false);
      for (double a : action)
        if (!std::isfinite(a)) throw TrainingFault("non-finite action at step " + std::to_string(step_));
    }
    // The record holds the true observation the action was chosen on: copy it before the step.
    const bool recorded = record_ && record_->due(step_);
    std::vector<double> true_observation;
    if (recorded) true_observation = env_->last().true_observation;
    const Transition& t = env_->step(action);
    if (recorded) record_->add(step_, t.step - 1, true_observation, observation_, action, t.original_reward);
    Experience e{observation_, action, t.reward, t.observation, t.terminated, t.truncated};
    agent_->observe(e);
    history_.push(observation_, action);
    observation_ = t.observation;
    episode_return_ += t.original_reward;
    episode_learning_return_ += t.reward;
    ++step_;
    if (t.terminated || t.truncated) {
      const EpisodeRecord record{step_, episodes_, t.step, episode_return_, episode_learning_return_,
                                 t.terminated, t.truncated, t.unstable};
      episodes_csv_ << record.end_step << "," << record.episode << "," << record.length << "," << record.return_
                    << "," << record.learning_return << "," << record.terminated << "," << record.truncated
                    << "," << record.unstable << "\n";
      if (listener_.on_episode) listener_.on_episode(record);
      ++episodes_;
      train_return_sum_ += episode_return_;
      ++train_episodes_;
      start_episode();
    }
    if (agent_->update_due(step_)) {
      last_metrics_ = agent_->update();
      for (const auto& m : last_metrics_)
        if (!std::isfinite(m.second))
          throw TrainingFault(m.first + " is not finite at step " + std::to_string(step_) +
                              "; the run stops, its last checkpoint (" + out_ + "/checkpoint) is from before");
    }
    if (step_ % config_.eval_every == 0 || step_ == config_.steps) {
      const EvaluationResult r = evaluate();
      evaluations_.push_back(r);
      const double wall = wall_time();
      progress_csv_ << step_ << "," << r.return_mean << "," << r.return_std << "," << r.length_mean << ","
                    << (train_episodes_ > 0 ? train_return_sum_ / train_episodes_ : std::nan("")) << ","
                    << train_episodes_;
      for (const auto& name : agent_->metric_names())
        progress_csv_ << "," << (last_metrics_.count(name) ? last_metrics_.at(name) : std::nan(""));
      progress_csv_ << "," << wall << "," << step_ / std::max(wall, 1e-9) << "\n";
      progress_csv_.flush();
      episodes_csv_.flush();
      train_return_sum_ = 0;
      train_episodes_ = 0;
      if (checkpoint_every_ == 0 || step_ % checkpoint_every_ == 0 || step_ == config_.steps) write_checkpoint();
      if (listener_.on_evaluation) listener_.on_evaluation(r, last_metrics_);
      if (stop_when && stop_when(r)) break;
    }
    if (stop_flag_ && *stop_flag_ && step_ < config_.steps) {
      if (checkpointed_step_ != step_) write_checkpoint();
      preempted_ = true;
      if (progress) *progress << "stopped at step " << step_ << " on request; checkpoint written" << std::endl;
      return;
    }
    const auto now = std::chrono::steady_clock::now();
    if (progress && (std::chrono::duration<double>(now - last_print).count() > 10 || step_ == config_.steps)) {
      last_print = now;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      const double rate = (step_ - start_step) / std::max(elapsed, 1e-9);
      char line[256];
      std::snprintf(line, sizeof(line), "step %ld/%ld (%.1f%%)  %.0f steps/s  ETA %s", step_, config_.steps,
                    100.0 * step_ / config_.steps, rate, format_duration((config_.steps - step_) / rate).c_str());
      *progress << line;
      if (!evaluations_.empty())
        *progress << "  last eval " << evaluations_.back().return_mean << " +- " << evaluations_.back().return_std
                  << " at step " << evaluations_.back().step;
      *progress << std::endl;
    }
  }
  progress_csv_.flush();
  episodes_csv_.flush();
  save_text("step: " + std::to_string(step_) + "\n", out_ + "/COMPLETE");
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
  YAML::Node settings;
  try {
    settings = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("config: cannot read " + path + ": " + e.what());
  }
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
  YAML::Node settings = YAML::LoadFile(path);
  settings.remove("format_version");
  return settings;
}

std::unique_ptr<Agent> load_trained_agent(const std::string& folder, const TrainConfig& config,
                                          const AgentShape& shape) {
  const std::string checkpoint = folder + "/checkpoint";
  if (!fs::exists(checkpoint))
    throw std::invalid_argument(checkpoint + ": not found (the run has not evaluated yet, or its checkpoint was removed)");
  std::unique_ptr<Agent> agent = make_agent(config, shape);
  agent->load(checkpoint);
  return agent;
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

void Trainer::set_checkpoint_every(long steps) {
  if (steps < 0 || (steps > 0 && steps % config_.eval_every != 0))
    throw std::invalid_argument("checkpoint-every: must be 0 (every evaluation) or a multiple of eval_every (" +
                                std::to_string(config_.eval_every) + "), got " + std::to_string(steps));
  checkpoint_every_ = steps;
}

void Trainer::write_checkpoint() {
  // The results files hold every row up to this step before the checkpoint that vouches for it.
  progress_csv_.flush();
  episodes_csv_.flush();
  const auto start = std::chrono::steady_clock::now();
  const std::string next = out_ + "/checkpoint.new", current = out_ + "/checkpoint", old = out_ + "/checkpoint.old";
  fs::remove_all(next);
  fs::create_directories(next);
  agent_->save(next, last_checkpoint_);
  YAML::Node state;
  state["format_version"] = kFormatVersion;
  state["checkpoint_version"] = kCheckpointVersion;
  state["step"] = step_;
  state["episodes"] = episodes_;
  state["train_return_sum"] = train_return_sum_;
  state["train_episodes"] = train_episodes_;
  state["wall_time_s"] = wall_time();
  state["random_actions"] = random_action_stream_.save_state();
  if (record_) state["record_bytes"] = record_->flush();  // the rows up to this step, before the checkpoint
  save_text(env_->save_state(), next + "/train_env.state");
  save_text(eval_env_->save_state(), next + "/eval_env.state");
  save_text(episode_state(), next + "/episode.state");
  // Written last: its presence marks the checkpoint complete.
  save_text(YAML::Dump(state), next + "/trainer_state.yaml");
  // What this checkpoint wrote: its files but those linked from the last one.
  for (const auto& entry : fs::directory_iterator(next))
    if (entry.is_regular_file() && entry.hard_link_count() == 1) checkpoints_.bytes += entry.file_size();
  // Swap in the new checkpoint: a kill at any moment leaves a complete one in place.
  fs::remove_all(old);
  if (fs::exists(current)) fs::rename(current, old);
  fs::rename(next, current);
  fs::remove_all(old);
  last_checkpoint_ = current;
  checkpointed_step_ = step_;
  ++checkpoints_.count;
  checkpoints_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void Trainer::resume_from_checkpoint() {
  std::string dir = out_ + "/checkpoint";
  if (!fs::exists(dir + "/trainer_state.yaml") && fs::exists(out_ + "/checkpoint.old/trainer_state.yaml"))
    dir = out_ + "/checkpoint.old";  // killed between the two renames
  if (!fs::exists(dir + "/trainer_state.yaml")) {
    // Killed before the first evaluation: nothing to keep but the config; start over.
    if (record_) record_->resume(0);
    truncate_csv(out_ + "/progress.csv", 0);
    truncate_csv(out_ + "/episodes.csv", 0);
    start_episode();
    return;
  }
  const YAML::Node state = YAML::LoadFile(dir + "/trainer_state.yaml");
  last_checkpoint_ = dir;
  checkpointed_step_ = state["step"].as<long>();
  if (state["format_version"].as<int>() != kFormatVersion)
    throw std::invalid_argument("checkpoint: format version " + state["format_version"].as<std::string>() +
                                ", this build reads " + std::to_string(kFormatVersion));
  const int checkpoint_version = state["checkpoint_version"] ? state["checkpoint_version"].as<int>() : 2;
  if (checkpoint_version != kCheckpointVersion)
    throw std::invalid_argument("checkpoint: " + dir + " has checkpoint format " + std::to_string(checkpoint_version) +
                                (checkpoint_version < kCheckpointVersion ? " (its state stored by position)" : "") +
                                ", this build reads format " + std::to_string(kCheckpointVersion) +
                                " (stored by name); resume it with the build that wrote it, or start it again");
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
  if (record_) {
    if (!state["record_bytes"])
      throw std::invalid_argument("record_every: " + dir + " has no record size (written without a record)");
    record_->resume(state["record_bytes"].as<std::uint64_t>());
  }
  truncate_csv(out_ + "/progress.csv", step_);
  truncate_csv(out_ + "/episodes.csv", step_);
  evaluations_ = read_evaluations(out_ + "/progress.csv");
  fs::remove(out_ + "/COMPLETE");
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

}  // namespace core
}  // namespace pomdp_rl
