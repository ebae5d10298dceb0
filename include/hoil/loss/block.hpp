// Evaluation over blocks of samples. A loss is evaluated block by block: every node computes its
// per-sample values for up to block_size samples into fixed-size stack buffers with Eigen's array
// functions, so the transcendental functions (exp, log1p) run on SIMD packets and the block's
// intermediates stay in L1, while the batch itself is still read once per pass. Sums over a
// block are Eigen reductions in the working precision (a few hundred terms, summed in several
// packet lanes); the blocks' partial sums are added in double, so a batch of 2^20 samples keeps
// its digits.
//
// The numerically stable pieces go through e = exp(-|z|), which lies in [0, 1] for every z, so no
// intermediate overflows and binary cross-entropy and the logistic function stay finite and exact
// in the limit for logits of any magnitude (|z| = 100 and beyond).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>

// Marks a per-block kernel whose whole call tree GCC (or Clang) should inline: the evaluators
// nest several levels of small calls per block, past the inliner's budget. Only in optimised
// builds without sanitizers: instrumented code inlined recursively takes many minutes to compile
// and is not what anyone times.
#if defined(__GNUC__) && defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define HOIL_LOSS_FLATTEN [[gnu::flatten]]
#else
#define HOIL_LOSS_FLATTEN
#endif

// Marks the evaluators' per-block members (load, values, backprop, the gradient sink's add): small
// calls nested several levels deep that must disappear into the block loop, while Eigen's packet
// functions (exp, log1p) stay out of line as the compiler chooses, as in a hand-written loop.
// Against that loop (hoil_bench_losses, A/B in one session) it took IWRE's loss at 256 samples
// from about 1.065 to about 1.045 of the hand-written time.
#if defined(__GNUC__)
#define HOIL_LOSS_INLINE [[gnu::always_inline]]
#else
#define HOIL_LOSS_INLINE
#endif

namespace hoil::loss {

// Samples per block: 256 floats are 1 KiB, so the dozen buffers a composite term keeps alive at
// once fit in L1 next to the input and gradient lines, and the per-block overhead (a reduction's
// horizontal sum, a few branches) is small against 256 samples' exponentials.
inline constexpr std::size_t block_size = 256;

// The samples [begin, begin + size) of a batch, size <= block_size.
struct block_range {
  std::size_t begin;
  Eigen::Index size;
};

// A stack buffer for one block: inline storage of block_size values, resized without allocating.
template <std::floating_point T>
using block_array = Eigen::Array<T, Eigen::Dynamic, 1, Eigen::ColMajor, static_cast<int>(block_size), 1>;

template <std::floating_point T>
using batch_view = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;

template <std::floating_point T>
using gradient_view = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;

namespace detail {

// Block partial sums are added in double (see above).
using accumulator_t = double;

// (z, e) with e = exp(-|z|) -> exp(min(z, 0)): 1 for z >= 0, e otherwise. It turns the one
// exponential into sigmoid(z) = exp(min(z, 0)) / (1 + e) without cancellation on either side.
// A functor of its own because Eigen 3.4's select() is not vectorised; a NaN z gives e = NaN.
template <std::floating_point T>
struct exp_negative_part_op {
  T operator()(T z, T e) const noexcept { return z >= T(0) ? T(1) : e; }
  template <typename Packet>
  Packet packetOp(const Packet& z, const Packet& e) const noexcept {
    using namespace Eigen::internal;
    return pselect(pcmp_le(pzero(z), z), pset1<Packet>(T(1)), e);
  }
};

}  // namespace detail
}  // namespace hoil::loss

namespace Eigen::internal {
template <typename T>
struct functor_traits<hoil::loss::detail::exp_negative_part_op<T>> {
  enum { Cost = 2 * NumTraits<T>::AddCost, PacketAccess = packet_traits<T>::HasCmp };
};
}  // namespace Eigen::internal

namespace hoil::loss {
namespace detail {

// sigmoid(z) given e = exp(-|z|), as an expression.
template <typename Z, typename E>
auto logistic(const Eigen::ArrayBase<Z>& z, const Eigen::ArrayBase<E>& e) {
  using T = typename Z::Scalar;
  return z.binaryExpr(e, exp_negative_part_op<T>{}) / (e + T(1));
}

// The logistic function of a block and its derivative from one exponential:
// g = sigmoid(s), slope = sigmoid(s) (1 - sigmoid(s)) = e / (1 + e)^2.
template <std::floating_point T>
struct logistic_block {
  block_array<T> e;    // exp(-|s|)
  block_array<T> inv;  // 1 / (1 + e)
  block_array<T> g;

  template <typename S>
  explicit logistic_block(const Eigen::ArrayBase<S>& s)
      : e((-s.abs()).exp()), inv((e + T(1)).inverse()), g(s.binaryExpr(e, exp_negative_part_op<T>{}) * inv) {}

  [[nodiscard]] auto slope() const { return e * inv * inv; }
};

// Binary cross-entropy on a logit, l = -y log sigmoid(z) - (1 - y) log(1 - sigmoid(z))
// = softplus(z) - y z = max(z, 0) - y z + log1p(exp(-|z|)); dl/dz = sigmoid(z) - y.
template <typename Z, typename E, typename Y>
auto bce_values(const Eigen::ArrayBase<Z>& z, const Eigen::ArrayBase<E>& e, const Eigen::ArrayBase<Y>& y) {
  using T = typename Z::Scalar;
  return z.max(T(0)) - y * z + e.log1p();
}

// Collects dLoss/dinput for one block. The first leaf of a slot to report in a block writes the
// gradient buffer, later ones (the same input in several terms) add to it; every leaf reports
// in every block, so each gradient element is overwritten once per evaluation.
template <std::floating_point T, std::size_t SlotCount>
struct gradient_sink {
  const std::array<T*, SlotCount>& buffers;
  block_range block;
  std::uint64_t written = 0;

  template <std::size_t Slot, typename Up>
  HOIL_LOSS_INLINE void add(const Eigen::ArrayBase<Up>& upstream) {
    gradient_view<T> out(buffers[Slot] + block.begin, block.size);
    constexpr std::uint64_t bit = std::uint64_t{1} << Slot;
    if ((written & bit) != 0) {
      out += upstream;
    } else {
      out = upstream;
      written |= bit;
    }
  }
};

// Blocks of [0, n).
template <typename F>
void for_each_block(std::size_t n, F&& f) {
  for (std::size_t begin = 0; begin < n; begin += block_size) {
    f(block_range{begin, static_cast<Eigen::Index>(std::min(block_size, n - begin))});
  }
}

}  // namespace detail
}  // namespace hoil::loss
