// The loss kernels: the expression objects against a hand-written loop with the same maths
// (Fused) and against plain Eigen with a temporary array per term (Naive).
//   IwreLoss: the D2/g2 objective, eqs. 9 + 17 (weighted BCE on the initial data, BCE on pi_2's
//             samples, rejection loss over both with the coverage of eq. 18).
//   GailLoss: GAIL's discriminator, eq. 1 (unweighted BCE, positives vs negatives).
//   *_ExprOverFused: Expr and Fused timed alternately in short runs within each iteration, so
//             that a neighbour's load on a shared machine slows both alike; the counter `ratio`
//             is Expr's time over Fused's (with `expr_ns` and `fused_ns` per evaluation).
// n is the batch size, half positives, half negatives. Bytes count each input read once and each
// gradient written once: IWRE 20 B per positive (z1, z2, s in; dz2, ds out) and 16 B per
// negative; GAIL 8 B per sample.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "hoil/core/random.hpp"
#include "hoil/loss.hpp"
#include "alternating_timer.hpp"

namespace {

namespace hl = hoil::loss;
using acc_t = double;

struct Batch {
  explicit Batch(std::size_t n) : np(n / 2), nn(n - n / 2) {
    hoil::Rng rng(42);
    const auto fill = [&](std::vector<float>& v, std::size_t size, double scale) {
      v.resize(size);
      for (auto& x : v) x = static_cast<float>(scale * rng.normal());
    };
    fill(z1, np, 2.0);
    fill(zp, np, 1.5);
    fill(sp, np, 1.0);
    fill(zn, nn, 1.5);
    fill(sn, nn, 1.0);
    dzp.resize(np);
    dsp.resize(np);
    dzn.resize(nn);
    dsn.resize(nn);
  }
  std::size_t np, nn;
  std::vector<float> z1, zp, sp, zn, sn, dzp, dsp, dzn, dsn;
};

void report(benchmark::State& state, std::size_t bytes) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(bytes));
}

void clobber(Batch& b) {
  benchmark::DoNotOptimize(b.dzp.data());
  benchmark::DoNotOptimize(b.dsp.data());
  benchmark::DoNotOptimize(b.dzn.data());
  benchmark::DoNotOptimize(b.dsn.data());
  benchmark::ClobberMemory();
}

std::size_t iwre_bytes(const Batch& b) { return 20 * b.np + 16 * b.nn; }

// ---- IWRE D2/g2 ----

float iwre_expr(Batch& b) {
  return hl::iwre_d2_g2_objective(hl::logits<0>(b.zp, b.dzp), hl::logits<1>(b.zn, b.dzn), hl::logits<2>(b.sp, b.dsp),
                                  hl::logits<3>(b.sn, b.dsn), b.z1)
      .evaluate();
}

void BM_IwreLoss_Expr(benchmark::State& state) {
  Batch b(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    float value = iwre_expr(b);
    benchmark::DoNotOptimize(value);
    clobber(b);
  }
  report(state, iwre_bytes(b));
}

using Array = Eigen::ArrayXf;
using Map = Eigen::Map<const Array>;
using MapOut = Eigen::Map<Array>;
using Block = hl::block_array<float>;

Map view(const std::vector<float>& v) { return Map(v.data(), static_cast<Eigen::Index>(v.size())); }
MapOut view_out(std::vector<float>& v) { return MapOut(v.data(), static_cast<Eigen::Index>(v.size())); }
Map view(const std::vector<float>& v, std::size_t begin, Eigen::Index size) { return Map(v.data() + begin, size); }
MapOut view_out(std::vector<float>& v, std::size_t begin, Eigen::Index size) { return MapOut(v.data() + begin, size); }

// Calls f(begin, size) for blocks of hl::block_size samples of [0, n).
template <typename F>
void blocks(std::size_t n, F f) {
  for (std::size_t begin = 0; begin < n; begin += hl::block_size) {
    f(begin, static_cast<Eigen::Index>(std::min(hl::block_size, n - begin)));
  }
}

// The same maths as the expression, written by hand the fast way: the passes that the
// reductions need (weight normalisation with a running-maximum shift; coverage G and covered
// loss Q; then gradients), each over blocks with Eigen's vectorised exp/log1p, labels folded in
// (softplus(-z) for positives, softplus(z) for negatives), block sums in float and double across.
float iwre_fused(Batch& b) {
  const float log_bound = static_cast<float>(std::log(hl::default_weight_bound));
  const float c = 0.8f, lambda = 1.f;
  float shift = -std::numeric_limits<float>::infinity();
  acc_t wsum = 0;
  blocks(b.np, [&](std::size_t i, Eigen::Index k) {
    const Block a = view(b.z1, i, k).min(log_bound);
    const float grown = std::max(shift, a.maxCoeff());
    if (grown > shift) wsum *= std::exp(static_cast<acc_t>(shift) - static_cast<acc_t>(grown));
    shift = grown;
    wsum += (a - shift).exp().sum();
  });
  const float scale = static_cast<float>(static_cast<acc_t>(b.np) / wsum);
  const auto weights = [&](std::size_t i, Eigen::Index k) -> Block {
    return (view(b.z1, i, k).min(log_bound) - shift).exp() * scale;
  };

  acc_t G = 0, Q = 0;
  blocks(b.np, [&](std::size_t i, Eigen::Index k) {
    const Map z = view(b.zp, i, k), s = view(b.sp, i, k);
    const Block w = weights(i, k), ez = (-z.abs()).exp(), es = (-s.abs()).exp(), g = hl::detail::logistic(s, es);
    G += g.sum();
    Q += (w * ((-z).max(0.f) + ez.log1p()) * g).sum();
  });
  blocks(b.nn, [&](std::size_t i, Eigen::Index k) {
    const Map z = view(b.zn, i, k), s = view(b.sn, i, k);
    const Block ez = (-z.abs()).exp(), es = (-s.abs()).exp(), g = hl::detail::logistic(s, es);
    G += g.sum();
    Q += ((z.max(0.f) + ez.log1p()) * g).sum();
  });
  const acc_t m = static_cast<acc_t>(b.np + b.nn);
  const acc_t short_by = c - G / m;
  const acc_t h = short_by > 0 ? short_by : 0;
  if (G < m * std::sqrt(static_cast<acc_t>(std::numeric_limits<float>::min()))) {
    return std::numeric_limits<float>::quiet_NaN();  // the benchmark's batches never take the rescaled path
  }
  const float a = static_cast<float>(1 / G), offset = static_cast<float>(Q / G);
  const float bb = static_cast<float>(2 * lambda * h / m);
  const float up_p = 1.f / static_cast<float>(b.np), up_n = 1.f / static_cast<float>(b.nn);
  acc_t sum_p = 0, sum_n = 0;
  blocks(b.np, [&](std::size_t i, Eigen::Index k) {
    const Map z = view(b.zp, i, k), s = view(b.sp, i, k);
    const Block w = weights(i, k), ez = (-z.abs()).exp(), l = w * ((-z).max(0.f) + ez.log1p());
    const Block es = (-s.abs()).exp(), inv = (es + 1.f).inverse(), g = s.binaryExpr(es, hl::detail::exp_negative_part_op<float>{}) * inv;
    view_out(b.dzp, i, k) = (up_p + g * a) * w * (hl::detail::logistic(z, ez) - 1.f);
    view_out(b.dsp, i, k) = ((l - offset) * a - bb) * es * inv * inv;
    sum_p += l.sum();
  });
  blocks(b.nn, [&](std::size_t i, Eigen::Index k) {
    const Map z = view(b.zn, i, k), s = view(b.sn, i, k);
    const Block ez = (-z.abs()).exp(), l = z.max(0.f) + ez.log1p();
    const Block es = (-s.abs()).exp(), inv = (es + 1.f).inverse(), g = s.binaryExpr(es, hl::detail::exp_negative_part_op<float>{}) * inv;
    view_out(b.dzn, i, k) = (up_n + g * a) * hl::detail::logistic(z, ez);
    view_out(b.dsn, i, k) = ((l - offset) * a - bb) * es * inv * inv;
    sum_n += l.sum();
  });
  return static_cast<float>(sum_p / static_cast<acc_t>(b.np) + sum_n / static_cast<acc_t>(b.nn) + Q / G + lambda * h * h);
}

void BM_IwreLoss_Fused(benchmark::State& state) {
  Batch b(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    float value = iwre_fused(b);
    benchmark::DoNotOptimize(value);
    clobber(b);
  }
  report(state, iwre_bytes(b));
}

// Plain Eigen, one named temporary per term, the way one would first write it.
float iwre_naive(Batch& b) {
  const float log_bound = static_cast<float>(std::log(hl::default_weight_bound));
  const float c = 0.8f, lambda = 1.f;
  const Map z1 = view(b.z1), zp = view(b.zp), sp = view(b.sp), zn = view(b.zn), sn = view(b.sn);
  const Array alpha = z1.min(log_bound).exp();
  const Array w = alpha / alpha.mean();
  const Array softplus_neg_zp = (-zp).max(0.f) + (-zp.abs()).exp().log1p();
  const Array lp = w * softplus_neg_zp;
  const Array ln = zn.max(0.f) + (-zn.abs()).exp().log1p();
  const Array gp = 1.f / (1.f + (-sp).exp());
  const Array gn = 1.f / (1.f + (-sn).exp());
  const Array sig_zp = 1.f / (1.f + (-zp).exp());
  const Array sig_zn = 1.f / (1.f + (-zn).exp());
  const float G = gp.sum() + gn.sum();
  const float Q = (lp * gp).sum() + (ln * gn).sum();
  const float m = static_cast<float>(b.np + b.nn);
  const float h = std::max(0.f, c - G / m);
  const float a = 1 / G, offset = Q / G, bb = 2 * lambda * h / m;
  view_out(b.dzp) = (1.f / static_cast<float>(b.np) + gp * a) * w * (sig_zp - 1.f);
  view_out(b.dzn) = (1.f / static_cast<float>(b.nn) + gn * a) * sig_zn;
  view_out(b.dsp) = ((lp - offset) * a - bb) * gp * (1.f - gp);
  view_out(b.dsn) = ((ln - offset) * a - bb) * gn * (1.f - gn);
  return lp.mean() + ln.mean() + offset + lambda * h * h;
}

void BM_IwreLoss_Naive(benchmark::State& state) {
  Batch b(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    float value = iwre_naive(b);
    benchmark::DoNotOptimize(value);
    clobber(b);
  }
  report(state, iwre_bytes(b));
}

// ---- GAIL discriminator ----

std::size_t gail_bytes(const Batch& b) { return 8 * (b.np + b.nn); }

float gail_expr(Batch& b) {
  return hl::gail_discriminator_objective(hl::logits<0>(b.zp, b.dzp), hl::logits<1>(b.zn, b.dzn)).evaluate();
}

void BM_GailLoss_Expr(benchmark::State& state) {
  Batch b(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    float value = gail_expr(b);
    benchmark::DoNotOptimize(value);
    clobber(b);
  }
  report(state, gail_bytes(b));
}

// By hand over blocks, as iwre_fused: one pass per class.
float gail_fused(Batch& b) {
  const float up_p = 1.f / static_cast<float>(b.np), up_n = 1.f / static_cast<float>(b.nn);
  acc_t sum_p = 0, sum_n = 0;
  blocks(b.np, [&](std::size_t i, Eigen::Index k) {
    const Map z = view(b.zp, i, k);
    const Block e = (-z.abs()).exp();
    view_out(b.dzp, i, k) = up_p * (hl::detail::logistic(z, e) - 1.f);
    sum_p += ((-z).max(0.f) + e.log1p()).sum();
  });
  blocks(b.nn, [&](std::size_t i, Eigen::Index k) {
    const Map z = view(b.zn, i, k);
    const Block e = (-z.abs()).exp();
    view_out(b.dzn, i, k) = up_n * hl::detail::logistic(z, e);
    sum_n += (z.max(0.f) + e.log1p()).sum();
  });
  return static_cast<float>(sum_p / static_cast<acc_t>(b.np) + sum_n / static_cast<acc_t>(b.nn));
}

void BM_GailLoss_Fused(benchmark::State& state) {
  Batch b(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    float value = gail_fused(b);
    benchmark::DoNotOptimize(value);
    clobber(b);
  }
  report(state, gail_bytes(b));
}

float gail_naive(Batch& b) {
  const Map zp = view(b.zp), zn = view(b.zn);
  const Array lp = (-zp).max(0.f) + (-zp.abs()).exp().log1p();
  const Array ln = zn.max(0.f) + (-zn.abs()).exp().log1p();
  const Array sig_zp = 1.f / (1.f + (-zp).exp());
  const Array sig_zn = 1.f / (1.f + (-zn).exp());
  view_out(b.dzp) = (sig_zp - 1.f) / static_cast<float>(b.np);
  view_out(b.dzn) = sig_zn / static_cast<float>(b.nn);
  return lp.mean() + ln.mean();
}

void BM_GailLoss_Naive(benchmark::State& state) {
  Batch b(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    float value = gail_naive(b);
    benchmark::DoNotOptimize(value);
    clobber(b);
  }
  report(state, gail_bytes(b));
}

// ---- Expr against Fused, paired ----

// Evaluations per timed run: about 4096 samples' worth (at least one), so that even at 256
// samples a run lasts over 10 microseconds and the clock's overhead stays below 1% of it.
std::size_t evaluations_per_run(std::size_t n) { return std::max<std::size_t>(1, 4096 / n); }

// Times `expr` and `fused` in alternating runs (the order flips each iteration) and reports the
// ratio of their total times.
template <typename Expr, typename Fused>
void paired(benchmark::State& state, Batch& b, Expr expr, Fused fused) {
  const std::size_t runs = evaluations_per_run(b.np + b.nn);
  const auto runs_of = [&](auto& f) {
    return [&] {
      for (std::size_t r = 0; r < runs; ++r) {
        float value = f(b);
        benchmark::DoNotOptimize(value);
        clobber(b);
      }
    };
  };
  hoil::bench::AlternatingTimer timer;
  for (auto _ : state) timer.round(runs_of(expr), runs_of(fused));
  const double evaluations = static_cast<double>(state.iterations() * runs);
  state.counters["ratio"] = timer.first_seconds() / timer.second_seconds();
  state.counters["expr_ns"] = 1e9 * timer.first_seconds() / evaluations;
  state.counters["fused_ns"] = 1e9 * timer.second_seconds() / evaluations;
}

void BM_IwreLoss_ExprOverFused(benchmark::State& state) {
  Batch b(static_cast<std::size_t>(state.range(0)));
  paired(state, b, iwre_expr, iwre_fused);
}

void BM_GailLoss_ExprOverFused(benchmark::State& state) {
  Batch b(static_cast<std::size_t>(state.range(0)));
  paired(state, b, gail_expr, gail_fused);
}

}  // namespace

BENCHMARK(BM_IwreLoss_Expr)->Arg(256)->Arg(4096)->Arg(1 << 20);
BENCHMARK(BM_IwreLoss_Fused)->Arg(256)->Arg(4096)->Arg(1 << 20);
BENCHMARK(BM_IwreLoss_Naive)->Arg(256)->Arg(4096)->Arg(1 << 20);
BENCHMARK(BM_GailLoss_Expr)->Arg(256)->Arg(4096)->Arg(1 << 20);
BENCHMARK(BM_GailLoss_Fused)->Arg(256)->Arg(4096)->Arg(1 << 20);
BENCHMARK(BM_GailLoss_Naive)->Arg(256)->Arg(4096)->Arg(1 << 20);
BENCHMARK(BM_IwreLoss_ExprOverFused)->Arg(256)->Arg(4096)->Arg(1 << 20);
BENCHMARK(BM_GailLoss_ExprOverFused)->Arg(256)->Arg(4096)->Arg(1 << 20);
