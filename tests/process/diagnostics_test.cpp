// Labels, the H/O/N figures on a batch built so that the answer is known, and reward
// normalisation into [0, 1].
#include <cmath>
#include <vector>

#include "check.hpp"
#include "hoil/process/diagnostics.hpp"
#include "hoil/process/labels.hpp"
#include "hoil/process/reward_normalizer.hpp"

namespace {

using namespace hoil::process;

void labels() {
  HOIL_CHECK(region_of(0.9, 0.9) == Region::latent);
  HOIL_CHECK(region_of(0.1, 0.9) == Region::non_expert);
  HOIL_CHECK(region_of(0.9, 0.2) == Region::observed);
  HOIL_CHECK(region_of(0.1, 0.5) == Region::observed);  // g exactly at the threshold is not covered
  HOIL_CHECK(region_of(0.5, 0.8) == Region::non_expert);  // D exactly at 0.5 is not expert-like
}

void figures() {
  constexpr Region H = Region::latent, O = Region::observed, N = Region::non_expert;
  // 10 samples: O_E side 4 H, 3 O, 3 N. The learner side gets 3 of the H right, 1 of the O, all N.
  const std::vector<Region> expert{H, H, H, H, O, O, O, N, N, N};
  const std::vector<Region> learner{H, H, H, O, O, N, H, N, N, N};
  const RegionFigures f = region_figures(expert, learner);
  HOIL_CHECK_CLOSE(f.accuracy[0], 0.75, 1e-15, 0);
  HOIL_CHECK_CLOSE(f.accuracy[1], 1.0 / 3, 1e-15, 0);
  HOIL_CHECK_CLOSE(f.accuracy[2], 1.0, 1e-15, 0);
  HOIL_CHECK_CLOSE(f.ratio[0], 0.4, 1e-15, 0);
  HOIL_CHECK_CLOSE(f.ratio[1], 0.3, 1e-15, 0);
  HOIL_CHECK_CLOSE(f.ratio[2], 0.3, 1e-15, 0);
  const std::vector<Region> no_n{H, O};
  const RegionFigures g = region_figures(no_n, no_n);
  HOIL_CHECK(std::isnan(g.accuracy[2]) && g.ratio[2] == 0.0 && g.accuracy[0] == 1.0);
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)region_figures(expert, no_n), "learner-side labels: expected 10, got 2");
}

void rewards() {
  RewardNormalizer normalizer;
  std::vector<float> first{2, 4, 3};
  normalizer.normalize(std::span(first));
  HOIL_CHECK(first == (std::vector<float>{0.0f, 1.0f, 0.5f}));
  std::vector<float> second{6, 4};  // bounds widen to [2, 6]
  normalizer.normalize(std::span(second));
  HOIL_CHECK(second == (std::vector<float>{1.0f, 0.5f}));
  RewardNormalizer flat;
  std::vector<double> same{7, 7};
  flat.normalize(std::span(same));
  HOIL_CHECK(same[0] == 0.5 && same[1] == 0.5);
  std::vector<double> bad{1, std::nan("")};
  HOIL_CHECK_THROWS(hoil::error, flat.normalize(std::span(bad)), "not finite");
}

}  // namespace

int main() {
  return hoil::test::run("diagnostics_test", [] {
    labels();
    figures();
    rewards();
  });
}
