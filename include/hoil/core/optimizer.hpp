// The Optimizer concept: a policy that updates one contiguous parameter array from its gradient
// and can save and restore its own state (moments, step count) in an archive.
#pragma once

#include <concepts>
#include <span>
#include <string>
#include <string_view>

#include "hoil/core/archive.hpp"

namespace hoil {

namespace detail {
template <typename O>
concept has_optimizer_scalar = requires { typename O::scalar_type; };
template <typename O>
concept has_step = has_optimizer_scalar<O> &&
    requires(O& optimizer, std::span<typename O::scalar_type> parameters,
             std::span<const typename O::scalar_type> gradients) {
      { optimizer.step(parameters, gradients) };
    };
template <typename O>
concept has_state_io = requires(O& optimizer, const O& coptimizer, ArchiveWriter& writer,
                                const ArchiveReader& reader, std::string_view prefix) {
  { coptimizer.save_state(writer, prefix) };
  { optimizer.load_state(reader, prefix) };
};
}  // namespace detail

template <typename O>
concept Optimizer = detail::has_optimizer_scalar<O> && detail::has_step<O> && detail::has_state_io<O>;

template <typename O>
consteval bool check_optimizer() {
  static_assert(detail::has_optimizer_scalar<O>, "hoil::Optimizer: the type must name `scalar_type`");
  static_assert(detail::has_step<O>,
                "hoil::Optimizer: the type needs `step(std::span<scalar_type> parameters, "
                "std::span<const scalar_type> gradients)`");
  static_assert(detail::has_state_io<O>,
                "hoil::Optimizer: the type needs `save_state(hoil::ArchiveWriter&, prefix) const` "
                "and `load_state(const hoil::ArchiveReader&, prefix)`");
  return true;
}

}  // namespace hoil
