// pi_2's behaviour cloning on the initial data's O_L view: the pretraining every method shares
// (paper appendix: "pi_2 ... pretrained for 100 epochs for all methods using evolving data") and
// the whole of the BC baseline. The rows of HoilData::initial_learner are O_L's features, then
// the action's rows.
#pragma once

#include <string_view>
#include <cstddef>
#include <cstdint>

#include "hoil/core/archive.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/process/behaviour_cloning.hpp"

namespace hoil::process {

template <typename Agent>
class InitialDataCloning {
  using T = typename Agent::T;
  using Input = typename Agent::Input;

public:
  // Adds the observations to the agent's normaliser (what BehaviourCloning expects of it).
  InitialDataCloning(Agent& agent, const Matrix<float>& initial_learner, const SupervisedSettings& settings,
                     std::uint64_t seed)
      : observations_(initial_learner.topRows(Eigen::Index(Agent::features)).template cast<Input>()),
        actions_(initial_learner.bottomRows(initial_learner.rows() - Eigen::Index(Agent::features)).template cast<T>()),
        cloning_(settings, seed) {
    agent.observe(observations_);
  }

  // `epochs` passes over the initial data; the last one's mean loss.
  double train(Agent& agent, std::size_t epochs) { return cloning_.train(agent, observations_, actions_, epochs); }

  // For checkpoints: the cloning's optimizer and generator (the data are the constructor's).
  void save_state(ArchiveWriter& writer, std::string_view prefix) const { cloning_.save_state(writer, prefix); }
  void load_state(const ArchiveReader& reader, std::string_view prefix) { cloning_.load_state(reader, prefix); }

private:
  Matrix<Input> observations_;
  Matrix<T> actions_;
  BehaviourCloning<Agent> cloning_;
};

// The seed of pi_2's behaviour cloning in every learner: stream 26 of the learner's seed.
[[nodiscard]] inline std::uint64_t cloning_seed(std::uint64_t learner_seed) noexcept {
  return Rng::derive(learner_seed, 26).next();
}

// pi_2's pretraining in the learners that go on to train it (the adversarial family, TPIL, LBC):
// settings.epochs epochs on the initial data; none when that is 0.
template <typename Agent>
void pretrain_policy(Agent& agent, const Matrix<float>& initial_learner, const SupervisedSettings& settings,
                     std::uint64_t learner_seed) {
  if (settings.epochs == 0) return;
  InitialDataCloning<Agent> cloning(agent, initial_learner, settings, cloning_seed(learner_seed));
  cloning.train(agent, settings.epochs);
}

}  // namespace hoil::process
