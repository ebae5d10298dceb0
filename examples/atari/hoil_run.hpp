// The HOIL process on a task (tasks.hpp; hoil-atari --algo iwre, gail, iw, gail-rand, iw-rand,
// tpil, bc, lbc): demonstrations of the expert on O_E (the 84 x 84 x 4 screen), pi_1 and its
// initial data on both views, then pi_2 on the RAM with the chosen algorithm.
//
// pi_1 is "directly provided" (paper section 3.2: it "can be directly provided by any sources"):
// the expert (a built-in game's scripted player, or a ROM's RAM policy) taking a uniformly random
// action with probability --pi1-epsilon, so that its occupancy is the paper's mixture of an expert
// part and a non-expert part. It reads the game's RAM, not the screen, so the algorithms use it
// through its data. LBC needs pi_1 on O_E as its teacher: a Nature CNN cloned from pi_1's play on
// the screen (clone_teacher).
// The data stay in memory (a frame stack is 28,224 values; 20 episodes of each kind come to a few
// GB as floats) and are made afresh from --data-seed by every run, in seconds.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <hoil/algorithms.hpp>
#include <hoil/env/arcade.hpp>
#include <hoil/process/atari_networks.hpp>
#include <hoil/process/cloned_policy.hpp>
#include <hoil/process/hoil_data.hpp>

#include "../memory_limit.hpp"
#include "../output_folder.hpp"
#include "../pipeline.hpp"
#include "atari_ppo.hpp"
#include "options.hpp"
#include "play.hpp"
#include "tasks.hpp"

namespace hoil::examples {

// The bytes recorded data take until their matrices are built: the views as bytes, then as floats.
struct DataMemory {
  double limit;
  double used = 0;
};

// Episodes of the training environment (an episode ends with a life) played by `act` (RAM ->
// action) as instances (view; action) of each step, for the views asked for; the returns per
// episode. Episode e's game is seeded from (seed, e) when it starts a new game. `what` names the
// data in the error thrown when they would take more than `memory` has left.
template <typename Task, typename Act>
std::vector<double> record_instances(const Task& task, Act&& act, std::size_t episodes, std::uint64_t seed,
                                     Matrix<float>* expert, Matrix<float>* learner, const char* what, DataMemory& memory) {
  constexpr std::size_t pixels = arcade::FrameStack::size, ram = arcade::ram_size;
  const double bytes_per_step = double((expert ? pixels : 0) + (learner ? ram : 0)) * (1 + sizeof(float)) + 2 * sizeof(float);
  typename Task::Env env = task.environment();
  std::vector<std::uint8_t> frames, memories;
  std::vector<float> actions;
  std::vector<double> returns;
  for (std::size_t e = 0; e < episodes; ++e) {
    env.reset(Rng::derive(seed, e).next());
    double total = 0;
    for (;;) {
      const auto& state = env.state();
      memory.used += bytes_per_step;
      if (memory.used > memory.limit) {
        throw invalid_argument(hoil::detail::concat(
            "--episodes ", episodes, ": the ", what, " would take more than ", memory.limit / 1e9,
            " GB of memory (reached in life ", e + 1, ", after ", actions.size(), " steps); ask for fewer lives or "
            "set --data-memory (GB) higher"));
      }
      if (expert) {
        const auto& stack = env.expert_view(state);  // a reference where the state holds the stack
        frames.insert(frames.end(), stack.begin(), stack.end());
      }
      if (learner) memories.insert(memories.end(), state.ram.begin(), state.ram.end());
      const int action = act(state.ram);
      actions.push_back(float(action));
      const StepResult r = env.step(action);
      total += r.reward;
      if (r.terminated || r.truncated) break;
    }
    returns.push_back(total);
  }
  const auto n = Eigen::Index(actions.size());
  const auto with_actions = [&](const std::vector<std::uint8_t>& values, std::size_t features, Matrix<float>& out) {
    out.resize(Eigen::Index(features + 1), n);
    out.topRows(Eigen::Index(features)) =
        Eigen::Map<const Matrix<std::uint8_t>>(values.data(), Eigen::Index(features), n).cast<float>();
    out.bottomRows(1) = Eigen::Map<const Matrix<float>>(actions.data(), 1, n);
  };
  if (expert) with_actions(frames, pixels, *expert);
  if (learner) with_actions(memories, ram, *learner);
  return returns;
}

// The algorithms hoil-atari runs through the HOIL process (GAMA is omitted, as in the paper).
using AtariAlgorithms =
    AlgorithmList<algo::IWRE, algo::GAIL, algo::IW, algo::GAIL_Rand, algo::IW_Rand, algo::TPIL, algo::BC, algo::LBC>;

// What an algorithm's pretraining learned on the screens, for the progress line.
template <typename Algorithm>
std::string pretrained_on_screens(std::size_t epochs) {
  if constexpr (std::is_same_v<Algorithm, algo::BC> || std::is_same_v<Algorithm, algo::LBC>) {
    return "nothing on the screens";
  } else {
    const char* what = std::is_same_v<Algorithm, algo::TPIL> ? "TPIL's encoder" : "D1 and g1";
    return hoil::detail::concat(what, " on the screens for ", epochs, " epochs");
  }
}

// What LBC's teacher is: its last epoch's loss, its agreement with the scripted expert on the
// demonstrations' steps (data it did not learn from) beside the share of those steps that take
// the expert's most frequent action (what always playing that action would agree on), and its
// score on whole games from the screen.
struct TeacherFigures {
  std::uint64_t steps;  // of pi_1's play, whole lives: at least --teacher-steps
  double loss;
  double agreement_with_expert;
  double expert_most_frequent_action;
  Statistics score;
};

// The share of the instances (last row: the action index) that take the most frequent action.
inline double most_frequent_action_share(const Matrix<float>& instances, std::size_t actions) {
  std::vector<std::size_t> counts(actions, 0);
  for (Eigen::Index c = 0; c < instances.cols(); ++c) ++counts.at(std::size_t(instances(instances.rows() - 1, c)));
  return double(std::ranges::max(counts)) / double(instances.cols());
}

// The expert's own choice (no random actions) on the RAM of the `m` rollout samples that
// preferred_actions looks at (process::sampled_column), tallied against the action pi_2 took.
template <typename Task>
process::PreferredActions expert_on_rollout(const Task& task, const Matrix<float>& instances, std::size_t m) {
  auto expert = task.expert(0, 0.0);
  const auto n = std::size_t(instances.cols());
  std::vector<std::size_t> choices(m), taken(m);
  arcade::RamBytes ram;
  for (std::size_t j = 0; j < m; ++j) {
    const Eigen::Index column = process::sampled_column(j, n, m);
    for (std::size_t r = 0; r < ram.size(); ++r) ram[r] = std::uint8_t(instances(Eigen::Index(r), column));
    choices[j] = std::size_t(expert.act(ram));
    taken[j] = std::size_t(instances(instances.rows() - 1, column));
  }
  return process::tally_preferences(std::move(choices), taken, task.action_count);
}

// LBC's teacher, pi_1 on O_E: a Nature CNN (AtariNetworks::auxiliary_policy) cloned from pi_1's
// play on the screen, its actions the mode of its logits. As on MuJoCo, where the teacher gives
// pi_1's deterministic action, the labels are pi_1's deterministic action, the expert's
// choice before pi_1's random actions (so with this pi_1 the teacher tends to the expert as it
// learns), on the states pi_1 visits as it plays with them. pi_1 plays lives (its noise and its
// games from streams 8 and 9 of --data-seed, so every run of one data seed has the same teacher)
// for --teacher-steps steps; each chunk of at least teacher_chunk_steps steps is cloned for
// --teacher-epochs epochs and then dropped, so that memory holds one chunk. (In the paper pi_1
// learns on O_E for a quarter of pi_2's steps.) It becomes data.auxiliary_policy.
inline constexpr Eigen::Index teacher_chunk_steps = 4096;

// Whole lives of pi_1 from life `life` on, at least `steps` steps (life counts on): each step's
// screen and pi_1's deterministic action on it, one column each.
template <typename Task, typename Player>
Matrix<float> teacher_chunk(const Task& task, Player& pi1, std::uint64_t lives_seed, std::uint64_t& life,
                            Eigen::Index steps) {
  auto deterministic = task.expert(0, 0.0);
  typename Task::Env env = task.environment();
  std::vector<std::uint8_t> frames;
  std::vector<float> labels;
  while (Eigen::Index(labels.size()) < steps) {
    env.reset(Rng::derive(lives_seed, life++).next());
    for (;;) {
      const auto& state = env.state();
      const auto& stack = env.expert_view(state);  // a reference where the state holds the stack
      frames.insert(frames.end(), stack.begin(), stack.end());
      labels.push_back(float(deterministic.act(state.ram)));
      const StepResult r = env.step(pi1.act(state.ram));
      if (r.terminated || r.truncated) break;
    }
  }
  constexpr auto pixels = Eigen::Index(arcade::FrameStack::size);
  const auto n = Eigen::Index(labels.size());
  Matrix<float> chunk(pixels + 1, n);
  chunk.topRows(pixels) = Eigen::Map<const Matrix<std::uint8_t>>(frames.data(), pixels, n).cast<float>();
  chunk.bottomRows(1) = Eigen::Map<const Matrix<float>>(labels.data(), 1, n);
  return chunk;
}

template <typename Networks, typename Task, typename Seconds>
TeacherFigures clone_teacher(const Task& task, process::HoilData& data, const AtariOptions& o, std::uint64_t games_seed,
                             Seconds seconds) {
  using Teacher = process::ClonedPolicy<typename Networks::auxiliary_policy, typename Networks::auxiliary_head>;
  const auto teacher = std::make_shared<Teacher>(Rng::derive(o.data_seed, 6).next(), 1.0f / 255.0f,
                                                 process::SupervisedSettings{.minibatch_size = o.teacher_minibatch});
  auto pi1 = task.expert(Rng::derive(o.data_seed, 8).next(), o.pi1_epsilon);
  const std::uint64_t lives_seed = Rng::derive(o.data_seed, 9).next();
  const Matrix<float> probe = data.demonstrations.leftCols(std::min<Eigen::Index>(2048, data.demonstrations.cols()));
  TeacherFigures figures{};
  std::uint64_t cloned = 0, life = 0;
  while (cloned < o.teacher_steps) {
    const auto wanted = std::min<std::uint64_t>(teacher_chunk_steps, o.teacher_steps - cloned);
    const Matrix<float> chunk = teacher_chunk(task, pi1, lives_seed, life, Eigen::Index(wanted));
    figures.loss = teacher->clone(chunk, o.teacher_epochs);
    cloned += std::uint64_t(chunk.cols());
    std::printf("      LBC's teacher: %llu steps of pi_1 cloned, loss %.3f, agrees with the expert on %.1f%% of %lld "
                "demonstration steps, %.1f s\n",
                static_cast<unsigned long long>(cloned), figures.loss, 100 * teacher->agreement(probe),
                static_cast<long long>(probe.cols()), seconds());
    std::fflush(stdout);
  }
  figures.steps = cloned;
  figures.agreement_with_expert = teacher->agreement(data.demonstrations);
  figures.expert_most_frequent_action = most_frequent_action_share(data.demonstrations, Task::action_count);
  Matrix<float> screen(Eigen::Index(arcade::FrameStack::size), 1), action;
  figures.score = statistics(play(task,
                                 [&](const auto& env) {
                                   std::ranges::copy(env.expert_view(env.state()), screen.data());
                                   teacher->act(screen, action);
                                   return int(action(0, 0));
                                 },
                                 o.eval_episodes, games_seed)
                                 .scores);
  data.auxiliary_policy = [teacher](const Matrix<float>& screens, Matrix<float>& actions) { teacher->act(screens, actions); };
  return figures;
}

// The learner's settings on the arcade games.
inline process::LearnerSettings atari_learner_settings(const AtariOptions& o) {
  process::LearnerSettings settings;
  settings.ppo = atari_ppo_defaults();
  settings.ppo.normalize_rewards = false;  // the learners' rewards are normalised into [0, 1] (appendix)
  settings.ppo.learning_rate = o.learning_rate;
  settings.ppo.threads = o.threads;
  settings.ppo.communicator = o.group->communicator();
  settings.budget = process::QueryBudget::ratio(o.budget);
  apply_learner_switches(o.learner, settings);
  settings.expert_pretraining.epochs = o.pretrain_epochs;
  // The H/O/N figures cost two CNN passes over a rollout's screens: only for each metrics
  // row's rollout (learner_metrics_columns).
  settings.diagnostics_every = 0;
  return settings;
}

// What a checkpoint of this run records of its settings, and a resume must match.
template <typename Algorithm, typename Task>
nlohmann::json atari_run_settings(const Task& task, const AtariOptions& o, const process::LearnerSettings& settings) {
  nlohmann::json run_settings = task.describe();
  run_settings.update({{"algo", Algorithm::name},
                       {"seed", o.seed},
                       {"steps", o.steps},
                       {"data_seed", o.data_seed},
                       {"episodes", o.episodes},
                       {"pi1_epsilon", o.pi1_epsilon},
                       {"eval_every", o.eval_every},
                       {"eval_episodes", o.eval_episodes},
                       {"settings", learner_settings_json(settings)}});
  if constexpr (std::is_same_v<Algorithm, algo::LBC>) {
    run_settings["teacher"] = {{"steps", o.teacher_steps}, {"epochs", o.teacher_epochs}, {"minibatch", o.teacher_minibatch}};
  }
  run_settings["settings"]["ppo"].erase("threads");  // results do not depend on it
  if (const int ranks = settings.ppo.communicator.size(); ranks > 1) run_settings["ranks"] = ranks;  // absent: one process
  return run_settings;
}

template <typename Algorithm, typename Task>
int run_hoil(const Task& task, const AtariOptions& o) {
  using Env = typename Task::Env;
  using Networks = process::AtariNetworks<Env>;
  const process::LearnerSettings settings = atari_learner_settings(o);
  const nlohmann::json run_settings = atari_run_settings<Algorithm>(task, o, settings);
  // A resume with other settings is refused before the data are made and D1 and g1 pretrained.
  if (o.checkpoint.resume) refuse_other_settings(ArchiveReader(o.out / "checkpoint"), run_settings);
  ensure_folder(o.out, "--out");
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  process::HoilData data;
  DataMemory memory{.limit = data_memory_limit(o.data_memory_gb)};
  auto expert = task.expert(Rng::derive(o.data_seed, 1).next());
  const std::vector<double> demo_returns = record_instances(
      task, [&](const arcade::RamBytes& ram) { return expert.act(ram); }, o.episodes, Rng::derive(o.data_seed, 2).next(),
      &data.demonstrations, nullptr, "demonstrations", memory);
  auto pi1 = task.expert(Rng::derive(o.data_seed, 3).next(), o.pi1_epsilon);
  const std::vector<double> initial_returns = record_instances(
      task, [&](const arcade::RamBytes& ram) { return pi1.act(ram); }, o.episodes, Rng::derive(o.data_seed, 4).next(),
      &data.initial_expert, &data.initial_learner, "demonstrations and the initial data", memory);
  const Statistics demo = statistics(demo_returns), initial = statistics(initial_returns);
  const auto demo_steps = static_cast<long long>(data.demonstrations.cols());
  const auto initial_steps = static_cast<long long>(data.initial_expert.cols());
  std::printf("[1/3] data: %zu demonstration lives (%lld steps, %.1f +- %.1f a life), %zu of pi_1 with epsilon %.2f "
              "(%lld steps, %.1f +- %.1f a life), %.1f s\n",
              o.episodes, demo_steps, demo.mean, demo.std, o.episodes, o.pi1_epsilon, initial_steps, initial.mean,
              initial.std, seconds());
  std::fflush(stdout);

  const Evaluations evaluations{.every = o.eval_every, .episodes = o.eval_episodes, .seed = evaluation_seed(o.seed)};
  std::optional<TeacherFigures> teacher;
  if constexpr (std::is_same_v<Algorithm, algo::LBC>) {
    teacher = clone_teacher<Networks>(task, data, o, evaluations.seed, seconds);
    std::printf("      LBC's teacher, pi_1 on the screen: cloned from %llu steps of pi_1 for %zu epochs each, agrees with "
                "the expert on %.1f%% of the demonstrations' steps (its most frequent action: %.1f%%), scores %.1f +- "
                "%.1f, %.1f s\n",
                static_cast<unsigned long long>(teacher->steps), o.teacher_epochs, 100 * teacher->agreement_with_expert,
                100 * teacher->expert_most_frequent_action, teacher->score.mean, teacher->score.std, seconds());
    std::fflush(stdout);
  }

  {
    using Learner = hoil::Learner<Algorithm, Env, Networks>;
    // A look at what D1 learned: its mean probability on the first samples of each set.
    const Matrix<float> demo_probe = data.demonstrations.leftCols(std::min<Eigen::Index>(512, data.demonstrations.cols()));
    const Matrix<float> initial_probe = data.initial_expert.leftCols(std::min<Eigen::Index>(512, data.initial_expert.cols()));
    Learner learner(std::vector<Env>(atari_copies, task.environment()), std::move(data), settings, o.seed, o.steps);
    std::printf("[2/3] %s: pretrained (%s, pi_2 on the RAM), %.1f s\n", std::string(Algorithm::name).c_str(),
                pretrained_on_screens<Algorithm>(o.pretrain_epochs).c_str(), seconds());
    if constexpr (requires(std::vector<float>& p) { learner.expert_side(demo_probe, p, p); }) {
      std::vector<float> d1, g1;
      const auto mean = [](const std::vector<float>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); };
      learner.expert_side(demo_probe, d1, g1);
      const double on_demos = mean(d1);
      learner.expert_side(initial_probe, d1, g1);
      std::printf("      sigmoid(D1): %.3f on demonstrations, %.3f on initial data (training samples)\n", on_demos, mean(d1));
    }
    // Whether D1 knows the expert's action in a state, or only the states (preferred_actions.hpp).
    const auto percents = [](const std::vector<double>& shares) {
      std::string text;
      for (const double share : shares) text += hoil::detail::concat(text.empty() ? "" : " / ", std::round(1000 * share) / 10);
      return text;
    };
    nlohmann::json d1_preferences;
    if constexpr (requires { learner.expert_discriminator_preferences(); }) {
      const process::PreferredActions p = learner.expert_discriminator_preferences();
      std::printf("      D1's preferred action on %zu demonstration steps: the expert's on %.1f%% (its most frequent "
                  "action's share %.1f%%); by action index, D1 prefers %s%%, the expert takes %s%%%s\n",
                  p.instances(), 100 * p.agreement, 100 * p.most_taken(), percents(p.preferred).c_str(), percents(p.taken).c_str(),
                  p.ties > 0 ? hoil::detail::concat("; ", p.ties, " ties, given to the lowest action").c_str() : "");
      d1_preferences = {{"instances", p.instances()},
                        {"ties", p.ties},
                        {"agreement_with_expert", p.agreement},
                        {"expert_most_frequent_action", p.most_taken()},
                        {"preferred_share", p.preferred},
                        {"expert_share", p.taken}};
    }
    std::printf("[3/3] %s on %s's RAM, %llu steps, seed %llu, budget %.3g\n", std::string(Algorithm::name).c_str(),
                task.name().c_str(), static_cast<unsigned long long>(o.steps),
                static_cast<unsigned long long>(o.seed), o.budget);
    std::fflush(stdout);
    rl::PpoIteration last;  // PPO's diagnostics of the iteration before each metrics row
    const TrainingLoop loop{.env_steps = [&] { return learner.env_steps(); },
                            .iterate = [&] { last = learner.iterate().ppo; },
                            .evaluate = [&] { return learner.evaluate(task.whole_games(), evaluations.episodes, evaluations.seed); },
                            .save_best = [&] { learner.save_policy(o.out / "policy"); },
                            .extra = [&] { return learner_metrics_columns(learner, last); },
                            .checkpoints = learner_checkpoints(learner, o.out, o.checkpoint, run_settings),
                            .process_start = start,
                            .ranks = settings.ppo.communicator};
    const TrainingResult r = loop.run(o.steps, evaluations, o.out / "metrics.csv", learner_metrics_header, [&] { return learner.finished(); });
    learner.save_policy(o.out / "policy_final");
    // Whether D2, on pi_2's last rollout, prefers the actions D1 prefers on the same samples. A
    // diagnostic: if it throws a hoil::error, the run's outputs are still written.
    nlohmann::json rollout_preferences;
    if constexpr (requires { learner.last_rollout_preferences(); }) {
      try {
        if (const auto p = learner.last_rollout_preferences()) {
          std::printf("      on %zu steps of pi_2's last rollout, D2 prefers D1's preferred action on %.1f%%, pi_2's own on "
                      "%.1f%% (D1: %.1f%%); by action index, D2 prefers %s%%, D1 %s%%, pi_2 takes %s%%\n",
                      p->d2.instances(), 100 * p->d2_agrees_with_d1, 100 * p->d2.agreement, 100 * p->d1.agreement,
                      percents(p->d2.preferred).c_str(), percents(p->d1.preferred).c_str(), percents(p->d2.taken).c_str());
          rollout_preferences = {{"instances", p->d2.instances()},
                                 {"d2_agreement_with_d1", p->d2_agrees_with_d1},
                                 {"d2_agreement_with_pi2", p->d2.agreement},
                                 {"d1_agreement_with_pi2", p->d1.agreement},
                                 {"d2_preferred_share", p->d2.preferred},
                                 {"d1_preferred_share", p->d1.preferred},
                                 {"pi2_share", p->d2.taken},
                                 {"d2_ties", p->d2.ties},
                                 {"d1_ties", p->d1.ties}};
          if (task.has_expert()) {
            const process::PreferredActions e = expert_on_rollout(task, learner.last_rollout_instances(), p->d2.instances());
            const double d2_agrees = process::preference_agreement(p->d2, e);
            const double most_frequent = std::ranges::max(e.preferred);
            std::printf("      the expert's own action on those steps: D2 prefers it on %.1f%%, pi_2 takes it on %.1f%% (its most "
                        "frequent action's share %.1f%%); by action index, the expert takes %s%%\n",
                        100 * d2_agrees, 100 * e.agreement, 100 * most_frequent, percents(e.preferred).c_str());
            rollout_preferences["expert"] = {{"d2_agreement", d2_agrees},
                                             {"pi2_agreement", e.agreement},
                                             {"most_frequent_action", most_frequent},
                                             {"share", e.preferred}};
          }
        } else {
          std::printf("      no rollout since the resume, so no preferred actions on pi_2's last rollout\n");
        }
      } catch (const hoil::error& e) {
        std::fprintf(stderr, "hoil-atari: the preferred actions on pi_2's last rollout: %s\n", e.what());
        rollout_preferences = {{"error", e.what()}};
      }
    }
    const Statistics expert_score = statistics(play_expert(task, o.eval_episodes, evaluations.seed).scores);
    const Statistics pi1_score =
        statistics(play_pi1(task, o.data_seed, o.pi1_epsilon, o.eval_episodes, evaluations.seed).scores);
    // A game's "return" is its score over whole games, as in the paper's Atari tables.
    nlohmann::json summary = comparison_summary(task.name(), Algorithm::name, o.seed, r, learner.env_steps(),
                                                expert_score.mean, pi1_score.mean, learner.queries());
    summary.update({
        {"data_seed", o.data_seed},
        {"budget", o.budget},
        {"eval_episodes", o.eval_episodes},
        {"total_wall_seconds", whole_run_seconds(r, start)},
        {"expert_return_std", expert_score.std},
        {"pi1_epsilon", o.pi1_epsilon},
        {"demonstrations", {{"episodes", o.episodes}, {"steps", demo_steps}, {"return_per_life", demo.mean}}},
        {"initial_data", {{"episodes", o.episodes}, {"steps", initial_steps}, {"return_per_life", initial.mean}}},
        {"copies", atari_copies},
        {"ranks", settings.ppo.communicator.size()},
        {"seconds_in_collectives", o.group->seconds_in_collectives()},
        {"settings", learner_settings_json(settings)},
        {"environment", environment_settings(arcade::AtariSettings{})},
        {"command_line", o.command_line}});
    summary.update(task.describe());
    if (!d1_preferences.is_null()) summary["d1_preferred_actions"] = d1_preferences;
    if (!rollout_preferences.is_null()) summary["final_rollout_preferred_actions"] = rollout_preferences;
    if (teacher) {
      summary["teacher"] = {{"steps", teacher->steps},
                            {"epochs", o.teacher_epochs},
                            {"minibatch", o.teacher_minibatch},
                            {"loss", teacher->loss},
                            {"agreement_with_expert", teacher->agreement_with_expert},
                            {"expert_most_frequent_action", teacher->expert_most_frequent_action},
                            {"score_mean", teacher->score.mean},
                            {"score_std", teacher->score.std}};
    }
    write_json(o.out / "summary.json", summary);
    std::filesystem::remove(o.out / "checkpoint");  // the run is complete: nothing left to resume
    std::printf("done: %s on %s, final eval score %.1f +- %.1f (expert %.1f, pi_1 %.1f, ratio %s), best %.1f at %llu "
                "steps, %llu queries, %.0f s;\nwrote %s/{policy (best),policy_final,metrics.csv,summary.json}\n",
                std::string(Algorithm::name).c_str(), task.name().c_str(), r.last.mean, r.last.std,
                expert_score.mean, pi1_score.mean, score_ratio(r.last.mean, expert_score.mean).c_str(), r.best.mean,
                static_cast<unsigned long long>(r.best_env_steps), static_cast<unsigned long long>(learner.queries()),
                whole_run_seconds(r, start), o.out.c_str());
    return 0;
  }
}

}  // namespace hoil::examples
