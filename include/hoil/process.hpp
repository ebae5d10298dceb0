// The HOIL process: the coexistence channel, its budget, query strategies, labels, diagnostics
// and reward normalisation.
#pragma once

#include "hoil/process/coexistence_channel.hpp"
#include "hoil/process/diagnostics.hpp"
#include "hoil/process/labels.hpp"
#include "hoil/process/query_budget.hpp"
#include "hoil/process/query_strategies.hpp"
#include "hoil/process/reward_normalizer.hpp"
