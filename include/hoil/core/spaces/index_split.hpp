// IndexSplit<N, M>: a view of a Box<N> observation that keeps M of its features, in the order
// given. The paper's MuJoCo splits (appendix table tab:RL-info) are two such views of one
// Gymnasium observation vector: O_E keeps one set of indices, O_L the other.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>

#include "hoil/core/error.hpp"
#include "hoil/core/spaces/box.hpp"

namespace hoil {

template <std::size_t N, std::size_t M>
class IndexSplit {
public:
  static_assert(M > 0 && M <= N, "hoil::IndexSplit<N, M>: need 0 < M <= N");
  using element_type = float;
  using value_type = std::array<float, M>;
  using source_type = typename Box<N>::value_type;
  static constexpr std::size_t size = M;

  // Throws invalid_argument if an index is out of range or repeated.
  constexpr explicit IndexSplit(const std::array<std::size_t, M>& indices) : indices_(indices) {
    std::array<bool, N> seen{};
    for (std::size_t i = 0; i < M; ++i) {
      if (indices_[i] >= N) {
        throw invalid_argument(detail::concat("IndexSplit: index ", indices_[i], " at position ", i,
                                              " is out of range for an observation of ", N,
                                              " features"));
      }
      if (seen[indices_[i]]) {
        throw invalid_argument(
            detail::concat("IndexSplit: index ", indices_[i], " appears twice"));
      }
      seen[indices_[i]] = true;
    }
  }

  [[nodiscard]] static constexpr std::size_t flat_size() noexcept { return M; }
  [[nodiscard]] static constexpr std::array<std::size_t, 1> shape() noexcept { return {M}; }
  [[nodiscard]] constexpr const std::array<std::size_t, M>& indices() const noexcept {
    return indices_;
  }

  [[nodiscard]] constexpr value_type select(const source_type& full) const noexcept {
    value_type view{};
    std::ranges::transform(indices_, view.begin(), [&](std::size_t i) { return full[i]; });
    return view;
  }

private:
  std::array<std::size_t, M> indices_;
};

}  // namespace hoil
