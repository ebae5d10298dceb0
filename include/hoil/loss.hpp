// Loss expressions for IWRE and its baselines: cross-entropy on logits, importance weights,
// rejection (eqs. 17-19), PPO terms, their composition, and the objectives built from them.
#pragma once

#include "hoil/loss/bce.hpp"
#include "hoil/loss/block.hpp"
#include "hoil/loss/expression.hpp"
#include "hoil/loss/importance_weights.hpp"
#include "hoil/loss/leaves.hpp"
#include "hoil/loss/objectives.hpp"
#include "hoil/loss/ppo_terms.hpp"
#include "hoil/loss/rejection.hpp"
#include "hoil/loss/weighting.hpp"
