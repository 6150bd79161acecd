#include "pomdp_rl/robot/eigen_policy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/base/random.h"
#include "pomdp_rl/degradation/observers.h"

namespace pomdp_rl {
namespace robot {
namespace {

const char* const kMagic = "pomdp_rl_policy";

const char* activation_name(LayerActivation a) {
  switch (a) {
    case LayerActivation::kRelu: return "relu";
    case LayerActivation::kTanh: return "tanh";
    default: return "none";
  }
}

bool little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

std::string hex(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(value));
  return text;
}

// The layout the first layer reads: the observation through the policy's observer.
ObservationLayout observer_output(const PolicyFile& p, const std::string& where) {
  try {
    return DegradationChain(parse_observer(p.observer), p.observation_layout, 0, "eval", observer_table()).output_layout();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
}

// What a policy must satisfy, written or read: sizes that chain from the observation to the
// action, weights of those sizes, bounds with low <= high.
void check_policy(const PolicyFile& p, const std::string& where) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(where + ": " + what); };
  if (p.observation_layout.empty()) fail("observation: no entries");
  if (p.action_low.empty() || p.action_low.size() != p.action_high.size())
    fail("low, high: " + std::to_string(p.action_low.size()) + " and " + std::to_string(p.action_high.size()) +
         " bounds; each needs one per action, at least one");
  for (std::size_t i = 0; i < p.action_low.size(); ++i)
    if (!(p.action_low[i] <= p.action_high[i])) fail("low, high: bound " + std::to_string(i) + " has low > high or NaN");
  if (p.layers.empty()) fail("layers: none");
  int in = static_cast<int>(observer_output(p, where).size());
  for (std::size_t l = 0; l < p.layers.size(); ++l) {
    const PolicyLayer& layer = p.layers[l];
    if (layer.inputs != in)
      fail("layer " + std::to_string(l) + " takes " + std::to_string(layer.inputs) + " inputs where the " +
           (l > 0 ? "layer before gives " : p.observer == "none" ? "observation has " : "observer gives ") +
           std::to_string(in));
    if (layer.outputs < 1) fail("layer " + std::to_string(l) + ": no outputs");
    if (layer.weight.size() != static_cast<std::size_t>(layer.inputs) * layer.outputs ||
        layer.bias.size() != static_cast<std::size_t>(layer.outputs))
      fail("layer " + std::to_string(l) + ": weights of the wrong size");
    for (const auto* values : {&layer.weight, &layer.bias})
      for (float v : *values)
        if (!std::isfinite(v)) fail("layer " + std::to_string(l) + ": a non-finite weight");
    in = layer.outputs;
  }
  if (static_cast<std::size_t>(in) != p.action_low.size())
    fail("the last layer gives " + std::to_string(in) + " outputs for " + std::to_string(p.action_low.size()) +
         " actions");
}

}  // namespace

void write_policy_file(const PolicyFile& p, const std::string& path) {
  check_policy(p, path);
  if (!little_endian()) throw std::runtime_error(path + ": this writer needs a little-endian machine");
  std::ostringstream head;
  head.precision(17);
  head << kMagic << " " << PolicyFile::kFormatVersion << "\n";
  auto word = [&](const std::string& field, const std::string& value) {
    if (value.empty() || value.find_first_of(" \t\n") != std::string::npos)
      throw std::invalid_argument(path + ": " + field + " '" + value + "' must be one word");
    return value;
  };
  head << "task " << word("task", p.task) << "\n";
  head << "algorithm " << word("algorithm", p.algorithm) << "\n";
  head << "variant " << word("variant", p.variant) << "\n";
  head << "observer " << word("observer", p.observer) << "\n";
  head << "observation " << p.observation_layout.size() << "\n";
  for (const auto& e : p.observation_layout) head << word("entry name", e.name) << " " << to_string(e.kind) << "\n";
  head << "action " << p.action_low.size() << "\n";
  head << "low";
  for (double v : p.action_low) head << " " << v;
  head << "\nhigh";
  for (double v : p.action_high) head << " " << v;
  head << "\noutput " << (p.output == PolicyOutput::kTanh ? "tanh" : "linear") << "\n";
  head << "layers " << p.layers.size() << "\n";
  std::string data;
  for (const auto& layer : p.layers) {
    head << layer.inputs << " " << layer.outputs << " " << activation_name(layer.activation) << "\n";
    data.append(reinterpret_cast<const char*>(layer.weight.data()), layer.weight.size() * sizeof(float));
    data.append(reinterpret_cast<const char*>(layer.bias.data()), layer.bias.size() * sizeof(float));
  }
  head << "weights " << data.size() / sizeof(float) << " " << hex(fnv1a64(data)) << "\n";
  // Written beside the target and renamed: a reader never sees half a file under its name.
  replace_file(path, head.str() + data);
}

PolicyFile read_policy_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("policy: cannot open '" + path + "'");
  auto fail = [&](const std::string& what) { throw std::invalid_argument("policy '" + path + "': " + what); };
  std::string line;
  int line_number = 0;
  // The next header line as (field, the rest); a missing line is a truncated file.
  auto next = [&](const std::string& field) {
    if (!std::getline(in, line)) fail("ends before its '" + field + "' line: truncated");
    ++line_number;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key != field) fail("line " + std::to_string(line_number) + " is '" + line.substr(0, 60) + "' where '" + field + " ...' was expected");
    std::string rest;
    std::getline(words >> std::ws, rest);
    return rest;
  };
  auto number = [&](const std::string& field, const std::string& text) {
    std::istringstream words(text);
    long value = -1;
    std::string extra;
    if (!(words >> value) || (words >> extra) || value < 0) fail(field + ": '" + text + "' is not a count");
    return value;
  };
  auto values = [&](const std::string& field, const std::string& text, std::size_t count) {
    std::istringstream words(text);
    std::vector<double> out;
    std::string word;
    while (words >> word) {
      char* end = nullptr;
      out.push_back(std::strtod(word.c_str(), &end));
      if (*end != '\0') fail(field + ": '" + word + "' is not a number");
    }
    if (out.size() != count) fail(field + ": " + std::to_string(out.size()) + " values for " + std::to_string(count) + " actions");
    return out;
  };

  std::string magic;
  if (!std::getline(in, line)) fail("empty file");
  ++line_number;
  std::istringstream first(line);
  long version = -1;
  first >> magic >> version;
  if (magic != kMagic) fail("not a pomdp_rl policy file (its first line is not '" + std::string(kMagic) + " <version>')");
  if (version != 1 && version != PolicyFile::kFormatVersion)
    fail("format version " + std::to_string(version) + "; this build reads versions 1 and " +
         std::to_string(PolicyFile::kFormatVersion) + " (export the run again with this build)");
  PolicyFile p;
  p.task = next("task");
  p.algorithm = next("algorithm");
  p.variant = next("variant");
  if (version >= 2) p.observer = next("observer");  // version 1 predates observers: none
  const long obs = number("observation", next("observation"));
  for (long i = 0; i < obs; ++i) {
    if (!std::getline(in, line)) fail("ends inside the observation layout: truncated");
    ++line_number;
    std::istringstream words(line);
    std::string name, kind, extra;
    words >> name >> kind;
    ObservationEntry entry{name, EntryKind::kOther};
    if (kind == "position") entry.kind = EntryKind::kPosition;
    else if (kind == "velocity") entry.kind = EntryKind::kVelocity;
    else if (kind != "other" || (words >> extra))
      fail("line " + std::to_string(line_number) + ": '" + line.substr(0, 60) + "' is not '<entry name> <position|velocity|other>'");
    p.observation_layout.push_back(entry);
  }
  const long act = number("action", next("action"));
  p.action_low = values("low", next("low"), act);
  p.action_high = values("high", next("high"), act);
  const std::string output = next("output");
  if (output == "tanh") p.output = PolicyOutput::kTanh;
  else if (output == "linear") p.output = PolicyOutput::kLinear;
  else fail("output: '" + output + "' (allowed: tanh, linear)");
  const long layers = number("layers", next("layers"));
  std::size_t expected = 0;
  for (long l = 0; l < layers; ++l) {
    if (!std::getline(in, line)) fail("ends inside the layers: truncated");
    ++line_number;
    std::istringstream words(line);
    PolicyLayer layer;
    std::string activation, extra;
    if (!(words >> layer.inputs >> layer.outputs >> activation) || (words >> extra) || layer.inputs < 1 ||
        layer.outputs < 1)
      fail("line " + std::to_string(line_number) + ": '" + line.substr(0, 60) + "' is not '<inputs> <outputs> <relu|tanh|none>'");
    if (activation == "relu") layer.activation = LayerActivation::kRelu;
    else if (activation == "tanh") layer.activation = LayerActivation::kTanh;
    else if (activation != "none") fail("layer " + std::to_string(l) + ": activation '" + activation + "' (allowed: relu, tanh, none)");
    expected += static_cast<std::size_t>(layer.inputs) * layer.outputs + layer.outputs;
    p.layers.push_back(layer);
  }
  std::istringstream weights(next("weights"));
  std::size_t count = 0;
  std::string checksum;
  weights >> count >> checksum;
  if (count != expected)
    fail("weights: " + std::to_string(count) + " values where the layers need " + std::to_string(expected));
  if (!little_endian()) fail("this reader needs a little-endian machine");
  std::string data(count * sizeof(float), '\0');
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (static_cast<std::size_t>(in.gcount()) != data.size())
    fail("its weights end after " + std::to_string(in.gcount()) + " of " + std::to_string(data.size()) + " bytes: truncated");
  if (in.peek() != std::char_traits<char>::eof()) fail("bytes after the weights: corrupt");
  if (hex(fnv1a64(data)) != checksum) fail("the weights' checksum is not " + checksum + ": corrupt");
  std::size_t offset = 0;
  for (auto& layer : p.layers) {
    layer.weight.resize(static_cast<std::size_t>(layer.inputs) * layer.outputs);
    layer.bias.resize(layer.outputs);
    std::memcpy(layer.weight.data(), data.data() + offset, layer.weight.size() * sizeof(float));
    offset += layer.weight.size() * sizeof(float);
    std::memcpy(layer.bias.data(), data.data() + offset, layer.bias.size() * sizeof(float));
    offset += layer.bias.size() * sizeof(float);
  }
  check_policy(p, "policy '" + path + "'");
  return p;
}

EigenPolicy::EigenPolicy(const PolicyFile& policy) : file_(policy) {
  check_policy(file_, "policy");
  if (file_.observer != "none")
    observer_ = std::make_unique<DegradationChain>(parse_observer(file_.observer), file_.observation_layout, 0, "eval",
                                                   observer_table());
  begin_episode();
  // The weights are float32, as trained; the arithmetic is double, so that the one rounding
  // that differs from libtorch's float32 arithmetic is libtorch's own.
  values_.emplace_back(Eigen::VectorXd::Zero(file_.layers.front().inputs));
  for (auto& layer : file_.layers) {
    Eigen::MatrixXd w(layer.outputs, layer.inputs);
    for (int r = 0; r < layer.outputs; ++r)
      for (int c = 0; c < layer.inputs; ++c) w(r, c) = layer.weight[static_cast<std::size_t>(r) * layer.inputs + c];
    weights_.push_back(std::move(w));
    biases_.push_back(Eigen::Map<const Eigen::VectorXf>(layer.bias.data(), layer.outputs).cast<double>());
    values_.emplace_back(Eigen::VectorXd::Zero(layer.outputs));
    layer.weight.clear();  // held once, in the matrices
    layer.bias.clear();
  }
  const std::size_t n = action_size();
  center_.resize(n);
  half_range_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    center_[i] = (file_.action_high[i] + file_.action_low[i]) / 2;
    half_range_[i] = (file_.action_high[i] - file_.action_low[i]) / 2;
  }
  action_.assign(n, 0.0);
}

void EigenPolicy::check_layout(const ObservationLayout& layout) const {
  const std::string mismatch = layout_mismatch(file_.observation_layout, layout);
  if (!mismatch.empty())
    throw std::invalid_argument("observation layout: " + mismatch + "; the policy was trained on " + file_.task +
                                " under " + file_.variant);
}

void EigenPolicy::begin_episode() {
  if (observer_) observer_->begin_episode();
}

const std::vector<double>& EigenPolicy::act(const std::vector<double>& observation) {
  if (observation.size() != observation_size())
    throw std::invalid_argument("observation: " + std::to_string(observation.size()) + " entries; the policy reads " +
                                std::to_string(observation_size()));
  for (std::size_t i = 0; i < observation.size(); ++i) {
    if (!std::isfinite(observation[i]))
      throw std::invalid_argument("observation[" + std::to_string(i) + "] (" + file_.observation_layout[i].name +
                                  ") is not finite");
  }
  const std::vector<double>& input = observer_ ? observer_->apply(observation) : observation;
  // The networks see their input as float32, as libtorch's agents do.
  for (std::size_t i = 0; i < input.size(); ++i) values_[0][i] = static_cast<float>(input[i]);
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    Eigen::VectorXd& out = values_[l + 1];
    out.noalias() = weights_[l] * values_[l];
    out += biases_[l];
    switch (file_.layers[l].activation) {
      case LayerActivation::kRelu: out = out.cwiseMax(0.0); break;
      case LayerActivation::kTanh: out = out.array().tanh(); break;
      default: break;
    }
  }
  const Eigen::VectorXd& z = values_.back();
  for (std::size_t i = 0; i < action_.size(); ++i) {
    const double a = file_.output == PolicyOutput::kTanh ? center_[i] + half_range_[i] * std::tanh(z[i]) : z[i];
    if (!std::isfinite(a)) throw std::runtime_error("policy: a non-finite action (" + std::to_string(a) + ")");
    action_[i] = std::clamp(a, file_.action_low[i], file_.action_high[i]);
  }
  return action_;
}

}  // namespace robot
}  // namespace pomdp_rl
