// A one-layer LSTM read once, after each row's last real step: the memory branch of LSTM-TD3.
//
// torch::nn::LSTM returns every step's output and records a dozen autograd nodes per step; the
// memory branch needs one output per row and is run six times per gradient step, so its cost
// is most of LSTM-TD3's. This op computes the same function with the module's own parameters
// (gate order i, f, g, o, both biases), as one autograd node with its backward written out: the
// input projection of every step is one product, each step adds one product and the gate
// arithmetic in a single pass, and the steps after a batch's longest history are skipped.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <torch/torch.h>

namespace pomdp_rl {
namespace learning {

// x: (B x H x in), batch first, zero-padded after each row's `length` (B, int64, 0..H) real
// steps. Returns (B x hidden): the LSTM's output after step length - 1 from zero initial state,
// or zeros where length is 0. Differentiable in x and the four parameters of `lstm`, which must
// be a one-layer, one-direction LSTM.
torch::Tensor lstm_last_output(const torch::Tensor& x, const torch::Tensor& length, torch::nn::LSTM& lstm);

}  // namespace learning
}  // namespace pomdp_rl
