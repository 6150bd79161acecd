// The paper's training loop, in-process: random actions for start_steps, updates when the agent
// says so, evaluation every eval_every steps with eval_episodes deterministic episodes on a
// separate task instance with the same transform chain, scored with the original reward.
//
// Results folder: config.yaml (enough to rerun), progress.csv (one row per evaluation),
// episodes.csv (one row per training episode), checkpoint/ (the latest, written at every
// evaluation, atomically), and COMPLETE once the run has finished. Columns measuring wall-clock
// time start with "wall_"; every other column is a function of the config and seed alone.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <chrono>
#include <csignal>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "pomdp_rl/environment/environment.h"
#include "pomdp_rl/training/train_config.h"
#include "pomdp_rl/training/run_folder.h"

namespace pomdp_rl {
namespace training {

// A non-finite loss or action: training stops; the last checkpoint predates the fault.
class TrainingFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EvaluationResult {
  long step = 0;
  double return_mean = 0, return_std = 0, length_mean = 0;
  std::vector<double> returns;  // of each evaluation episode
};

// One finished training episode, as episodes.csv records it.
struct EpisodeRecord {
  long end_step = 0;  // training steps so far
  long episode = 0;
  int length = 0;
  double return_ = 0, learning_return = 0;
  bool terminated = false, truncated = false, unstable = false;
};

// Where a run's environments come from: by default two in-process Environments (roles "train"
// and "eval"); the ROS agent node gives its topic-backed ones.
using EnvironmentFactory =
    std::function<std::unique_ptr<EnvironmentInterface>(const TrainConfig& config, const std::string& role)>;
std::unique_ptr<EnvironmentInterface> make_in_process_environment(const TrainConfig& config,
                                                                  const std::string& role);

// The environment an agent of `config` acts on: the factory's environment of `role`, seen
// through the run's observer (what the agent's networks read); the factory's own without one.
std::unique_ptr<EnvironmentInterface> agent_environment(const TrainConfig& config, const std::string& role,
                                                        const EnvironmentFactory& environments = make_in_process_environment);

// The agent's input and output sizes for an environment.
AgentShape agent_shape(const EnvironmentInterface& env);

// One episode of the agent's deterministic policy on `env`, without learning, as evaluations
// run it: its return under the original reward and its length.
struct EpisodeScore {
  double original_return = 0;
  int length = 0;
};
EpisodeScore run_deterministic_episode(Agent& agent, EnvironmentInterface& env);

// The options in a YAML file of option: value, such as config/train/*.yaml or a results
// folder's config.yaml (whose format_version must be this build's; it is checked and dropped).
// Throws std::invalid_argument naming "config" or "format_version".
YAML::Node read_settings_file(const std::string& path);
// The options of the run in a results folder, from its config.yaml (without the format
// version); throws std::invalid_argument when the folder holds no run.
YAML::Node read_run_settings(const std::string& folder);
// Verifying a run folder, playing and exporting its checkpoint: training/trained_run.h.

// Told of each finished episode and evaluation as it is written (to publish summaries).
struct TrainerListener {
  std::function<void(const EpisodeRecord&)> on_episode;
  std::function<void(const EvaluationResult&, const Metrics&)> on_evaluation;
};

// Throws std::invalid_argument naming "checkpoint-every" unless `steps` is 0 or a multiple of
// config.eval_every (what Trainer::set_checkpoint_every takes), so a tool can refuse it before
// a results folder is written.
void check_checkpoint_every(long steps, const TrainConfig& config);

class Trainer {
 public:
  // Creates `out` (it must not hold a run yet) or, with resume, continues the run there from
  // its checkpoint, and holds the folder's lock until destroyed. Throws std::invalid_argument
  // when `out` is a file, cannot be written, holds another config or version, or is locked.
  // `note`, when given, goes into a new run's provenance.yaml (a sweep records there that it was
  // told to add the run to a tree of another build).
  Trainer(const TrainConfig& config, const std::string& out, bool resume = false,
          const EnvironmentFactory& environments = make_in_process_environment, const std::string& note = "");

  void set_listener(const TrainerListener& listener) { listener_ = listener; }

  // Trains to config.steps, or until `stop_when` holds for an evaluation (the run then ends
  // early and is marked complete). `progress` receives a line now and then (nullptr: silent).
  void run(std::ostream* progress = nullptr,
           const std::function<bool(const EvaluationResult&)>& stop_when = nullptr);

  // A flag (set by a signal handler) that asks the run to stop: at the next step boundary it
  // writes a checkpoint and run() returns, the run not complete; preempted() then says so.
  // `--resume` continues it exactly where it stopped.
  void set_stop_flag(const volatile std::sig_atomic_t* flag) { stop_flag_ = flag; }
  // Checkpoints at every evaluation (0, the default) or at the evaluations every `steps` steps
  // (a multiple of eval_every), and at the end. Fewer checkpoints write fewer network bytes; a
  // kill then loses more steps to recompute (the results are the same: resume is exact), and a
  // signal still checkpoints where the run is. Throws std::invalid_argument for other values.
  void set_checkpoint_every(long steps);
  bool preempted() const { return preempted_; }

  // Every evaluation of the run, those before a resume included (read back from progress.csv,
  // without the per-episode returns).
  const std::vector<EvaluationResult>& evaluations() const { return evaluations_; }
  // What this process's checkpoints cost: how many, the bytes they wrote (files linked from the
  // previous checkpoint not counted) and the seconds spent writing them.
  struct CheckpointTotals {
    long count = 0;
    double bytes = 0, seconds = 0;
  };
  const CheckpointTotals& checkpoint_totals() const { return checkpoints_; }
  long step() const { return step_; }
  Agent& agent() { return *agent_; }

  // 2: the control cost on the action as sent, PPO's pi_output, checkpoints of the episode in
  // progress (exact resume).
  static constexpr int kFormatVersion = 2;
  // The checkpoint's own format, in its trainer_state.yaml. 3: every piece stored by name
  // (the optimisers' state, PPO's epoch in progress, the agents' random streams and counters);
  // a checkpoint of an older format is refused, naming both formats. 4: a manifest of every
  // file's size and CRC-32 (CheckpointManifest), verified before a resume. 5: the run it belongs
  // to (run id and settings by content) and the tables' extents (bytes and CRC-32), refused on
  // resume when they are not the folder's. 6: the CRC-32 of provenance.yaml's recorded fields,
  // and the model's named files (includes, meshes) among the settings by content.
  static constexpr int kCheckpointVersion = 6;
  // The checkpoint's counters and random streams (its manifest is written after it).
  static constexpr const char* kStateFile = "trainer_state.yaml";

 private:
  // Where a progress line was last printed, and the rate's start.
  struct ProgressLine {
    std::chrono::steady_clock::time_point start, last_print;
    long start_step = 0;
  };
  // One environment step: the action (random for the first steps), the record, the replay, the
  // episode's end.
  void train_step();
  // One update of the agent; a non-finite metric is a fault.
  void update();
  // An evaluation: its row of progress.csv, a checkpoint when due, the listener.
  const EvaluationResult& evaluate_and_log();
  void print_progress(std::ostream& out, ProgressLine& line) const;
  EvaluationResult evaluate();
  void write_checkpoint();
  void resume_from_checkpoint();
  // The trainer's part of the episode in progress (observation, history, returns so far) and
  // the last update's metrics, for checkpoints.
  std::string episode_state() const;
  void load_episode_state(const std::string& bytes, const std::string& path);
  void start_episode();
  double wall_time() const;  // seconds of training, resumed runs included

  TrainConfig config_;
  YAML::Node settings_;  // resolved_settings(config_): what the checkpoints bind the run to
  std::unique_ptr<RunFolder> folder_;  // the only writer of the results folder
  std::string last_checkpoint_;  // the folder of the checkpoint written or loaded last ("" before any)
  long checkpointed_step_ = -1;  // the step of that checkpoint
  long checkpoint_every_ = 0;
  CheckpointTotals checkpoints_;
  std::unique_ptr<EnvironmentInterface> env_, eval_env_;
  TrainerListener listener_;
  std::unique_ptr<Agent> agent_;
  RandomStream random_action_stream_;
  EpisodeHistory history_;
  std::vector<double> observation_;
  std::vector<EvaluationResult> evaluations_;
  Metrics last_metrics_;
  const volatile std::sig_atomic_t* stop_flag_ = nullptr;
  bool preempted_ = false;
  long step_ = 0;
  long episodes_ = 0;
  double episode_return_ = 0, episode_learning_return_ = 0;
  double train_return_sum_ = 0;  // of the episodes finished since the last evaluation
  long train_episodes_ = 0;
  double wall_time_before_ = 0;  // seconds spent before a resume
  std::chrono::steady_clock::time_point run_start_ = std::chrono::steady_clock::now();
};

}  // namespace training
}  // namespace pomdp_rl
