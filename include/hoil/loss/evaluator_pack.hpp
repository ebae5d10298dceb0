// The evaluators of an expression's terms (or of a rejection term's segments), built in place.
// std::tuple would build each evaluator as a temporary and copy it in: a few small copies per
// evaluation, but each store of a field followed by a wider load of the struct stalls store
// forwarding, which cost about 5% of a 256-sample GAIL loss. Here every element is initialised
// directly from its node, left to right (the order of the base classes), so a later evaluator
// can find what an earlier one put into the evaluation context.
#pragma once

#include <cstddef>
#include <utility>

namespace hoil::loss::detail {

template <std::size_t I, typename E>
struct pack_element {
  E value;
};

template <typename Indices, typename... E>
class evaluator_pack_base;

template <std::size_t... I, typename... E>
class evaluator_pack_base<std::index_sequence<I...>, E...> : private pack_element<I, E>... {
public:
  // E_k(node_k, context) for each k; a prvalue initialises its element without a copy.
  template <typename Context, typename... Nodes>
    requires(sizeof...(Nodes) == sizeof...(E))
  evaluator_pack_base(Context& context, const Nodes&... nodes) : pack_element<I, E>{E(nodes, context)}... {}

  template <std::size_t K>
  [[nodiscard]] auto& get() noexcept {
    return element<K>(*this);
  }
  template <std::size_t K>
  [[nodiscard]] const auto& get() const noexcept {
    return element<K>(*this);
  }

  // f(e_0, ..., e_{n-1}), as std::apply.
  template <typename F>
  decltype(auto) apply(F&& f) {
    return std::forward<F>(f)(static_cast<pack_element<I, E>&>(*this).value...);
  }
  template <typename F>
  decltype(auto) apply(F&& f) const {
    return std::forward<F>(f)(static_cast<const pack_element<I, E>&>(*this).value...);
  }

private:
  template <std::size_t K, typename T>
  static T& element(pack_element<K, T>& p) noexcept {
    return p.value;
  }
  template <std::size_t K, typename T>
  static const T& element(const pack_element<K, T>& p) noexcept {
    return p.value;
  }
};

template <typename... E>
using evaluator_pack = evaluator_pack_base<std::index_sequence_for<E...>, E...>;

}  // namespace hoil::loss::detail
