// The ObservationSpace concept: what a model of an observation space provides, how a batch of
// observations becomes an Eigen matrix (one column per observation), and the static checks that
// name the missing piece when a user's type does not model the concept.
#pragma once

#include <concepts>
#include <cstddef>
#include <iterator>
#include <ranges>
#include <span>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"

namespace hoil {

namespace detail {
template <typename S>
concept has_element_type = requires { typename S::element_type; };
template <typename S>
concept has_value_type = requires { typename S::value_type; };
template <typename S>
concept has_flat_size = requires(const S& space) {
  { space.flat_size() } -> std::convertible_to<std::size_t>;
};
template <typename S>
concept has_shape = requires(const S& space) {
  { space.shape() } -> std::ranges::sized_range;
};
template <typename S>
concept value_is_contiguous_elements = has_element_type<S> && has_value_type<S> &&
    std::ranges::contiguous_range<const typename S::value_type> &&
    std::ranges::sized_range<const typename S::value_type> &&
    std::same_as<std::ranges::range_value_t<const typename S::value_type>, typename S::element_type>;
}  // namespace detail

// A space of observations: `element_type` is the scalar of one feature (float, uint8), an
// observation (`value_type`) is a contiguous run of flat_size() elements, and shape() gives its
// logical dimensions (features; or height, width, channels).
template <typename S>
concept ObservationSpace = detail::has_element_type<S> && detail::has_value_type<S> &&
                           detail::has_flat_size<S> && detail::has_shape<S> &&
                           detail::value_is_contiguous_elements<S>;

// Called at the entry points that take a space: says which requirement a type misses.
template <typename S>
consteval bool check_observation_space() {
  static_assert(detail::has_element_type<S>,
                "hoil::ObservationSpace: the type has no `element_type` (the scalar of one feature)");
  static_assert(detail::has_value_type<S>,
                "hoil::ObservationSpace: the type has no `value_type` (one observation)");
  static_assert(detail::has_flat_size<S>,
                "hoil::ObservationSpace: the type has no `flat_size() const` returning the number of "
                "elements in one observation");
  static_assert(detail::has_shape<S>,
                "hoil::ObservationSpace: the type has no `shape() const` returning its dimensions");
  static_assert(detail::value_is_contiguous_elements<S>,
                "hoil::ObservationSpace: `value_type` must be a contiguous range of `element_type`");
  return true;
}

// Writes observations as the columns of `batch` (flat_size x observations.size()).
template <typename Space>
void write_batch(const Space& space, std::span<const typename Space::value_type> observations,
                 Matrix<typename Space::element_type>& batch) {
  static_assert(check_observation_space<Space>());
  const auto rows = static_cast<Eigen::Index>(space.flat_size());
  batch.resize(rows, static_cast<Eigen::Index>(observations.size()));
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const auto& observation = observations[i];
    require_size("observation size in write_batch", std::ranges::size(observation),
                 space.flat_size());
    std::ranges::copy(observation, batch.col(static_cast<Eigen::Index>(i)).data());
  }
}

}  // namespace hoil
