// NatureCnn<T, Outputs>: the convolutional network of Mnih et al. (2015, "Human-level control
// through deep reinforcement learning") on 84 x 84 x 4 stacked uint8 frames scaled to [0, 1]:
// conv 32 8x8 stride 4, conv 64 4x4 stride 2, conv 64 3x3 stride 1 (ReLU, no padding),
// fully connected 512 (ReLU), then a linear layer of `Outputs` (logits, a value or a D logit).
#pragma once

#include <cstddef>

#include "hoil/nn/activation.hpp"
#include "hoil/nn/conv2d.hpp"
#include "hoil/nn/dense.hpp"
#include "hoil/nn/input.hpp"
#include "hoil/nn/sequential.hpp"

namespace hoil::nn {

template <typename T, std::size_t Outputs>
using NatureCnn = Sequential<ByteInput,
                             Conv2d<T, 84, 84, 4, 32, 8, 4, Relu>,    // -> 20 x 20 x 32
                             Conv2d<T, 20, 20, 32, 64, 4, 2, Relu>,   // -> 9 x 9 x 64
                             Conv2d<T, 9, 9, 64, 64, 3, 1, Relu>,     // -> 7 x 7 x 64
                             Dense<T, 7 * 7 * 64, 512, Relu>,
                             Dense<T, 512, Outputs, Identity>>;

}  // namespace hoil::nn
