// hoil::mujoco::Environment<Task>: a MuJoCo task as a HeterogeneousEnvironment. The state is the
// task's full Gymnasium v4 observation; the expert's view O_E and the learner's view O_L pick the
// appendix's index sets out of it, and the full observation itself is there for training experts.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include <mujoco/mujoco.h>

#include "hoil/core/archive.hpp"
#include "hoil/core/checkpoint.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/spaces/box.hpp"
#include "hoil/core/spaces/index_split.hpp"
#include "hoil/env/mujoco/data_state.hpp"
#include "hoil/env/mujoco/model.hpp"
#include "hoil/env/mujoco/task.hpp"

namespace hoil::mujoco {

template <MujocoTask Task>
class Environment {
public:
  using task_type = Task;
  static constexpr std::size_t observation_size = Task::observation_size;
  static constexpr std::size_t action_size = Task::action_size;
  using observation_space = Box<observation_size>;
  using state_type = typename observation_space::value_type;
  using expert_space = IndexSplit<observation_size, Task::expert_indices.size()>;
  using learner_space = IndexSplit<observation_size, Task::learner_indices.size()>;
  using action_space = Box<action_size>;
  using action_type = typename action_space::value_type;

  static constexpr expert_space expert_split{Task::expert_indices};
  static constexpr learner_space learner_split{Task::learner_indices};

  // The task's model, compiled on first use and shared by every environment of this task.
  [[nodiscard]] static const SharedModel& shared_model() {
    static const SharedModel model =
        load_model(Task::mjcf, hoil::detail::concat(Task::name, ".xml"));
    return model;
  }

  // Until the first reset the environment refuses to step.
  Environment() : Environment(shared_model()) {}

  // On a model compiled elsewhere (a variant of the task's MJCF); its sizes must be the task's.
  explicit Environment(SharedModel model) : model_(checked(std::move(model))), data_(*model_) {}

  Environment(const Environment& other)
      : model_(other.model_),
        data_(*other.model_, other.data_),
        state_(other.state_),
        rng_(other.rng_),
        elapsed_(other.elapsed_),
        running_(other.running_) {}
  Environment& operator=(const Environment& other) {
    if (this != &other) *this = Environment(other);
    return *this;
  }
  Environment(Environment&&) noexcept = default;
  Environment& operator=(Environment&&) noexcept = default;
  ~Environment() = default;

  // Reseeds the environment's stream and starts an episode.
  void reset(std::uint64_t seed) {
    rng_.reseed(seed);
    reset();
  }

  // Starts the next episode from the current stream (what a vectorised environment does when an
  // episode ends), as Gymnasium does: mj_resetData, the task's noise, mj_forward.
  void reset() {
    mjData* data = data_.get();
    mj_resetData(model_.get(), data);
    Task::reset(*model_, *data, rng_);
    refresh();
    elapsed_ = 0;
    running_ = true;
  }

  // Throws invalid_argument if an action entry is not finite (NaN or infinite), and hoil::error
  // if the episode has ended or was never started. Controls are passed to MuJoCo unclipped, as
  // Gymnasium does: MuJoCo clamps them to the control range, the control cost sees them as given.
  StepResult step(const action_type& action) { return step(std::span<const float>(action)); }

  // As above, for an action of run-time length (a network's output); throws invalid_argument
  // unless it has action_size entries.
  StepResult step(std::span<const float> action) {
    require_size(action.size(), action_size, Task::name, ": action size");
    for (std::size_t i = 0; i < action_size; ++i) {
      if (!std::isfinite(action[i])) {
        throw invalid_argument(hoil::detail::concat(Task::name, ": action[", i, "] is ", action[i],
                                              "; every entry of an action must be finite"));
      }
    }
    if (!running_) {
      throw error(hoil::detail::concat(Task::name, ": step() called ",
                                 elapsed_ == 0 ? "before the first reset" : "after the episode ended",
                                 "; call reset() first"));
    }
    mjData* data = data_.get();
    const typename Task::Before before = Task::before_step(*model_, *data);
    for (std::size_t i = 0; i < action_size; ++i) data->ctrl[i] = action[i];
    for (int k = 0; k < Task::frame_skip; ++k) mj_step(model_.get(), data);
    if constexpr (Task::needs_contact_forces) mj_rnePostConstraint(model_.get(), data);
    Task::observe(*model_, *data, std::span<float, observation_size>(state_));
    ++elapsed_;
    const StepResult result{.reward = Task::reward(*model_, *data, before),
                            .terminated = !Task::healthy(*data),
                            .truncated = elapsed_ >= Task::time_limit};
    running_ = !(result.terminated || result.truncated);
    return result;
  }

  // Puts the simulation in (qpos, qvel), as Gymnasium's set_state does, and continues the
  // episode from there (the step count is kept). Throws invalid_argument on wrong sizes or
  // entries that are not finite.
  void set_state(std::span<const double> qpos, std::span<const double> qvel) {
    require_size(qpos.size(), static_cast<std::size_t>(Task::nq), Task::name, ": qpos size");
    require_size(qvel.size(), static_cast<std::size_t>(Task::nv), Task::name, ": qvel size");
    require_finite("qpos", qpos);
    require_finite("qvel", qvel);
    mjData* data = data_.get();
    std::copy(qpos.begin(), qpos.end(), data->qpos);
    std::copy(qvel.begin(), qvel.end(), data->qvel);
    refresh();
    running_ = true;
  }

  // For checkpoints: the simulation (see data_state.hpp), the observation, the generator and
  // the episode's step count. Loading checks every field before changing anything.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    save_data(writer, p + "mjdata/", *data_.get());
    writer.add<float>(p + "observation", state_);
    save_rng(writer, p + "rng", rng_);
    writer.add_scalar<std::uint64_t>(p + "elapsed_steps", std::uint64_t(elapsed_));
    writer.add_scalar<std::uint8_t>(p + "running", running_ ? 1 : 0);
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    Data data(*model_, data_);
    load_data(reader, p + "mjdata/", *model_, *data.get());
    const auto observation = reader.finite_values<float>(p + "observation", observation_size);
    const Rng rng = read_rng(reader, p + "rng");
    const auto elapsed = read_count(reader, p + "elapsed_steps", std::uint64_t(Task::time_limit));
    const auto running = reader.scalar<std::uint8_t>(p + "running");
    if (running > 1) reader.fail_field(p + "running", hoil::detail::concat("is ", int(running), "; expected 0 or 1"));
    data_ = std::move(data);
    std::ranges::copy(observation, state_.begin());
    rng_ = rng;
    elapsed_ = int(elapsed);
    running_ = running == 1;
  }

  // The full observation (Gymnasium's), which is the state both views are taken from.
  [[nodiscard]] const state_type& state() const noexcept { return state_; }
  [[nodiscard]] typename expert_space::value_type expert_view(const state_type& s) const noexcept {
    return expert_split.select(s);
  }
  [[nodiscard]] typename learner_space::value_type learner_view(const state_type& s) const noexcept {
    return learner_split.select(s);
  }
  [[nodiscard]] const state_type& full_view(const state_type& s) const noexcept { return s; }

  // The task's name (IdentifiedEnvironment), also on a variant model of the task.
  [[nodiscard]] static std::string identity() { return std::string(Task::name); }

  // The task's health test on the current simulation state; a step terminates when it fails.
  [[nodiscard]] bool healthy() const noexcept { return Task::healthy(*data_.get()); }
  [[nodiscard]] bool running() const noexcept { return running_; }
  [[nodiscard]] int elapsed_steps() const noexcept { return elapsed_; }
  // Simulated seconds per step (Gymnasium's dt).
  [[nodiscard]] double dt() const noexcept { return detail::step_duration(*model_, Task::frame_skip); }

  [[nodiscard]] const mjModel& model() const noexcept { return *model_; }
  [[nodiscard]] const mjData& data() const noexcept { return *data_.get(); }

private:
  static SharedModel checked(SharedModel model) {
    if (!model) throw invalid_argument(hoil::detail::concat(Task::name, ": no model given"));
    const auto require = [&](const char* field, int actual, int expected) {
      if (actual != expected) {
        throw invalid_argument(hoil::detail::concat(Task::name, ": the model has ", field, " = ", actual,
                                              ", the task needs ", expected));
      }
    };
    require("nq", model->nq, Task::nq);
    require("nv", model->nv, Task::nv);
    require("nu", model->nu, static_cast<int>(action_size));
    require("nbody", model->nbody, Task::nbody);
    return model;
  }

  static void require_finite(const char* what, std::span<const double> values) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) {
        throw invalid_argument(hoil::detail::concat(Task::name, ": ", what, "[", i, "] is ", values[i],
                                              "; it must be finite"));
      }
    }
  }

  // Recomputes what mjData derives from qpos and qvel, then the observation. The contact forces
  // are computed here as after a step, so the first observation is the same function of the
  // state as every later one.
  void refresh() {
    mjData* data = data_.get();
    mj_forward(model_.get(), data);
    if constexpr (Task::needs_contact_forces) mj_rnePostConstraint(model_.get(), data);
    Task::observe(*model_, *data, std::span<float, observation_size>(state_));
  }

  SharedModel model_;
  Data data_;
  state_type state_{};
  Rng rng_{0};
  int elapsed_ = 0;
  bool running_ = false;
};

}  // namespace hoil::mujoco
