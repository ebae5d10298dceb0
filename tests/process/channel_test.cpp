// The coexistence channel counts queries, enforces absolute and ratio budgets, refuses past them
// without counting, and answers only for its own handles; the query strategies choose what the
// paper says, within the budget.
#include <array>
#include <vector>

#include "check.hpp"
#include "hoil/core/spaces/box.hpp"
#include "hoil/process/coexistence_channel.hpp"
#include "hoil/process/query_strategies.hpp"

namespace {

using namespace hoil;
using namespace hoil::process;
using Channel = CoexistenceChannel<Box<2>>;

void absolute_budget() {
  Channel channel(QueryBudget::absolute(2));
  const auto a = channel.store().put({1, 2});
  const auto b = channel.store().put({3, 4});
  const auto c = channel.store().put({5, 6});
  HOIL_CHECK(channel.query(b) == (Box<2>::value_type{3, 4}));
  HOIL_CHECK(channel.query(a) == (Box<2>::value_type{1, 2}));
  HOIL_CHECK(channel.queries() == 2 && channel.remaining() == 0);
  HOIL_CHECK_THROWS(budget_exhausted, (void)channel.query(c), "budget (2 queries) is spent after 2 queries");
  HOIL_CHECK(channel.queries() == 2);
}

void ratio_budget() {
  Channel channel(QueryBudget::ratio(0.1));
  std::vector<ExpertViewHandle> handles;
  for (int i = 0; i < 30; ++i) handles.push_back(channel.store().put({float(i), 0}));
  HOIL_CHECK(channel.remaining() == 0);  // no samples yet, no queries
  channel.add_learner_samples(25);       // floor(2.5) = 2
  std::vector<Box<2>::value_type> views;
  HOIL_CHECK(channel.query(handles, views) == 2);
  HOIL_CHECK(views.size() == 2 && views[1][0] == 1.0f);
  channel.add_learner_samples(15);  // 40 samples: 4 in all
  HOIL_CHECK(channel.query(std::span(handles).subspan(2), views) == 2);
  HOIL_CHECK(channel.queries() == 4 && views.size() == 4 && views[3][0] == 3.0f);
  HOIL_CHECK_THROWS(invalid_argument, (void)QueryBudget::ratio(0.0), "outside (0, 1]");
  HOIL_CHECK_THROWS(invalid_argument, (void)QueryBudget::ratio(1.5), "outside (0, 1]");
  HOIL_CHECK_THROWS(invalid_argument, (void)QueryBudget::ratio(std::nan("")), "outside (0, 1]");
  HOIL_CHECK(QueryBudget::none().allowed(1'000'000) == 0);
}

void foreign_and_stale_handles() {
  Channel one(QueryBudget::absolute(10)), other(QueryBudget::absolute(10));
  const auto h = other.store().put({1, 1});
  HOIL_CHECK_THROWS(invalid_argument, (void)one.query(h), "belongs to another store");
  HOIL_CHECK_THROWS(invalid_argument, (void)one.query(ExpertViewHandle{}), "empty");
  const auto mine = one.store().put({2, 2});
  one.clear_store();
  HOIL_CHECK_THROWS(invalid_argument, (void)one.query(mine), "before the store was cleared");
  HOIL_CHECK(one.queries() == 0);
  HOIL_CHECK(EvaluationAccess<Box<2>>::view(other, h) == (Box<2>::value_type{1, 1}) && other.queries() == 0);
}

void strategies() {
  Rng rng(1);
  const std::vector<float> d2{0.9f, 0.2f, 0.7f, 0.6f, 0.95f};
  const std::vector<float> g2{0.8f, 0.9f, 0.3f, 0.6f, 0.7f};
  std::vector<std::size_t> chosen;
  RejectionQuery{}.select({d2, g2}, 10, rng, chosen);
  HOIL_CHECK(chosen == (std::vector<std::size_t>{0, 3, 4}));
  // With room for two of the three, the highest D2 * g2 go first: 0.72 (0), 0.665 (4), 0.36 (3).
  RejectionQuery{}.select({d2, g2}, 2, rng, chosen);
  HOIL_CHECK(chosen == (std::vector<std::size_t>{0, 4}));
  HOIL_CHECK_THROWS(invalid_argument, RejectionQuery{}.select({d2, {}}, 2, rng, chosen), "coverage scores: expected 5, got 0");
  // fill_budget: samples below the thresholds qualify too, ranked by D2 * g2: 0.72 (0), 0.665 (4),
  // 0.36 (3), 0.21 (2), 0.18 (1).
  RejectionQuery{.fill_budget = true}.select({d2, g2}, 4, rng, chosen);
  HOIL_CHECK(chosen == (std::vector<std::size_t>{0, 4, 3, 2}));
  RejectionQuery{.fill_budget = true}.select({d2, g2}, 10, rng, chosen);
  HOIL_CHECK(chosen == (std::vector<std::size_t>{0, 1, 2, 3, 4}));  // all fit: batch order
  ThresholdQuery{}.select({d2, {}}, 10, rng, chosen);
  HOIL_CHECK(chosen == (std::vector<std::size_t>{0, 2, 3, 4}));
  NeverQuery{}.select({d2, g2}, 10, rng, chosen);
  HOIL_CHECK(chosen.empty());
  // RandomQuery picks about `probability` of the samples.
  std::vector<float> many(20000, 0.5f);
  RandomQuery{.probability = 0.1}.select({many, {}}, 100000, rng, chosen);
  HOIL_CHECK_CLOSE(double(chosen.size()) / 20000, 0.1, 0, 0.01);
  RandomQuery{.probability = 0.1}.select({many, {}}, 7, rng, chosen);
  HOIL_CHECK(chosen.size() == 7);
}

// A user's strategy may choose any index; one outside the batch is refused, naming it, before
// anything is queried (past the batch it read beyond the rollout's handles).
struct OutOfBatchQuery {
  std::size_t index = 0;
  void select(const QueryScores&, std::size_t, Rng&, std::vector<std::size_t>& chosen) const { chosen = {0, index}; }
};

void strategy_outside_the_batch() {
  Channel channel(QueryBudget::absolute(10));
  Rng rng(1);
  const std::vector<float> d2(5, 0.9f);
  std::vector<std::size_t> chosen;
  HOIL_CHECK_THROWS(invalid_argument, select_granted(OutOfBatchQuery{.index = 5}, QueryScores{d2, {}}, 5, channel, rng, chosen),
                    "the query strategy chose sample 5 of a batch of 5");
  select_granted(OutOfBatchQuery{.index = 4}, QueryScores{d2, {}}, 5, channel, rng, chosen);
  HOIL_CHECK(chosen == (std::vector<std::size_t>{0, 4}));
}

}  // namespace

int main() {
  return hoil::test::run("channel_test", [] {
    strategy_outside_the_batch();
    absolute_budget();
    ratio_budget();
    foreign_and_stale_handles();
    strategies();
  });
}
