// The full observation and the two views of every task: their sizes (appendix table tab:RL-info),
// that O_E and O_L partition the full observation, and that the full observation is the
// Gymnasium v4 vector recomputed here from mjData.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "check.hpp"
#include "hoil/env/mujoco.hpp"

namespace {

using namespace hoil;
using namespace hoil::mujoco;

template <typename Env, std::size_t N, std::size_t E, std::size_t L>
void sizes_are() {
  static_assert(Env::observation_space::flat_size() == N);
  static_assert(Env::expert_space::flat_size() == E && Env::learner_space::flat_size() == L);
  static_assert(std::tuple_size_v<typename Env::state_type> == N);
  static_assert(HeterogeneousEnvironment<Env>);
}

// Sizes from the issue: Walker2d 8/9, Swimmer 4/4, Reacher 5/6, Hopper 6/5, Humanoid 188/188.
void view_sizes() {
  sizes_are<Hopper, 11, 6, 5>();
  sizes_are<Walker2d, 17, 8, 9>();
  sizes_are<Swimmer, 8, 4, 4>();
  sizes_are<Reacher, 11, 5, 6>();
  sizes_are<Humanoid, 376, 188, 188>();
}

// With a state whose entry i is i, the two views show which indices they took: together every
// index once.
template <typename Env>
void views_partition() {
  const Env env;
  typename Env::state_type s{};
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<float>(i);
  std::vector<int> count(s.size(), 0);
  for (const float v : env.expert_view(s)) ++count[static_cast<std::size_t>(v)];
  for (const float v : env.learner_view(s)) ++count[static_cast<std::size_t>(v)];
  HOIL_CHECK_MSG(std::ranges::all_of(count, [](int c) { return c == 1; }),
                 std::string(Env::task_type::name) + ": O_E and O_L do not partition the observation");
  HOIL_CHECK(env.full_view(s) == s);
}

void views_are_the_table_indices() {
  const Hopper hopper;
  typename Hopper::state_type s{};
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<float>(i);
  HOIL_CHECK((hopper.expert_view(s) == std::array<float, 6>{1, 3, 6, 7, 9, 10}));
  HOIL_CHECK((hopper.learner_view(s) == std::array<float, 5>{0, 2, 4, 5, 8}));
  const Humanoid humanoid;
  typename Humanoid::state_type h{};
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = static_cast<float>(i);
  const auto e = humanoid.expert_view(h);
  const auto l = humanoid.learner_view(h);
  HOIL_CHECK(e.front() == 2 && e[1] == 3 && e.back() == 375);
  HOIL_CHECK(l.front() == 0 && l[1] == 1 && l.back() == 374);
}

std::vector<float> as_floats(const mjtNum* values, int n) {
  std::vector<float> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = static_cast<float>(values[i]);
  return out;
}

template <typename Env>
void check_observation(const Env& env, const std::vector<float>& expected) {
  const auto& s = env.state();
  HOIL_CHECK_MSG(std::equal(s.begin(), s.end(), expected.begin(), expected.end()),
                 std::string(Env::task_type::name) + ": observation differs from its definition");
}

// The observation after a few steps from random actions, recomputed from mjData.
void observations_follow_their_definitions() {
  Rng rng(3);
  const auto run = [&](auto& env, auto expected_of) {
    env.reset(rng.next());
    check_observation(env, expected_of(env.data()));
    for (int t = 0; t < 20; ++t) {
      typename std::remove_cvref_t<decltype(env)>::action_type a{};
      for (auto& x : a) x = static_cast<float>(rng.uniform(-1.0, 1.0));
      if (const StepResult r = env.step(a); r.terminated || r.truncated) break;
      check_observation(env, expected_of(env.data()));
    }
  };
  const auto planar = [](int nq, int nv, int skip, bool clip) {
    return [=](const mjData& d) {
      auto out = as_floats(d.qpos + skip, nq - skip);
      for (int i = 0; i < nv; ++i) {
        out.push_back(static_cast<float>(clip ? std::clamp(d.qvel[i], -10.0, 10.0) : d.qvel[i]));
      }
      return out;
    };
  };
  Hopper hopper;
  run(hopper, planar(6, 6, 1, true));
  Walker2d walker;
  run(walker, planar(9, 9, 1, true));
  Swimmer swimmer;
  run(swimmer, planar(5, 5, 2, false));
  Reacher reacher;
  const int tip = mj_name2id(&reacher.model(), mjOBJ_BODY, "fingertip");
  const int target = mj_name2id(&reacher.model(), mjOBJ_BODY, "target");
  run(reacher, [&](const mjData& d) {
    std::vector<float> out{static_cast<float>(std::cos(d.qpos[0])), static_cast<float>(std::cos(d.qpos[1])),
                           static_cast<float>(std::sin(d.qpos[0])), static_cast<float>(std::sin(d.qpos[1])),
                           static_cast<float>(d.qpos[2]), static_cast<float>(d.qpos[3]),
                           static_cast<float>(d.qvel[0]), static_cast<float>(d.qvel[1])};
    for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(d.xpos[3 * tip + k] - d.xpos[3 * target + k]));
    return out;
  });
  Humanoid humanoid;
  run(humanoid, [](const mjData& d) {
    std::vector<float> out = as_floats(d.qpos + 2, 22);
    using Part = std::pair<const mjtNum*, int>;
    for (const auto& [field, n] : {Part{d.qvel, 23}, Part{d.cinert, 140}, Part{d.cvel, 84},
                                   Part{d.qfrc_actuator, 23}, Part{d.cfrc_ext, 84}}) {
      const auto part = as_floats(field, n);
      out.insert(out.end(), part.begin(), part.end());
    }
    return out;
  });
}

// Hopper clips velocities at ±10 in its observation (and only there).
void hopper_clips_velocities() {
  Hopper hopper;
  hopper.reset(5);
  const std::array<double, 6> qpos{0.0, 1.25, 0.0, 0.0, 0.0, 0.0};
  const std::array<double, 6> qvel{50.0, -50.0, 3.0, 0.0, 0.0, 0.0};
  hopper.set_state(qpos, qvel);
  HOIL_CHECK(hopper.state()[5] == 10.0f && hopper.state()[6] == -10.0f && hopper.state()[7] == 3.0f);
  HOIL_CHECK(hopper.data().qvel[0] == 50.0);
}

// The humanoid falls onto the floor within a few dozen steps; cfrc_ext must then hold the contact
// forces (it stays zero unless mj_rnePostConstraint runs).
void humanoid_sees_contact_forces() {
  Humanoid humanoid;
  humanoid.reset(7);
  const std::array<float, 17> still{};
  bool contact_seen = false;
  for (int t = 0; t < 60 && !contact_seen; ++t) {
    const StepResult r = humanoid.step(still);
    const auto& s = humanoid.state();
    contact_seen = humanoid.data().ncon > 0 &&
                   std::any_of(s.begin() + 292, s.end(), [](float v) { return v != 0.0f; });
    if (r.terminated) break;
  }
  HOIL_CHECK_MSG(contact_seen, "Humanoid: no contact force appeared in cfrc_ext");
}

}  // namespace

int main() {
  return hoil::test::run("env_mujoco_views_test", [] {
    view_sizes();
    views_partition<Hopper>();
    views_partition<Walker2d>();
    views_partition<Swimmer>();
    views_partition<Reacher>();
    views_partition<Humanoid>();
    views_are_the_table_indices();
    observations_follow_their_definitions();
    hopper_clips_velocities();
    humanoid_sees_contact_forces();
  });
}
