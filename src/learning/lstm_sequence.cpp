#include "pomdp_rl/learning/lstm_sequence.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace pomdp_rl {
namespace learning {
namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// Everything is time-major inside: step t of every row is one contiguous (B x ...) block, so each
// step's product and gate pass run on contiguous memory.
class LstmLastOutput : public torch::autograd::Function<LstmLastOutput> {
 public:
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x, const torch::Tensor& length,
                               const torch::Tensor& w_ih, const torch::Tensor& w_hh, const torch::Tensor& b_ih,
                               const torch::Tensor& b_hh) {
    const long B = x.size(0), H = x.size(1), in = x.size(2), W = w_hh.size(1);
    const std::int64_t* len = length.data_ptr<std::int64_t>();
    const long T = B > 0 ? *std::max_element(len, len + B) : 0;  // steps after it are padding everywhere

    const torch::Tensor xt = x.narrow(1, 0, T).transpose(0, 1).contiguous().view({T * B, in});
    // gates[t] holds step t's pre-activations, then (in place) its activations i, f, g, o.
    const torch::Tensor gates = torch::addmm(b_ih + b_hh, xt, w_ih.t()).view({T, B, 4 * W});
    // h[t] and c[t] are the state before step t; h[0] = c[0] = 0.
    const torch::Tensor h = torch::zeros({T + 1, B, W}), c = torch::zeros({T + 1, B, W});
    const torch::Tensor tanh_c = torch::empty({T, B, W});  // tanh(c[t + 1])
    for (long t = 0; t < T; ++t) {
      torch::Tensor g = gates[t];
      if (t > 0) g.addmm_(h[t], w_hh.t());
      g.narrow(1, 0, 2 * W).sigmoid_();
      g.narrow(1, 2 * W, W).tanh_();
      g.narrow(1, 3 * W, W).sigmoid_();
      const float* a = g.data_ptr<float>();
      const float* c_prev = c[t].data_ptr<float>();
      float* c_next = c[t + 1].data_ptr<float>();
      for (long b = 0; b < B; ++b) {
        const float *i = a + 4 * W * b, *f = i + W, *gg = i + 2 * W;
        for (long j = 0; j < W; ++j) c_next[W * b + j] = f[j] * c_prev[W * b + j] + i[j] * gg[j];
      }
      torch::Tensor tanh_next = tanh_c[t];
      at::tanh_out(tanh_next, c[t + 1]);
      const float* tc = tanh_next.data_ptr<float>();
      float* h_next = h[t + 1].data_ptr<float>();
      for (long b = 0; b < B; ++b) {
        const float* o = a + 4 * W * b + 3 * W;
        for (long j = 0; j < W; ++j) h_next[W * b + j] = o[j] * tc[W * b + j];
      }
    }

    torch::Tensor out = torch::empty({B, W});
    const float* hp = h.data_ptr<float>();
    float* op = out.data_ptr<float>();
    for (long b = 0; b < B; ++b)  // h[0] = 0: an empty history reads zeros
      std::copy_n(hp + (len[b] * B + b) * W, W, op + b * W);
    ctx->save_for_backward({w_ih, w_hh});
    ctx->saved_data["xt"] = xt;
    ctx->saved_data["length"] = length;
    ctx->saved_data["gates"] = gates;
    ctx->saved_data["h"] = h;
    ctx->saved_data["c"] = c;
    ctx->saved_data["tanh_c"] = tanh_c;
    ctx->saved_data["steps"] = static_cast<std::int64_t>(H);
    return out;
  }

  static variable_list backward(AutogradContext* ctx, variable_list grad_outputs) {
    const variable_list weights = ctx->get_saved_variables();
    const torch::Tensor &w_ih = weights[0], &w_hh = weights[1];
    const torch::Tensor xt = ctx->saved_data["xt"].toTensor(), length = ctx->saved_data["length"].toTensor();
    const torch::Tensor gates = ctx->saved_data["gates"].toTensor(), h = ctx->saved_data["h"].toTensor();
    const torch::Tensor c = ctx->saved_data["c"].toTensor(), tanh_c = ctx->saved_data["tanh_c"].toTensor();
    const long H = ctx->saved_data["steps"].toInt();
    const long T = gates.size(0), B = gates.size(1), W = w_hh.size(1), in = w_ih.size(1);
    const std::int64_t* len = length.data_ptr<std::int64_t>();
    const torch::Tensor grad_out = grad_outputs[0].contiguous();
    const float* go = grad_out.data_ptr<float>();

    const torch::Tensor d_gates = torch::empty({T, B, 4 * W});  // d loss / d pre-activations
    torch::Tensor dh = torch::zeros({B, W});
    const torch::Tensor dc = torch::zeros({B, W});
    float* dcp = dc.data_ptr<float>();
    for (long t = T - 1; t >= 0; --t) {
      float* dhp = dh.data_ptr<float>();
      for (long b = 0; b < B; ++b)  // the rows whose last real step is t
        if (len[b] == t + 1)
          for (long j = 0; j < W; ++j) dhp[W * b + j] += go[W * b + j];
      const float* a = gates[t].data_ptr<float>();
      const float* c_prev = c[t].data_ptr<float>();
      const float* tc = tanh_c[t].data_ptr<float>();
      float* d = d_gates[t].data_ptr<float>();
      for (long b = 0; b < B; ++b) {
        const float *i = a + 4 * W * b, *f = i + W, *g = i + 2 * W, *o = i + 3 * W;
        float *di = d + 4 * W * b, *df = di + W, *dg = di + 2 * W, *d_o = di + 3 * W;
        for (long j = 0; j < W; ++j) {
          const long k = W * b + j;
          const float dcell = dcp[k] + dhp[k] * o[j] * (1 - tc[k] * tc[k]);
          di[j] = dcell * g[j] * i[j] * (1 - i[j]);
          df[j] = dcell * c_prev[k] * f[j] * (1 - f[j]);
          dg[j] = dcell * i[j] * (1 - g[j] * g[j]);
          d_o[j] = dhp[k] * tc[k] * o[j] * (1 - o[j]);
          dcp[k] = dcell * f[j];
        }
      }
      if (t > 0) dh = d_gates[t].mm(w_hh);
    }

    const torch::Tensor flat = d_gates.view({T * B, 4 * W});
    torch::Tensor grad_x;
    if (ctx->needs_input_grad(0)) {
      grad_x = torch::zeros({B, H, in});
      grad_x.narrow(1, 0, T).copy_(flat.mm(w_ih).view({T, B, in}).transpose(0, 1));
    }
    const torch::Tensor grad_w_ih = flat.t().mm(xt);
    // Step 0 reads h[0] = 0, so it adds nothing to W_hh's gradient.
    const torch::Tensor grad_w_hh =
        T > 1 ? d_gates.narrow(0, 1, T - 1).reshape({(T - 1) * B, 4 * W}).t().mm(
                    h.narrow(0, 1, T - 1).reshape({(T - 1) * B, W}))
              : torch::zeros({4 * W, W});
    const torch::Tensor grad_b = flat.sum(0);
    return {grad_x, torch::Tensor(), grad_w_ih, grad_w_hh, grad_b, grad_b};
  }
};

}  // namespace

torch::Tensor lstm_last_output(const torch::Tensor& x, const torch::Tensor& length, torch::nn::LSTM& lstm) {
  const auto& options = lstm->options;
  if (options.num_layers() != 1 || options.bidirectional() || !options.bias() || options.proj_size() != 0)
    throw std::invalid_argument("lstm_last_output: needs a one-layer, one-direction LSTM with biases");
  if (x.dim() != 3 || x.size(2) != options.input_size() || x.scalar_type() != torch::kFloat)
    throw std::invalid_argument("lstm_last_output: x must be float (B x H x " + std::to_string(options.input_size()) +
                                ")");
  if (length.dim() != 1 || length.size(0) != x.size(0) || length.scalar_type() != torch::kInt64)
    throw std::invalid_argument("lstm_last_output: length must be int64 (B)");
  const torch::Tensor lengths = length.contiguous();
  const std::int64_t* len = lengths.data_ptr<std::int64_t>();
  if (std::any_of(len, len + x.size(0), [&](std::int64_t l) { return l < 0 || l > x.size(1); }))
    throw std::invalid_argument("lstm_last_output: length must be within 0.." + std::to_string(x.size(1)));
  auto parameters = lstm->named_parameters();
  return LstmLastOutput::apply(x.contiguous(), lengths, parameters["weight_ih_l0"], parameters["weight_hh_l0"],
                               parameters["bias_ih_l0"], parameters["bias_hh_l0"]);
}

}  // namespace learning
}  // namespace pomdp_rl
