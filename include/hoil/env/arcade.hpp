// Everything of hoil's built-in arcade games: three games of our own whose whole state is a
// 128-byte RAM, rendered to a 210 x 160 screen, with the standard Atari preprocessing that makes
// them the paper's pixel (O_E) / RAM (O_L) setting. ALE's games: hoil/env/ale.hpp.
#pragma once

#include "hoil/env/arcade/bricks.hpp"
#include "hoil/env/arcade/climb.hpp"
#include "hoil/env/arcade/console.hpp"
#include "hoil/env/arcade/dodge.hpp"
#include "hoil/env/arcade/drawn_frames.hpp"
#include "hoil/env/arcade/environment.hpp"
#include "hoil/env/arcade/game.hpp"
#include "hoil/env/arcade/games.hpp"
#include "hoil/env/arcade/lookahead_expert.hpp"
#include "hoil/env/arcade/memory.hpp"
#include "hoil/env/arcade/preprocessing.hpp"
#include "hoil/env/arcade/screen.hpp"
