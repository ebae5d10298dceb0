// The seeded generator: same seed, same numbers; different seeds and streams differ; and the
// uniform, integer and normal draws have the moments they should.
#include <cmath>
#include <vector>

#include "check.hpp"
#include "hoil/core/random.hpp"

namespace {

using hoil::Rng;

void determinism() {
  Rng a(123), b(123), c(124);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.next();
    HOIL_CHECK(x == b.next());
    differs |= x != c.next();
  }
  HOIL_CHECK(differs);
  // Pinned outputs for seed 0, recorded from this implementation (xoshiro256** seeded by
  // splitmix64): a change to the generator would silently change every recorded run, so it
  // must fail here first.
  Rng fixed(0);
  HOIL_CHECK(fixed.next() == 11091344671253066420ULL);
  HOIL_CHECK(fixed.next() == 13793997310169335082ULL);
  HOIL_CHECK(fixed.next() == 1900383378846508768ULL);

  // Streams are independent of each other and of the parent's position.
  Rng s0 = Rng::derive(7, 0), s1 = Rng::derive(7, 1), s0_again = Rng::derive(7, 0);
  HOIL_CHECK(s0.next() != s1.next());
  s0_again.next();
  HOIL_CHECK(s0.next() == s0_again.next());

  // Rank 0 of a data-parallel run draws from the run's seed; another rank's streams are apart
  // from the run's own by index (regression: rank 5's stream 24 + 5000 was stream 5024).
  HOIL_CHECK(hoil::rank_seed(7, 0) == 7);
  HOIL_CHECK(Rng::derive(hoil::rank_seed(7, 5), 24).next() != Rng::derive(7, 5024).next());
  HOIL_CHECK(hoil::rank_seed(7, 1) != hoil::rank_seed(7, 2) && hoil::rank_seed(7, 1) != 7);

  // State save and restore continues the same sequence, including the cached normal.
  Rng r(9);
  r.normal();
  const auto state = r.state();
  const double n1 = r.normal(), n2 = r.normal();
  r.restore(state);
  HOIL_CHECK(r.normal() == n1 && r.normal() == n2);
}

void moments() {
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum_sq = 0, nsum = 0, nsum_sq = 0, nsum_4 = 0;
  std::vector<int> counts(7, 0);
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    HOIL_CHECK(u >= 0 && u < 1);
    sum += u;
    sum_sq += u * u;
    const double z = rng.normal();
    nsum += z;
    nsum_sq += z * z;
    nsum_4 += z * z * z * z;
    const auto k = rng.below(7);
    HOIL_CHECK(k < 7);
    ++counts[k];
  }
  HOIL_CHECK_CLOSE(sum / n, 0.5, 0, 0.003);
  HOIL_CHECK_CLOSE(sum_sq / n - (sum / n) * (sum / n), 1.0 / 12, 0, 0.002);
  HOIL_CHECK_CLOSE(nsum / n, 0.0, 0, 0.01);
  HOIL_CHECK_CLOSE(nsum_sq / n, 1.0, 0, 0.015);
  HOIL_CHECK_CLOSE(nsum_4 / n, 3.0, 0, 0.08);
  for (const int c : counts) HOIL_CHECK_CLOSE(double(c) / n, 1.0 / 7, 0, 0.005);
  HOIL_CHECK(rng.below(1) == 0);
}

}  // namespace

int main() {
  return hoil::test::run("random_test", [] {
    determinism();
    moments();
  });
}
