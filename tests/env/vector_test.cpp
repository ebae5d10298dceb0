// The vectorised environment: the same trajectories on 1 and 2 threads, each copy the trajectory
// of a single environment seeded from (seed, copy index), automatic resets that keep the ended
// episode's last state; the thread pool; the store of expert views that only the coexistence
// channel can read.
#include <array>
#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "check.hpp"
#include "hoil/env/mujoco.hpp"

// What the coexistence channel will do (process layer): define CoexistenceAccess, the one type
// that can make the key to the store.
namespace hoil {
struct CoexistenceAccess {
  static ExpertViewKey key() { return {}; }
};
}  // namespace hoil

namespace {

using namespace hoil;
using namespace hoil::mujoco;

template <typename Task>
struct Recording {
  std::vector<typename Environment<Task>::state_type> states;
  std::vector<StepResult> results;
};

template <typename Task>
Recording<Task> record(std::size_t copies, std::size_t threads, int steps) {
  VectorEnvironment<Task> vec(copies, threads);
  vec.reset(2024);
  Rng rng(7);
  std::vector<float> actions(copies * Task::action_size);
  Recording<Task> out;
  for (int t = 0; t < steps; ++t) {
    for (auto& a : actions) a = static_cast<float>(rng.uniform(-1.0, 1.0));
    vec.step(actions);
    out.states.insert(out.states.end(), vec.states().begin(), vec.states().end());
    out.states.insert(out.states.end(), vec.final_states().begin(), vec.final_states().end());
    out.results.insert(out.results.end(), vec.results().begin(), vec.results().end());
  }
  return out;
}

bool same(const std::vector<StepResult>& a, const std::vector<StepResult>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const StepResult& x, const StepResult& y) {
    return x.reward == y.reward && x.terminated == y.terminated && x.truncated == y.truncated;
  });
}

template <typename Task>
void thread_count_does_not_matter(std::size_t copies, int steps) {
  const auto one = record<Task>(copies, 1, steps);
  const auto two = record<Task>(copies, 2, steps);
  const auto three = record<Task>(copies, 3, steps);
  HOIL_CHECK_MSG(one.states == two.states && same(one.results, two.results),
                 std::string(Task::name) + ": 1 and 2 threads differ");
  HOIL_CHECK_MSG(one.states == three.states && same(one.results, three.results),
                 std::string(Task::name) + ": 1 and 3 threads differ");
}

// Copy i behaves as a single environment reset with Rng::derive(seed, i).next() that resets
// itself from its own stream whenever an episode ends.
void copies_are_seeded_by_index() {
  constexpr std::size_t copies = 3;
  VectorEnvironment<HopperTask> vec(copies, 2);
  vec.reset(5);
  std::vector<Hopper> singles(copies);
  for (std::size_t i = 0; i < copies; ++i) singles[i].reset(Rng::derive(5, i).next());
  Rng rng(1);
  std::vector<float> actions(copies * 3);
  std::size_t resets = 0;
  for (int t = 0; t < 120; ++t) {
    for (auto& a : actions) a = static_cast<float>(rng.uniform(-1.0, 1.0));
    vec.step(actions);
    for (std::size_t i = 0; i < copies; ++i) {
      const StepResult r = singles[i].step(std::span<const float>(actions).subspan(i * 3, 3));
      HOIL_CHECK(vec.results()[i].reward == r.reward && vec.results()[i].terminated == r.terminated);
      HOIL_CHECK(vec.final_states()[i] == singles[i].state());
      if (r.terminated || r.truncated) {
        singles[i].reset();
        ++resets;
        HOIL_CHECK(vec.states()[i] != vec.final_states()[i]);
      } else {
        HOIL_CHECK(vec.states()[i] == vec.final_states()[i]);
      }
      HOIL_CHECK(vec.states()[i] == singles[i].state());
    }
  }
  HOIL_CHECK_MSG(resets >= copies, "random Hopper episodes should have ended and restarted");
  // Copies differ from one another; the environment moves with its pool.
  VectorEnvironment<HopperTask> moved = std::move(vec);
  moved.reset(5);
  HOIL_CHECK(moved.threads() == 2);
  moved.step(std::vector<float>(copies * 3, 0.0f));
  vec = std::move(moved);
  HOIL_CHECK(vec.states()[0] != vec.states()[1] && vec.states()[1] != vec.states()[2]);
}

void thread_pool_runs_every_index_once() {
  ThreadPool pool(3);
  HOIL_CHECK(pool.size() == 3);
  std::vector<std::atomic<int>> hits(1000);
  for (int round = 0; round < 50; ++round) {
    pool.for_each_index(hits.size(), [&](std::size_t i) { hits[i].fetch_add(1); });
  }
  bool all = true;
  for (const auto& h : hits) all = all && h.load() == 50;
  HOIL_CHECK(all);
  pool.for_each_index(0, [](std::size_t) { throw std::logic_error("never called"); });
  HOIL_CHECK_THROWS(std::runtime_error,
                    pool.for_each_index(10, [](std::size_t i) {
                      if (i == 7) throw std::runtime_error("copy 7 failed");
                    }),
                    "copy 7 failed");
  std::atomic<int> after{0};
  pool.for_each_index(4, [&](std::size_t) { after.fetch_add(1); });  // still usable
  HOIL_CHECK(after.load() == 4);
}

// The learner's side cannot make a key; the channel's side reads exactly what was stored.
static_assert(!std::is_default_constructible_v<ExpertViewKey>);
template <typename Store>
concept readable_without_key = requires(const Store& s, ExpertViewHandle h) { s.get(h); };
static_assert(!readable_without_key<ExpertViewStore<Hopper::expert_space>>);
static_assert(!std::is_copy_constructible_v<ExpertViewStore<Hopper::expert_space>>);

void expert_views_wait_for_the_channel() {
  VectorEnvironment<HopperTask> vec(4, 2);
  vec.reset(9);
  ExpertViewStore<Hopper::expert_space> store;
  std::array<ExpertViewHandle, 4> handles;
  vec.store_expert_views(store, handles);
  HOIL_CHECK(store.size() == 4);
  const ExpertViewKey key = CoexistenceAccess::key();
  for (std::size_t i = 0; i < 4; ++i) {
    HOIL_CHECK(store.get(handles[i], key) == vec.copy(i).expert_view(vec.states()[i]));
  }
  std::array<ExpertViewHandle, 3> too_few;
  HOIL_CHECK_THROWS(invalid_argument, vec.store_expert_views(store, too_few), "expert view handles: expected 4, got 3");

  ExpertViewStore<Hopper::expert_space> other;
  HOIL_CHECK_THROWS(invalid_argument, (void)other.get(handles[0], key), "belongs to another store");
  HOIL_CHECK_THROWS(invalid_argument, (void)store.get(ExpertViewHandle{}, key), "the handle is empty");
  store.clear();
  HOIL_CHECK_THROWS(invalid_argument, (void)store.get(handles[0], key), "before the store was cleared");
  const ExpertViewHandle fresh = store.put(vec.copy(0).expert_view(vec.states()[0]));
  HOIL_CHECK(fresh != handles[0] && store.get(fresh, key) == vec.copy(0).expert_view(vec.states()[0]));
  // Moving the store keeps its handles valid.
  ExpertViewStore<Hopper::expert_space> moved = std::move(store);
  HOIL_CHECK(moved.get(fresh, key) == vec.copy(0).expert_view(vec.states()[0]));
}

}  // namespace

int main() {
  return hoil::test::run("env_mujoco_vector_test", [] {
    thread_count_does_not_matter<HopperTask>(5, 150);
    thread_count_does_not_matter<Walker2dTask>(4, 100);
    thread_count_does_not_matter<SwimmerTask>(3, 100);
    thread_count_does_not_matter<ReacherTask>(4, 120);
    thread_count_does_not_matter<HumanoidTask>(3, 60);
    copies_are_seeded_by_index();
    thread_pool_runs_every_index_once();
    expert_views_wait_for_the_channel();
  });
}
