// A trained actor to deploy, with no libtorch and no learning: the deterministic action of a
// policy file (`rosrun pomdp_rl export RUN_DIR`), computed with Eigen.
//
// Policy file, format version 2 (docs/ros.md). A text header, one field per line, then the
// weights as raw bytes:
//   pomdp_rl_policy 2
//   task hopper                      the task it was trained on
//   algorithm mtd3                   the run's algo (one export_policy takes)
//   variant rn:sigma=0.1             the run's variant (what the observations went through)
//   observer kf:q=0.01,r=0.01        the run's observer (degradation/observers.h), or none
//   observation 11                   then 11 lines "<entry name> <position|velocity|other>": the
//                                    observation the policy is given, before its observer
//   action 3
//   low -1 -1 -1                     the action bounds (%.17g)
//   high 1 1 1
//   output tanh                      tanh: a = (high+low)/2 + (high-low)/2 tanh(z); linear: a = z
//   layers 3                         then one line per layer "<inputs> <outputs> <relu|tanh|none>"
//   weights 69635 9f3c...            the count of float32 values and the FNV-1a 64 hash (hex) of their bytes
// followed by a newline and the values, little-endian float32: for each layer its weight
// (outputs x inputs, row-major) then its bias (outputs). Nothing follows them. The first layer
// takes the observer's output. The action is then clipped to [low, high], as the agents' act()
// does. A file of version 1 has no observer line and is read as observer none.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <Eigen/Dense>

#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/tasks/task.h"

namespace pomdp_rl {
namespace robot {

enum class LayerActivation { kNone, kRelu, kTanh };
enum class PolicyOutput { kTanh, kLinear };

struct PolicyLayer {
  int inputs = 0, outputs = 0;
  LayerActivation activation = LayerActivation::kNone;
  std::vector<float> weight;  // (outputs x inputs) row-major
  std::vector<float> bias;    // (outputs)
};

struct PolicyFile {
  static constexpr int kFormatVersion = 2;
  std::string task, algorithm, variant;
  std::string observer = "none";              // canonical (resolved_observer)
  ObservationLayout observation_layout;       // (obs_dim) what the policy is given, before its observer
  std::vector<double> action_low, action_high;  // (act_dim)
  PolicyOutput output = PolicyOutput::kTanh;
  std::vector<PolicyLayer> layers;
};

// Writes `policy` (checked as read_policy_file checks it) to `path`; throws std::invalid_argument
// for an inconsistent policy, std::runtime_error when the file cannot be written.
void write_policy_file(const PolicyFile& policy, const std::string& path);
// Reads a policy file; throws std::invalid_argument naming the file and what is wrong: not a
// policy file, another format version, a missing or malformed field, layer sizes that do not
// chain from the observation to the action, a truncated or corrupt (checksum) weight block.
PolicyFile read_policy_file(const std::string& path);

class EigenPolicy {
 public:
  explicit EigenPolicy(const PolicyFile& policy);
  static EigenPolicy load(const std::string& path) { return EigenPolicy(read_policy_file(path)); }
  EigenPolicy(EigenPolicy&&) = default;
  EigenPolicy& operator=(EigenPolicy&&) = default;

  const PolicyFile& file() const { return file_; }  // its layers' weights moved into the matrices
  std::size_t observation_size() const { return file_.observation_layout.size(); }
  std::size_t action_size() const { return file_.action_low.size(); }

  // Throws std::invalid_argument naming the first entry where `layout` differs from the one the
  // policy was trained on.
  void check_layout(const ObservationLayout& layout) const;
  // Starts an episode: the observer forgets the last one (a no-op without an observer). Call it
  // before the episode's first observation, as the trainer resets its observer.
  void begin_episode();
  // The deterministic action (act_dim) for `observation`, the next of its episode, within the
  // bounds; valid until the next call. Throws std::invalid_argument for a wrong length or a
  // non-finite entry. With an observer, each call is one step of it: give each observation once.
  const std::vector<double>& act(const std::vector<double>& observation);

 private:
  PolicyFile file_;
  std::unique_ptr<DegradationChain> observer_;  // null for none
  std::vector<Eigen::MatrixXd> weights_;  // (outputs x inputs) per layer
  std::vector<Eigen::VectorXd> biases_;   // (outputs) per layer
  std::vector<Eigen::VectorXd> values_;   // (inputs of layer 0), then (outputs) of each layer: scratch
  Eigen::VectorXd center_, half_range_;   // (act_dim)
  std::vector<double> action_;            // (act_dim)
};

}  // namespace robot
}  // namespace pomdp_rl
