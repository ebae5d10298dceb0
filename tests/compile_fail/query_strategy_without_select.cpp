// A query strategy whose select() has the wrong form is refused.
#include <cstddef>
#include <vector>

#include "hoil/core/query_strategy.hpp"

struct WrongSelect {
#ifdef HOIL_CONTROL
  void select(const hoil::QueryScores&, std::size_t, hoil::Rng&, std::vector<std::size_t>&) {}
#else
  std::vector<std::size_t> select(const hoil::QueryScores&) { return {}; }
#endif
};

static_assert(hoil::check_query_strategy<WrongSelect>());
int main() {}
