// Labels, the H/O/N figures on a batch built so that the answer is known, a discriminator's
// preferred actions on classifiers whose preferences are known, and reward normalisation into
// [0, 1].
#include <cmath>
#include <vector>

#include "check.hpp"
#include "hoil/process/diagnostics.hpp"
#include "hoil/process/labels.hpp"
#include "hoil/process/preferred_actions.hpp"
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

// Instances (feature 0: the action a state calls for; feature 1: anything; last row: the action
// taken), scored by two classifiers: one that knows the action each state calls for, and one that
// only likes action 0 (as a discriminator that tells states apart and carries the action prior).
void preferred() {
  using hoil::Matrix;
  const std::vector<int> calls_for{0, 1, 2, 2, 1, 0, 0, 2, 1, 1};
  const std::vector<int> taken{0, 1, 2, 0, 0, 0, 1, 2, 1, 2};  // 6 of 10 as called for
  Matrix<float> instances(3, 10);
  for (int i = 0; i < 10; ++i) instances.col(i) << float(calls_for[std::size_t(i)]), float(i), float(taken[std::size_t(i)]);
  Matrix<float> z;
  const auto knows_actions = [&](const Matrix<float>& b) -> const Matrix<float>& {
    z = -(b.row(0) - b.row(2)).array().square().matrix();
    return z;
  };
  const auto likes_noop = [&](const Matrix<float>& b) -> const Matrix<float>& {
    z = b.row(1) + (b.row(2).array() == 0).cast<float>().matrix() * 0.5f;
    return z;
  };
  for (const std::size_t batch : {std::size_t(256), std::size_t(3)}) {  // one batch, and four with a short last one
    const PreferredActions k = preferred_actions<float>(instances, 3, knows_actions, 2048, batch);
    HOIL_CHECK(k.instances() == 10 && k.ties == 0);
    HOIL_CHECK_CLOSE(k.agreement, 0.6, 1e-12, 0);
    HOIL_CHECK(k.preferred == (std::vector<double>{0.3, 0.4, 0.3}));
    HOIL_CHECK(k.taken == (std::vector<double>{0.4, 0.3, 0.3}));
    HOIL_CHECK_CLOSE(k.most_taken(), 0.4, 1e-12, 0);
    const PreferredActions n = preferred_actions<float>(instances, 3, likes_noop, 2048, batch);
    HOIL_CHECK(n.preferred == (std::vector<double>{1.0, 0.0, 0.0}));
    HOIL_CHECK_CLOSE(n.agreement, n.most_taken(), 1e-12, 0);  // the prior's share, no more
    // Each instance's preferred action, in order, and how often two classifiers share it: the
    // three states that call for action 0.
    HOIL_CHECK(k.choices == (std::vector<std::size_t>{0, 1, 2, 2, 1, 0, 0, 2, 1, 1}));
    HOIL_CHECK(n.choices == std::vector<std::size_t>(10, 0));
    HOIL_CHECK_CLOSE(preference_agreement(k, n), 0.3, 1e-12, 0);
    HOIL_CHECK_CLOSE(preference_agreement(k, k), 1.0, 1e-12, 0);
  }
  // At most `sample` instances, evenly spaced: columns 0, 2, 4, 6 and 8 (the first five would
  // prefer 0, 1, 2, 2, 1 and take 0, 1, 2, 0, 0).
  const PreferredActions half = preferred_actions<float>(instances, 3, knows_actions, 5, 2);
  HOIL_CHECK(half.instances() == 5);
  HOIL_CHECK_CLOSE(half.agreement, 0.6, 1e-12, 0);  // 0, 2 and 8 are taken as called for; 4 and 6 are not
  HOIL_CHECK(half.preferred == (std::vector<double>{0.4, 0.4, 0.2}));
  HOIL_CHECK(half.taken == (std::vector<double>{0.4, 0.4, 0.2}));
  HOIL_CHECK(half.choices == (std::vector<std::size_t>{0, 2, 1, 0, 1}));
  const PreferredActions all = preferred_actions<float>(instances, 3, knows_actions);
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)preference_agreement(all, half), "instances of the second");
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)preference_agreement(PreferredActions{}, PreferredActions{}), "no instances");
  // The same figures from choices made by anyone (a scripted expert, say) against the actions taken.
  const PreferredActions chosen = tally_preferences({0, 1, 2}, {0, 1, 1}, 3);
  HOIL_CHECK(chosen.instances() == 3 && chosen.ties == 0);
  HOIL_CHECK_CLOSE(chosen.agreement, 2.0 / 3, 1e-12, 0);
  HOIL_CHECK(chosen.preferred == (std::vector<double>{1.0 / 3, 1.0 / 3, 1.0 / 3}));
  HOIL_CHECK(chosen.taken == (std::vector<double>{1.0 / 3, 2.0 / 3, 0.0}));
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)tally_preferences({0, 1}, {0}, 3), "own actions");
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)tally_preferences({0, 3}, {0, 1}, 3), "instance 1 has action 3 preferred");
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)tally_preferences({}, {}, 3), "no instances");
  // Ties go to the lowest action, and are counted.
  const auto flat = [&](const Matrix<float>& b) -> const Matrix<float>& { return z = Matrix<float>::Zero(1, b.cols()); };
  const PreferredActions tied = preferred_actions<float>(instances, 3, flat);
  HOIL_CHECK(tied.preferred == (std::vector<double>{1.0, 0.0, 0.0}) && tied.ties == 10);
  // Bad input: an action that is no index, logits of the wrong shape or not finite, no sample.
  for (const float action : {3.0f, 1.5f, -1.0f, std::nanf("")}) {
    Matrix<float> bad = instances;
    bad(2, 4) = action;
    HOIL_CHECK_THROWS(hoil::invalid_argument, (void)preferred_actions<float>(bad, 3, flat), "instance 4's action is");
  }
  const auto short_logits = [&](const Matrix<float>& b) -> const Matrix<float>& { return z = Matrix<float>::Zero(1, b.cols() - 1); };
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)preferred_actions<float>(instances, 3, short_logits), "logits");
  const auto nan_logits = [&](const Matrix<float>& b) -> const Matrix<float>& {
    z = Matrix<float>::Zero(1, b.cols());
    if (b(2, 0) == 2) z(0, 0) = std::nanf("");
    return z;
  };
  HOIL_CHECK_THROWS(hoil::numeric_error, (void)preferred_actions<float>(instances, 3, nan_logits), "the logit of action 2 on instance 0");
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)preferred_actions<float>(instances, 1, flat), "two actions or more");
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)preferred_actions<float>(instances, 3, flat, 0), "must be positive");
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)preferred_actions<float>(instances, 3, flat, 8, 0), "must be positive");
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
    preferred();
    rewards();
  });
}
