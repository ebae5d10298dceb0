// hoil-atari: the paper's pixel -> RAM setting (section 5.1) on hoil's built-in arcade games, and
// (built with ALE) on Atari 2600 ROMs.
//
//   hoil-atari --list-games
//   hoil-atari --game dodge --algo expert --out runs/dodge-expert
//   hoil-atari --game dodge --algo ppo --steps 1000000 --seed 1 --out runs/dodge-ppo
//   hoil-atari --rom qbert.bin --algo ppo --steps 10000000 --out runs/qbert-expert
//   hoil-atari --rom qbert.bin --expert runs/qbert-expert/policy --algo iwre --out runs/qbert-iwre
//
// --algo play --policy FILE plays --eval-episodes whole games with a trained RAM policy (a ppo or
// HOIL run's DIR/policy or DIR/policy_final), the games that a run with the same --seed is
// evaluated on: DIR/scores.csv (episode, seed, score, steps, lives_lost), DIR/trace.csv (the first
// game, a row a step: step, action, reward, lives, and the 128 RAM bytes after the step) and
// DIR/summary.json; with --frames N also the screens after the first game's first N steps,
// DIR/frames/00001.pgm on.
// --algo expert plays --eval-episodes whole games with the game's scripted expert and with a
// random player: DIR/scores.csv (player, episode, seed, score, steps) and DIR/summary.json.
// --algo ppo trains PPO on the RAM with the game's reward (the paper's PPO-RAM), evaluating the
// deterministic policy on whole games every --eval-every steps with progress on stdout:
// DIR/metrics.csv (env_steps, wall_seconds, eval_return_mean, eval_return_std,
// train_return_mean, approx_kl, clip_fraction; training returns are per life), DIR/policy (best evaluated), DIR/policy_final
// and DIR/summary.json, which also holds the scripted expert's score on the same games.
// --algo iwre, gail, iw, gail-rand, iw-rand, tpil, bc or lbc runs the HOIL process (hoil_run.hpp):
// demonstrations of the scripted expert on the screen, pi_1's initial data on both views, D1 and
// g1 (or TPIL's encoder, or LBC's teacher) on the screens (Nature CNN), pi_2 on the RAM;
// DIR/metrics.csv (env_steps, wall_seconds, eval_return_mean, eval_return_std, queries, the
// H/O/N figures, approx_kl, clip_fraction),
// DIR/policy, DIR/policy_final, DIR/summary.json. GAMA is not offered, as in the paper.
// With --rom (rom_task.hpp) the game is the ROM through ALE with its 18 actions, and the expert is
// the RAM policy of a --algo ppo run on that ROM, given as --expert; --algo ppo needs none.
// Under an MPI launcher (`mpirun -np N hoil-atari ...`, examples/process_group.hpp) PPO and the
// adversarial algorithms train one model on N processes, --steps counting all of them; rank 0
// writes the run's files, rank k its own into DIR/rank-k.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <hoil/algorithms.hpp>
#include <hoil/core/keep_freed_memory.hpp>
#include <hoil/env/arcade.hpp>

#include "../pipeline.hpp"
#include "../checkpoint_cli.hpp"
#include "../cli_values.hpp"
#include "../learner_switch_options.hpp"
#include "../output_folder.hpp"
#include "atari_ppo.hpp"
#include "hoil_run.hpp"
#include "options.hpp"
#include "play.hpp"
#include "tasks.hpp"
#ifdef HOIL_ATARI_WITH_ALE
#include "rom_task.hpp"
#endif

namespace {

using namespace hoil;
using namespace hoil::examples;

template <typename Task>
int run_expert(const Task& task, const AtariOptions& o) {
  ensure_folder(o.out, "--out");
  const auto start = std::chrono::steady_clock::now();
  const Played expert = play_expert(task, o.eval_episodes, o.seed);
  const double expert_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Rng rng(Rng::derive(o.seed, 8'000).next());
  const Played random = play(task, [&](const auto&) { return int(rng.below(Task::action_count)); },
                             o.eval_episodes, o.seed);
  std::ofstream csv(o.out / "scores.csv");
  csv << "player,episode,seed,score,steps\n";
  for (const auto& [name, played] : {std::pair{"expert", &expert}, std::pair{"random", &random}}) {
    for (std::size_t e = 0; e < played->scores.size(); ++e) {
      csv << name << ',' << e << ',' << Rng::derive(o.seed, e).next() << ',' << played->scores[e] << ','
          << played->steps[e] << '\n';
    }
  }
  const Statistics e = statistics(expert.scores), r = statistics(random.scores);
  std::size_t expert_steps = 0;
  for (const std::size_t s : expert.steps) expert_steps += s;
  nlohmann::json summary = task.describe();
  summary.update({{"seed", o.seed},
                  {"episodes", o.eval_episodes},
                  {"expert_score_mean", e.mean},
                  {"expert_score_std", e.std},
                  {"expert_epsilon", task.expert_epsilon()},
                  {"random_score_mean", r.mean},
                  {"random_score_std", r.std},
                  {"expert_steps_per_second", double(expert_steps) / expert_seconds},
                  {"environment", environment_settings(task.whole_games().settings())},
                  {"command_line", o.command_line}});
  write_json(o.out / "summary.json", summary);
  std::printf("%s: expert %.1f +- %.1f, random %.1f +- %.1f over %zu games; wrote %s/{scores.csv,summary.json}\n",
              task.name().c_str(), e.mean, e.std, r.mean, r.std, o.eval_episodes, o.out.c_str());
  return 0;
}

template <typename Task>
int run_play(const Task& task, const AtariOptions& o) {
  const auto policy = load_ram_policy(task, o.policy);
  ensure_folder(o.out, "--out");
  const std::uint64_t seed = evaluation_seed(o.seed);
  std::ofstream trace(o.out / "trace.csv");
  trace << "step,action,reward,lives";
  for (std::size_t b = 0; b < arcade::ram_size; ++b) trace << ",ram_" << b;
  trace << '\n';
  if (o.frames > 0) std::filesystem::create_directories(o.out / "frames");
  std::vector<int> lives_lost(o.eval_episodes, 0);
  int lives_before = 0;
  arcade::Screen screen;
  std::size_t first_game_steps = 0;
  Rng unused(0);  // the policy acts by its most probable action, as in the evaluations
  const auto act = [&](const auto& env) {
    lives_before = env.console().lives();
    return int(policy->act(env.learner_view(env.state()), true, unused));
  };
  const auto watch = [&](std::size_t game, const auto& env, int action, const StepResult& r) {
    const int lives = env.console().lives();
    lives_lost[game] += std::max(0, lives_before - lives);
    if (game != 0) return;
    trace << ++first_game_steps << ',' << action << ',' << r.reward << ',' << lives;
    for (const std::uint8_t byte : env.state().ram) trace << ',' << int(byte);
    trace << '\n';
    if (first_game_steps > o.frames) return;
    env.console().screen(screen);
    char name[16];
    std::snprintf(name, sizeof name, "%05zu.pgm", first_game_steps);
    write_pgm(o.out / "frames" / name, screen);
  };
  const Played played = play(task, act, o.eval_episodes, seed, watch);
  std::ofstream csv(o.out / "scores.csv");
  csv << "episode,seed,score,steps,lives_lost\n";
  for (std::size_t e = 0; e < played.scores.size(); ++e) {
    csv << e << ',' << Rng::derive(seed, e).next() << ',' << played.scores[e] << ',' << played.steps[e] << ','
        << lives_lost[e] << '\n';
    std::printf("game %zu/%zu: score %.1f, %zu steps, %d lives lost\n", e + 1, played.scores.size(), played.scores[e],
                played.steps[e], lives_lost[e]);
  }
  const Statistics score = statistics(played.scores);
  nlohmann::json summary = task.describe();
  summary.update({{"algo", "play"},
                  {"policy", std::filesystem::absolute(o.policy).string()},
                  {"frames", std::min(o.frames, played.steps.front())},  // --eval-episodes is at least 1
                  {"seed", o.seed},
                  {"evaluation_seed", seed},
                  {"episodes", o.eval_episodes},
                  {"score_mean", score.mean},
                  {"score_std", score.std},
                  {"environment", environment_settings(task.whole_games().settings())},
                  {"command_line", o.command_line}});
  if (task.has_expert()) summary["expert_score_mean"] = statistics(play_expert(task, o.eval_episodes, seed).scores).mean;
  write_json(o.out / "summary.json", summary);
  std::printf("%s: the policy %s scores %.1f +- %.1f over %zu games; wrote %s/{scores.csv,trace.csv,summary.json%s}\n",
              task.name().c_str(), o.policy.c_str(), score.mean, score.std, o.eval_episodes, o.out.c_str(),
              o.frames > 0 ? ",frames/" : "");
  return 0;
}

template <typename Task>
int run_ppo(const Task& task, const AtariOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  using Agent = RamPpo<Task>;
  using View = LearnerView<typename Task::Env>;
  rl::PpoSettings settings = atari_ppo_defaults();
  settings.learning_rate = o.learning_rate;
  settings.threads = o.threads;
  settings.communicator = o.group->communicator();
  Agent agent(std::vector<View>(atari_copies, View(task.environment())), settings, o.seed, o.steps);
  std::printf("ppo on %s's RAM (%zu bytes, %zu actions), %llu steps, seed %llu, %zu copies\n",
              task.name().c_str(), arcade::ram_size, Task::action_count,
              static_cast<unsigned long long>(o.steps), static_cast<unsigned long long>(o.seed), atari_copies);
  const Evaluations evaluations{.every = o.eval_every, .episodes = o.eval_episodes, .seed = evaluation_seed(o.seed)};
  nlohmann::json run_settings = task.describe();
  run_settings.update({{"algo", "ppo"},
                       {"steps", o.steps},
                       {"seed", o.seed},
                       {"eval_every", o.eval_every},
                       {"eval_episodes", o.eval_episodes},
                       {"ppo", ppo_settings_json(settings)}});
  run_settings["ppo"].erase("threads");  // results do not depend on it
  if (settings.communicator.size() > 1) run_settings["ranks"] = settings.communicator.size();  // absent: one process
  const TrainingResult r = train_ppo(
      agent, o.steps, evaluations,
      [&] { return agent.evaluate(View(task.whole_games()), evaluations.episodes, evaluations.seed); }, o.out,
      o.checkpoint, run_settings, start);
  // On a ROM trained without --expert (this run trains one) there is no expert to compare with:
  // its scores are null.
  constexpr double none = std::numeric_limits<double>::quiet_NaN();
  Statistics expert{none, none}, pi1{none, none};
  if (task.has_expert()) {
    expert = statistics(play_expert(task, o.eval_episodes, evaluations.seed).scores);
    pi1 = statistics(play_pi1(task, o.data_seed, o.pi1_epsilon, o.eval_episodes, evaluations.seed).scores);
  }
  nlohmann::json summary = comparison_summary(task.name(), "ppo", o.seed, r, agent.env_steps(), expert.mean, pi1.mean, 0);
  summary.update(task.describe());
  summary.update({
      {"eval_episodes", o.eval_episodes},
      {"expert_return_std", expert.std},
      {"data_seed", o.data_seed},
      {"pi1_epsilon", o.pi1_epsilon},
      {"copies", atari_copies},
      {"threads", o.threads},
      {"ranks", settings.communicator.size()},
      {"seconds_in_collectives", o.group->seconds_in_collectives()},
      {"total_wall_seconds", whole_run_seconds(r, start)},
      {"environment", environment_settings(arcade::AtariSettings{})},
      {"ppo", ppo_settings_json(settings)},
      {"command_line", o.command_line}});
  write_json(o.out / "summary.json", summary);
  char against[64] = " (no expert given)";
  if (task.has_expert()) {
    std::snprintf(against, sizeof against, " (expert %.1f, ratio %s)", expert.mean, score_ratio(r.last.mean, expert.mean).c_str());
  }
  std::printf("done: ppo on %s, final eval score %.1f +- %.1f%s, best %.1f at %llu steps, "
              "%.0f steps/s;\nwrote %s/{policy (best),policy_final,metrics.csv,summary.json}\n",
              task.name().c_str(), r.last.mean, r.last.std, against,
              r.best.mean, static_cast<unsigned long long>(r.best_env_steps),
              double(agent.env_steps()) / r.wall_seconds, o.out.c_str());
  return 0;
}

// --rom: the ROM as a task (rom_task.hpp), or, built without ALE, an error saying so.
template <typename RunTask>
int run_on_rom(const AtariOptions& o, const RunTask& run_task) {
#ifdef HOIL_ATARI_WITH_ALE
  if (o.expert_policy.empty() && o.algo != "ppo" && o.algo != "play") {
    throw invalid_argument(hoil::detail::concat("--algo ", o.algo, " on a ROM needs --expert: the policy file (DIR/policy) of "
                                                "`hoil-atari --rom ", o.rom.string(), " --algo ppo --out DIR`"));
  }
  ::ale::Logger::setMode(::ale::Logger::Warning);
  return run_task(RomTask(o.rom, o.expert_policy));
#else
  (void)run_task;
  throw invalid_argument(hoil::detail::concat("--rom ", o.rom.string(), ": this hoil-atari was built without the Arcade "
                                              "Learning Environment; configure hoil where find_package(ale CONFIG) finds "
                                              "ALE's C++ library (e.g. -DCMAKE_PREFIX_PATH=<ALE prefix>) to play ROMs"));
#endif
}

int run(int argc, char** argv, const ProcessGroup& group) {
  AtariOptions o;
  o.group = &group;
  bool list_games = false;
  CLI::App app{"The pixel -> RAM setting on hoil's built-in arcade games (and, built with ALE, on Atari ROMs): experts, "
               "PPO on RAM and the HOIL process."};
  app.add_flag("--list-games", list_games, "print the built-in games' names and exit");
  bool list_algos = false;
  app.add_flag("--list-algos", list_algos, "print the algorithms that train (ppo and the HOIL learners) and exit");
  app.add_option("--game", o.game, "a built-in game (--list-games)");
  app.add_option("--rom", o.rom, "instead of --game: an Atari 2600 ROM, played through ALE with its 18 actions (needs a "
                 "hoil-atari built with ALE)");
  app.add_option("--expert", o.expert_policy, "with --rom: the expert, the policy file of a --algo ppo run on the same ROM "
                 "(DIR/policy); every algorithm but ppo needs it");
  app.add_option("--algo", o.algo, "expert (the expert and a random player), ppo (PPO on RAM), iwre, gail, iw, gail-rand, iw-rand, "
                 "tpil, bc or lbc; or play (a trained RAM policy, --policy, on the games its run was evaluated on)");
  app.add_option("--policy", o.policy, "with --algo play: a RAM policy file, a run's DIR/policy or DIR/policy_final");
  app.add_option("--frames", o.frames, "with --algo play: also write the screens after the first game's first N steps "
                 "(DIR/frames/00001.pgm on)");
  app.add_option("--seed", o.seed, "random seed");
  app.add_option("--steps", o.steps, "the learner's environment steps")->check(hoil::examples::positive);
  app.add_option("--budget", o.budget, "query budget as a ratio of pi_2's samples, in (0, 1]");
  app.add_option("--data-seed", o.data_seed, "seed of the demonstrations and the initial data");
  app.add_option("--episodes", o.episodes, "demonstration and initial-data episodes (lives)")->check(hoil::examples::positive);
  app.add_option("--pi1-epsilon", o.pi1_epsilon, "pi_1: how often the expert acts at random, in [0, 1]");
  add_learning_rate(app, o.learning_rate, "the RAM policy (pi_2 where PPO trains it, and --algo ppo)");
  app.add_option("--pretrain-epochs", o.pretrain_epochs, "epochs of D1 and g1 (TPIL: its encoder) on the screens")->check(hoil::examples::positive);
  app.add_option("--teacher-steps", o.teacher_steps, "lbc: steps of pi_1's play on the screen that LBC's teacher is cloned from")
      ->check(hoil::examples::positive);
  app.add_option("--teacher-epochs", o.teacher_epochs, "lbc: epochs of the teacher's cloning over each chunk of 4096 steps")
      ->check(hoil::examples::positive);
  app.add_option("--teacher-minibatch", o.teacher_minibatch, "lbc: minibatch of the teacher's cloning")
      ->check(hoil::examples::positive);
  app.add_option("--data-memory", o.data_memory_gb,
                 "GB the demonstrations and initial data may take (default: the memory available now)")
      ->check(hoil::examples::non_negative);
  app.add_option("--eval-every", o.eval_every, "environment steps between evaluations")->check(hoil::examples::positive);
  app.add_option("--eval-episodes", o.eval_episodes, "whole games per evaluation")->check(hoil::examples::positive);
  app.add_option("--threads", o.threads, "threads stepping the 8 copies; with two or more, D1 and g1 also learn and infer at once (results do not depend on it)")
      ->check(hoil::examples::thread_count);
  add_learner_switches(app, o.learner);
  app.add_option("--out", o.out, "output folder");
  std::filesystem::path resume;
  add_checkpoint_options(app, o.checkpoint, resume);
  hoil::examples::check_values(app);
  CLI11_PARSE(app, argc, argv);
  if (list_games || list_algos) {  // for tools such as hoil_sweep.py, which check names before running anything
    if (list_games) {
      for (const auto name : arcade::game_names) std::printf("%s\n", std::string(name).c_str());
    }
    if (list_algos) {
      std::printf("ppo\n");
      for (const auto name : AtariAlgorithms::names) std::printf("%s\n", std::string(name).c_str());
    }
    return 0;
  }
  for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(argv[i]);
  try {
    if ((o.game.empty() && o.rom.empty()) || o.algo.empty()) {
      throw invalid_argument("--game (or --rom), --algo and --out are required (or --list-games)");
    }
    if (!o.game.empty() && !o.rom.empty()) throw invalid_argument("--game and --rom: give one of them");
    if (o.rom.empty() && !o.expert_policy.empty()) {
      throw invalid_argument("--expert is for ROMs (--rom); a built-in game's expert is its scripted player");
    }
    resolve_output_folder(o.out, resume, o.checkpoint);
    if (o.checkpoint.resume && (o.algo == "expert" || o.algo == "play")) {
      throw invalid_argument(hoil::detail::concat("--resume: --algo ", o.algo, " trains nothing"));
    }
    if ((o.algo == "play") != !o.policy.empty()) {
      throw invalid_argument(o.policy.empty() ? "--algo play needs --policy, the policy file to play"
                                              : "--policy is for --algo play");
    }
    if (o.frames > 0 && o.algo != "play") throw invalid_argument("--frames is for --algo play");
    o.out = group.own_folder(o.out);
    (void)process::QueryBudget::ratio(o.budget);
    check_learner_switches(o.learner);
    if (!(o.pi1_epsilon >= 0 && o.pi1_epsilon <= 1)) {
      throw invalid_argument(hoil::detail::concat("--pi1-epsilon ", o.pi1_epsilon, " is outside [0, 1]"));
    }
    if (o.algo != "expert" && o.algo != "ppo" && o.algo != "play" &&
        std::ranges::find(AtariAlgorithms::names, std::string_view(o.algo)) == AtariAlgorithms::names.end()) {
      // One of hoil's algorithms that the arcade games do not run (GAMA), or no algorithm at all.
      const bool elsewhere = std::ranges::find(algorithm_names, std::string_view(o.algo)) != algorithm_names.end();
      throw invalid_argument(hoil::detail::concat(elsewhere ? "--algo " + o.algo + " is not available on the arcade games"
                                                            : "unknown algorithm '" + o.algo + "'",
                                                  "; hoil-atari runs expert, ppo, iwre, gail, iw, gail-rand, iw-rand, tpil, "
                                                  "bc and lbc, and plays a policy with play (GAMA is omitted on Atari, as in "
                                                  "the paper)"));
    }
    const auto run_task = [&](const auto& task) {
      if (o.algo == "expert") return run_expert(task, o);
      if (o.algo == "play") return run_play(task, o);
      if (o.algo == "ppo") return run_ppo(task, o);
      return AtariAlgorithms::dispatch(o.algo, [&](auto algorithm) { return run_hoil<typename decltype(algorithm)::type>(task, o); });
    };
    if (!o.rom.empty()) return run_on_rom(o, run_task);
    return arcade::with_game(o.game, [&](auto game) { return run_task(BuiltinTask<typename decltype(game)::type>{}); });
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "hoil-atari: %s\n", e.what());
    return 130;
  } catch (const std::exception& e) {  // hoil::error, and the file system's or the allocator's refusals
    std::fprintf(stderr, "hoil-atari: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Batches of screens change size between training and inference; keep their memory for reuse.
  hoil::keep_freed_memory();
  return hoil::examples::run_in_process_group("hoil-atari", argc, argv, run);
}
