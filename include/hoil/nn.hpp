// Everything of hoil's neural-network layer: layers, networks, policy heads, optimizers, files.
#pragma once

#include "hoil/nn/activation.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/categorical.hpp"
#include "hoil/nn/conv2d.hpp"
#include "hoil/nn/dense.hpp"
#include "hoil/nn/diagonal_gaussian.hpp"
#include "hoil/nn/input.hpp"
#include "hoil/nn/layer.hpp"
#include "hoil/nn/learning_rate.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/nature_cnn.hpp"
#include "hoil/nn/sequential.hpp"
#include "hoil/nn/serialize.hpp"
#include "hoil/nn/sgd.hpp"
