// Every HOIL algorithm of the paper's comparison (table tab:contender, section 5.1), and
// with_algorithm(name, f), which calls f(std::type_identity<Algorithm>{}) for a run-time name so
// that a program can instantiate hoil::Learner<Algorithm, Env> for the one chosen.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <type_traits>

#include "hoil/algo/bc.hpp"
#include "hoil/algo/gail.hpp"
#include "hoil/algo/gama.hpp"
#include "hoil/algo/iw.hpp"
#include "hoil/algo/iwre.hpp"
#include "hoil/algo/lbc.hpp"
#include "hoil/algo/ppo_true_reward.hpp"
#include "hoil/algo/tpil.hpp"
#include "hoil/core/error.hpp"
#include "hoil/process/learner.hpp"

namespace hoil {

namespace detail {
template <typename... Algorithms>
struct algorithm_list {
  static constexpr std::array<std::string_view, sizeof...(Algorithms)> names{Algorithms::name...};

  template <typename F>
  static std::invoke_result_t<F, std::type_identity<algo::IWRE>> dispatch(std::string_view name, F&& f) {
    using R = std::invoke_result_t<F, std::type_identity<algo::IWRE>>;
    if constexpr (std::is_void_v<R>) {
      const bool found = ((name == Algorithms::name ? (f(std::type_identity<Algorithms>{}), true) : false) || ...);
      if (!found) unknown(name);
    } else {
      R result{};
      const bool found = ((name == Algorithms::name ? (result = f(std::type_identity<Algorithms>{}), true) : false) || ...);
      if (!found) unknown(name);
      return result;
    }
  }

  [[noreturn]] static void unknown(std::string_view name) {
    std::string all;
    for (const std::string_view n : names) all += (all.empty() ? "" : ", ") + std::string(n);
    throw invalid_argument(hoil::detail::concat("unknown algorithm '", name, "'; the algorithms are ", all));
  }
};

using all_algorithms = algorithm_list<algo::IWRE, algo::GAIL, algo::IW, algo::GAIL_Rand, algo::IW_Rand, algo::TPIL,
                                      algo::GAMA, algo::BC, algo::LBC, algo::PPO_TrueReward>;
}  // namespace detail

// A run-time choice among some of the algorithms, for a program whose environment not every
// learner supports: AlgorithmList<algo::IWRE, algo::GAIL>::dispatch(name, f) as with_algorithm,
// and ::names.
template <typename... Algorithms>
using AlgorithmList = detail::algorithm_list<Algorithms...>;

// The names the algorithms answer to ("iwre", "gail", ...), in the paper's order.
inline constexpr auto algorithm_names = detail::all_algorithms::names;

// Calls f(std::type_identity<A>{}) for the algorithm named `name`; every call of f must return
// the same type (default-constructible unless void). Throws invalid_argument for an unknown name.
template <typename F>
decltype(auto) with_algorithm(std::string_view name, F&& f) {
  return detail::all_algorithms::dispatch(name, std::forward<F>(f));
}

}  // namespace hoil
