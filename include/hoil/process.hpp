// The HOIL process: the coexistence channel, its budget, and the query strategies.
#pragma once

#include "hoil/process/coexistence_channel.hpp"
#include "hoil/process/query_budget.hpp"
#include "hoil/process/query_strategies.hpp"
