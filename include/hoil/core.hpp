// Everything of hoil's core: errors, random numbers, files, observation spaces and the concepts.
#pragma once

#include "hoil/core/archive.hpp"
#include "hoil/core/crc32.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/network.hpp"
#include "hoil/core/observation_space.hpp"
#include "hoil/core/optimizer.hpp"
#include "hoil/core/query_strategy.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/spaces/box.hpp"
#include "hoil/core/spaces/discrete.hpp"
#include "hoil/core/spaces/index_split.hpp"
#include "hoil/core/spaces/pixels.hpp"
#include "hoil/core/spaces/ram.hpp"
