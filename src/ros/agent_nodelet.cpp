// agent_node: the core agents and the core trainer's protocol on the ROS graph. It sees the
// task only through topics (agent/observation in, agent/action out, sim/reset), so the run is
// the in-process trainer's run with the environment replaced by RosEnvironment: the same seed
// gives the same episodes.csv and progress.csv. Summaries go out on agent/episode and
// agent/evaluation.
//
// Modes (~mode): "train" (default; writes the results folder ~out), "play" (runs the policy of
// the results folder ~checkpoint for ~episodes deterministic episodes, no learning) and
// "random" (~steps uniformly random actions, no learning: the graph's speed on its own).
// Options: ~config (a YAML file, as the train tool's --config), then ~task, ~variant, ~algo, ~n,
// ~steps, ~seed, ~reward, and any other option in the map ~options, e.g. {start_steps: 1000}.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/UInt64.h>

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <filesystem>
#include <sstream>
#include <thread>

#include "pomdp_rl/EpisodeSummary.h"
#include "pomdp_rl/EvaluationSummary.h"
#include "pomdp_rl/agents/agent.h"
#include "pomdp_rl/training/trained_run.h"
#include "pomdp_rl/training/trainer.h"
#include "pomdp_rl/ros/chain_names.h"
#include "pomdp_rl/ros/graph_exit.h"
#include "pomdp_rl/ros/messages.h"
#include "pomdp_rl/ros/ros_environment.h"
#include "pomdp_rl/ros/served_queue.h"
#include "pomdp_rl/ros/topic_setup.h"
#include "pomdp_rl/training/process.h"

namespace pomdp_rl {
namespace ros_graph {
namespace {

// A parameter-server value as YAML (scalars, lists and maps).
YAML::Node to_yaml(XmlRpc::XmlRpcValue& value) {
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return YAML::Node(static_cast<bool>(value));
    case XmlRpc::XmlRpcValue::TypeInt: return YAML::Node(static_cast<int>(value));
    case XmlRpc::XmlRpcValue::TypeDouble: return YAML::Node(static_cast<double>(value));
    case XmlRpc::XmlRpcValue::TypeString: return YAML::Node(static_cast<std::string>(value));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (int i = 0; i < value.size(); ++i) list.push_back(to_yaml(value[i]));
      return list;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node map(YAML::NodeType::Map);
      for (auto& kv : value) map[kv.first] = to_yaml(kv.second);
      return map;
    }
    default: throw std::invalid_argument("options: a value of an unsupported type");
  }
}

// Sends the trainer's progress lines to the ROS log, one line each.
class LogLines : public std::streambuf {
 protected:
  int overflow(int c) override {
    if (c == '\n') {
      ROS_INFO("agent: %s", line_.c_str());
      line_.clear();
    } else if (c != EOF) {
      line_ += static_cast<char>(c);
    }
    return c;
  }

 private:
  std::string line_;
};

}  // namespace

class AgentNodelet : public nodelet::Nodelet {
 public:
  ~AgentNodelet() override {
    stop_if_unloaded_from_outside(getName());
    stopping_ = true;
    if (worker_.joinable()) worker_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("mode", mode_, "train");
    pnh.param<std::string>("out", out_, "");
    pnh.param<std::string>("checkpoint", checkpoint_, "");
    pnh.param("episodes", episodes_, 5);
    pnh.param("observation_timeout", timeout_, 60.0);
    pnh.param("wait_for_logger", wait_for_logger_, false);
    pnh.param("cpu", cpu_, -1);
    pnh.param("spin_us", spin_us_, kDefaultSpinMicroseconds);
    pnh.param<std::string>("observation_publisher", observation_publisher_, "");
    try {
      if (mode_ != "train" && mode_ != "play" && mode_ != "random")
        throw std::invalid_argument("mode: '" + mode_ + "'; allowed: train, play, random");
      if (spin_us_ < 0) throw std::invalid_argument("spin_us: " + std::to_string(spin_us_) + "; allowed: an integer >= 0");
      if (mode_ == "train" && out_.empty()) throw std::invalid_argument("out: a results folder is required to train");
      if (mode_ == "play" && checkpoint_.empty())
        throw std::invalid_argument("checkpoint: the results folder of a trained run is required to play");
      config_ = read_config(pnh);
    } catch (const std::exception& e) {
      NODELET_ERROR("agent: %s", e.what());
      exit_graph(kGraphBadInput);
      return;
    }
    // One torch thread, as the train tool: the same arithmetic order, so the same results.
    training::configure_training_process();
    summary_nh_ = getNodeHandle();
    episode_pub_ = set_up_topic([&] { return summary_nh_.advertise<EpisodeSummary>("agent/episode", 1000, true); });
    evaluation_pub_ =
        set_up_topic([&] { return summary_nh_.advertise<EvaluationSummary>("agent/evaluation", 100, true); });
    worker_ = std::thread([this] { work(); });
  }

  training::TrainConfig read_config(ros::NodeHandle& pnh) {
    if (mode_ == "play") {  // the trained run's own config, its folder checked as a resume checks it
      trained_ = training::verify_trained_run(checkpoint_);
      return trained_->config;
    }
    YAML::Node settings(YAML::NodeType::Map);
    std::string file;
    if (pnh.getParam("config", file) && !file.empty()) settings = training::read_settings_file(file);
    for (const char* name : {"task", "variant", "algo", "reward", "model_path", "n", "steps", "seed"}) {
      XmlRpc::XmlRpcValue value;
      if (pnh.getParam(name, value)) settings[name] = to_yaml(value);
    }
    XmlRpc::XmlRpcValue options;
    if (pnh.getParam("options", options)) {
      if (options.getType() != XmlRpc::XmlRpcValue::TypeStruct)
        throw std::invalid_argument("options: a map of option: value, e.g. {start_steps: 1000}");
      for (auto& kv : options) settings[kv.first] = to_yaml(kv.second);
    }
    return training::make_train_config(settings);
  }

  void work() {
    if (cpu_ >= 0) {  // keeps the networks in one core's caches while the graph's threads come and go
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(cpu_, &set);
      if (pthread_setaffinity_np(pthread_self(), sizeof(set), &set) != 0)
        NODELET_WARN("agent: could not pin the agent to CPU %d", cpu_);
    }
    try {
      auto link = std::make_shared<SimLink>(getNodeHandle(), timeout_, std::chrono::microseconds(spin_us_), stopping_);
      check_simulator(*link);
      const std::vector<degradation::StageSpec> stages = degradation::parse_variant(config_.variant);
      // "degradation_chain": the chain's last stage for this run's variant, by its own naming.
      const std::string publisher =
          observation_publisher_ != "degradation_chain" ? observation_publisher_
          : stages.empty()                              ? chain_stage_name(0, "mdp")
                                                        : chain_stage_name(stages.size() - 1, stages.back().name);
      link->connect(publisher);
      if (wait_for_logger_) wait_for_logger();
      const base::ObservationLayout layout =
          degradation::DegradationChain(stages, link->task_spec().observation_layout).output_layout();
      auto environments = [link, layout](const training::TrainConfig&, const std::string& role) {
        return std::unique_ptr<environment::EnvironmentInterface>(new RosEnvironment(link, role == "eval", layout));
      };
      if (mode_ == "train") train(environments, *link);
      if (mode_ == "play")
        play(*training::agent_environment(config_, "eval", [&](const training::TrainConfig&, const std::string&) {
          return std::unique_ptr<environment::EnvironmentInterface>(new RosEnvironment(link, true, layout));
        }));
      if (mode_ == "random") random(RosEnvironment(link, false, layout));
      exit_graph(kGraphOk);
    } catch (const GraphStopped&) {
      NODELET_WARN("agent: stopped before the end; the results folder keeps its last checkpoint");
    } catch (const std::invalid_argument& e) {
      NODELET_ERROR("agent: %s", e.what());
      exit_graph(kGraphBadInput);
    } catch (const std::exception& e) {
      NODELET_ERROR("agent: %s", e.what());
      exit_graph(kGraphFailed);
    }
  }

  // Until the logger reports ready (logger/ready). Its summaries count (logger/summaries) is
  // subscribed here too, at the start, while the master is surely up: at the run's end a roscore
  // gone mid-run would hold a new subscription forever.
  void wait_for_logger() {
    ros::NodeHandle nh = getNodeHandle();
    nh.setCallbackQueue(&logger_queue_);
    bool ready = false;
    ros::Subscriber sub = set_up_topic([&] {
      return nh.subscribe<std_msgs::Bool>("logger/ready", 1, [&](const std_msgs::Bool::ConstPtr& m) { ready = m->data; });
    });
    summaries_sub_ = set_up_topic([&] {
      return nh.subscribe<std_msgs::UInt64>(
          "logger/summaries", 1, [this](const std_msgs::UInt64::ConstPtr& m) { summaries_recorded_ = m->data; });
    });
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_);
    while (!ready) {
      if (stopping_ || !ros::ok()) throw GraphStopped("the graph stopped");
      if (ros::WallTime::now() > deadline)
        throw std::runtime_error("the logger did not report ready on logger/ready within " + seconds_text(timeout_) +
                                 " (wait_for_logger is set): is bag_logger running?");
      logger_queue_.callAvailable(ros::WallDuration(0.05));
    }
  }

  // Until the logger reports every summary published here in the bag (logger/summaries): the
  // run's end stops the graph, and in separate processes the last summary may still be on its way.
  void wait_for_summaries() {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_);
    while (summaries_recorded_ < summaries_published_) {
      if (stopping_ || !ros::ok()) throw GraphStopped("the graph stopped");
      if (ros::WallTime::now() > deadline) {
        NODELET_WARN("agent: the logger reports %lu of the %lu summaries in the bag after %s",
                     static_cast<unsigned long>(summaries_recorded_), static_cast<unsigned long>(summaries_published_),
                     seconds_text(timeout_).c_str());
        return;
      }
      logger_queue_.callAvailable(ros::WallDuration(0.05));
    }
  }

  // The simulator must run the task, reward and seed of this config: a mismatch is an error.
  void check_simulator(const SimLink& link) const {
    if (link.task_spec().name != config_.task)
      throw std::invalid_argument("task: the simulator runs " + link.task_spec().name + ", this agent's config " +
                                  config_.task);
    if (link.reward_shaping() != config_.reward)
      throw std::invalid_argument("reward: the simulator shapes '" + link.reward_shaping() + "', this config '" +
                                  config_.reward + "'");
    if (link.seed() != config_.seed)
      throw std::invalid_argument("seed: the simulator has " + std::to_string(link.seed()) + ", this config " +
                                  std::to_string(config_.seed));
    if (mode_ == "train" && !link.lockstep())
      NODELET_WARN("agent: the simulator runs in real time: steps the agent is too slow for are not learned from");
  }

  void train(const training::EnvironmentFactory& environments, const SimLink& link) {
    training::Trainer trainer(config_, out_, false, environments);
    training::TrainerListener listener;
    // Summaries are stamped with the simulation time of the step that ended them.
    listener.on_episode = [this, &link](const training::EpisodeRecord& r) {
      EpisodeSummary::Ptr m(new EpisodeSummary);
      m->header.stamp = link.latest_stamp();
      m->end_step = r.end_step;
      m->episode = r.episode;
      m->length = r.length;
      m->episode_return = r.return_;
      m->learning_return = r.learning_return;
      m->terminated = r.terminated;
      m->truncated = r.truncated;
      m->unstable = r.unstable;
      episode_pub_.publish(m);
      ++summaries_published_;
    };
    listener.on_evaluation = [this, &link](const training::EvaluationResult& r, const agents::Metrics& metrics) {
      EvaluationSummary::Ptr m(new EvaluationSummary);
      m->header.stamp = link.latest_stamp();
      m->step = r.step;
      m->return_mean = r.return_mean;
      m->return_std = r.return_std;
      m->length_mean = r.length_mean;
      m->returns = r.returns;
      for (const auto& kv : metrics) {
        m->metric_names.push_back(kv.first);
        m->metric_values.push_back(kv.second);
      }
      evaluation_pub_.publish(m);
      ++summaries_published_;
    };
    trainer.set_listener(listener);
    NODELET_INFO("agent: training %s on %s %s, %ld steps, seed %lu, results in %s", config_.algo.c_str(),
                 config_.task.c_str(), config_.variant.c_str(), config_.steps, static_cast<unsigned long>(config_.seed),
                 out_.c_str());
    LogLines lines;
    std::ostream progress(&lines);
    trainer.run(&progress);
    if (wait_for_logger_) wait_for_summaries();
    NODELET_INFO("agent: run complete; results in %s", out_.c_str());
  }

  void play(environment::EnvironmentInterface& env) {
    std::unique_ptr<agents::Agent> agent = training::load_trained_agent(*trained_, training::agent_shape(env));
    double total = 0;
    for (int e = 0; e < episodes_; ++e) {
      const training::EpisodeScore score = training::run_deterministic_episode(*agent, env);
      total += score.original_return;
      NODELET_INFO("agent: episode %d return %.6f, %d steps", e, score.original_return, score.length);
    }
    NODELET_INFO("agent: mean return %.6f over %d episodes of %s", total / std::max(episodes_, 1), episodes_,
                 checkpoint_.c_str());
  }

  void random(RosEnvironment env) {
    base::RandomStream stream = base::RandomStream::derived(config_.seed, base::kRandomActionsStream);
    const tasks::TaskSpec& spec = env.task_spec();
    std::vector<double> action(spec.action_size());
    const auto start = std::chrono::steady_clock::now();
    env.reset();
    for (long step = 0; step < config_.steps; ++step) {
      for (std::size_t u = 0; u < action.size(); ++u) action[u] = stream.uniform(spec.action_low[u], spec.action_high[u]);
      const environment::Transition& t = env.step(action);
      if (t.terminated || t.truncated) env.reset();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    NODELET_INFO("agent: random policy, %ld lockstep steps in %.3f s: %.0f steps/s", config_.steps, seconds,
                 config_.steps / seconds);
  }

  std::string mode_, out_, checkpoint_;
  std::optional<training::TrainedRun> trained_;  // play: the verified run
  std::string observation_publisher_;  // the node that must publish agent/observation; "": the first;
                                       // degradation_chain: the chain's last stage
  int episodes_ = 5;
  double timeout_ = 60;
  bool wait_for_logger_ = false;
  std::uint64_t summaries_published_ = 0;  // on agent/episode and agent/evaluation
  std::uint64_t summaries_recorded_ = 0;   // in the bag, as the logger last reported
  ros::CallbackQueue logger_queue_;        // logger/ready and logger/summaries, served by the agent's thread
  ros::Subscriber summaries_sub_;
  int cpu_ = -1;  // the CPU the agent's thread runs on; -1: any
  int spin_us_ = kDefaultSpinMicroseconds;
  training::TrainConfig config_;
  std::atomic<bool> stopping_{false};
  std::thread worker_;
  ros::NodeHandle summary_nh_;
  ros::Publisher episode_pub_, evaluation_pub_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl

PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::AgentNodelet, nodelet::Nodelet)
