// hoil-atari: the paper's pixel -> RAM setting (section 5.1) on hoil's built-in arcade games.
//
//   hoil-atari --list-games
//   hoil-atari --game dodge --algo expert --out runs/dodge-expert
//   hoil-atari --game dodge --algo ppo --steps 1000000 --seed 1 --out runs/dodge-ppo
//
// --algo expert plays --eval-episodes whole games with the game's scripted expert and with a
// random player: DIR/scores.csv (player, episode, seed, score, steps) and DIR/summary.json.
// --algo ppo trains PPO on the RAM with the game's reward (the paper's PPO-RAM), evaluating the
// deterministic policy on whole games every --eval-every steps with progress on stdout:
// DIR/metrics.csv (env_steps, wall_seconds, eval_return_mean, eval_return_std,
// train_return_mean; training returns are per life), DIR/policy (best evaluated), DIR/policy_final
// and DIR/summary.json, which also holds the scripted expert's score on the same games.
// --algo iwre, gail, iw, gail-rand, iw-rand, tpil, bc or lbc runs the HOIL process (hoil_run.hpp):
// demonstrations of the scripted expert on the screen, pi_1's initial data on both views, D1 and
// g1 (or TPIL's encoder, or LBC's teacher) on the screens (Nature CNN), pi_2 on the RAM;
// DIR/metrics.csv (env_steps, wall_seconds, eval_return_mean, eval_return_std, queries),
// DIR/policy, DIR/policy_final, DIR/summary.json. GAMA is not offered, as in the paper.
// Under an MPI launcher (`mpirun -np N hoil-atari ...`, examples/process_group.hpp) PPO and the
// adversarial algorithms train one model on N processes, --steps counting all of them; rank 0
// writes the run's files, rank k its own into DIR/rank-k.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <hoil/algorithms.hpp>
#include <hoil/env/arcade.hpp>

#include "../pipeline.hpp"
#include "../checkpoint_cli.hpp"
#include "atari_ppo.hpp"
#include "hoil_run.hpp"
#include "options.hpp"
#include "play.hpp"

namespace {

using namespace hoil;
using namespace hoil::examples;

template <typename Game>
int run_expert(const AtariOptions& o) {
  std::filesystem::create_directories(o.out);
  const auto start = std::chrono::steady_clock::now();
  const Played expert = play_expert<Game>(o.eval_episodes, o.seed);
  const double expert_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Rng rng(Rng::derive(o.seed, 8'000).next());
  const Played random = play<Game>([&](const auto&) { return int(rng.below(Game::action_count)); },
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
  const nlohmann::json summary = {{"game", Game::name},
                                  {"seed", o.seed},
                                  {"episodes", o.eval_episodes},
                                  {"expert_score_mean", e.mean},
                                  {"expert_score_std", e.std},
                                  {"expert_epsilon", Game::Expert::default_epsilon},
                                  {"random_score_mean", r.mean},
                                  {"random_score_std", r.std},
                                  {"expert_steps_per_second", double(expert_steps) / expert_seconds},
                                  {"environment", environment_settings(whole_games<Game>().settings())},
                                  {"command_line", o.command_line}};
  std::ofstream(o.out / "summary.json") << summary.dump(2) << '\n';
  std::printf("%s: expert %.1f +- %.1f, random %.1f +- %.1f over %zu games; wrote %s/{scores.csv,summary.json}\n",
              std::string(Game::name).c_str(), e.mean, e.std, r.mean, r.std, o.eval_episodes, o.out.c_str());
  return 0;
}

template <typename Game>
int run_ppo(const AtariOptions& o) {
  using Agent = RamPpo<Game>;
  using View = LearnerView<ArcadeEnvironment<Game>>;
  rl::PpoSettings settings = atari_ppo_defaults();
  settings.threads = o.threads;
  settings.communicator = o.group->communicator();
  Agent agent(std::vector<View>(atari_copies), settings, o.seed, o.steps);
  std::printf("ppo on %s's RAM (%zu bytes, %zu actions), %llu steps, seed %llu, %zu copies\n",
              std::string(Game::name).c_str(), arcade::ram_size, Game::action_count,
              static_cast<unsigned long long>(o.steps), static_cast<unsigned long long>(o.seed), atari_copies);
  const Evaluations evaluations{.every = o.eval_every, .episodes = o.eval_episodes, .seed = 1'000'000 + o.seed};
  nlohmann::json run_settings = {{"game", Game::name},
                                 {"algo", "ppo"},
                                 {"steps", o.steps},
                                 {"seed", o.seed},
                                 {"eval_every", o.eval_every},
                                 {"eval_episodes", o.eval_episodes},
                                 {"ppo", ppo_settings_json(settings)}};
  run_settings["ppo"].erase("threads");  // results do not depend on it
  if (settings.communicator.size() > 1) run_settings["ranks"] = settings.communicator.size();  // absent: one process
  const TrainingResult r = train_ppo(
      agent, o.steps, evaluations,
      [&] { return agent.evaluate(View(whole_games<Game>()), evaluations.episodes, evaluations.seed); }, o.out,
      o.checkpoint, run_settings);
  const Statistics expert = statistics(play_expert<Game>(o.eval_episodes, evaluations.seed).scores);
  const Statistics pi1 = statistics(play_pi1<Game>(o.data_seed, o.pi1_epsilon, o.eval_episodes, evaluations.seed).scores);
  nlohmann::json summary = comparison_summary(Game::name, "ppo", o.seed, r, agent.env_steps(), expert.mean, pi1.mean, 0);
  summary.update({
      {"eval_episodes", o.eval_episodes},
      {"expert_return_std", expert.std},
      {"data_seed", o.data_seed},
      {"pi1_epsilon", o.pi1_epsilon},
      {"copies", atari_copies},
      {"threads", o.threads},
      {"ranks", settings.communicator.size()},
      {"seconds_in_collectives", o.group->seconds_in_collectives()},
      {"environment", environment_settings(arcade::AtariSettings{})},
      {"ppo", ppo_settings_json(settings)},
      {"command_line", o.command_line}});
  std::ofstream(o.out / "summary.json") << summary.dump(2) << '\n';
  std::printf("done: ppo on %s, final eval score %.1f +- %.1f (expert %.1f, ratio %.2f), best %.1f at %llu steps, "
              "%.0f steps/s;\nwrote %s/{policy (best),policy_final,metrics.csv,summary.json}\n",
              std::string(Game::name).c_str(), r.last.mean, r.last.std, expert.mean, r.last.mean / expert.mean,
              r.best.mean, static_cast<unsigned long long>(r.best_env_steps),
              double(agent.env_steps()) / r.wall_seconds, o.out.c_str());
  return 0;
}

int run(int argc, char** argv, const ProcessGroup& group) {
  AtariOptions o;
  o.group = &group;
  bool list_games = false;
  CLI::App app{"The pixel -> RAM setting on hoil's built-in arcade games: scripted experts, PPO on RAM and the HOIL process."};
  app.add_flag("--list-games", list_games, "print the built-in games' names and exit");
  app.add_option("--game", o.game, "a built-in game (--list-games)");
  app.add_option("--algo", o.algo, "expert (the scripted expert and a random player), ppo (PPO on RAM), iwre, gail, iw, gail-rand, iw-rand, "
                 "tpil, bc or lbc");
  app.add_option("--seed", o.seed, "random seed");
  app.add_option("--steps", o.steps, "the learner's environment steps")->check(CLI::PositiveNumber);
  app.add_option("--budget", o.budget, "query budget as a ratio of pi_2's samples, in (0, 1]");
  app.add_option("--data-seed", o.data_seed, "seed of the demonstrations and the initial data");
  app.add_option("--episodes", o.episodes, "demonstration and initial-data episodes (lives)")->check(CLI::PositiveNumber);
  app.add_option("--pi1-epsilon", o.pi1_epsilon, "pi_1: how often the scripted expert acts at random, in [0, 1]");
  app.add_option("--pretrain-epochs", o.pretrain_epochs, "epochs of D1 and g1 (TPIL: its encoder) on the screens")->check(CLI::PositiveNumber);
  app.add_option("--teacher-steps", o.teacher_steps, "lbc: steps of pi_1's play on the screen that LBC's teacher is cloned from")
      ->check(CLI::PositiveNumber);
  app.add_option("--teacher-epochs", o.teacher_epochs, "lbc: epochs of the teacher's cloning over each chunk of 4096 steps")
      ->check(CLI::PositiveNumber);
  app.add_option("--teacher-minibatch", o.teacher_minibatch, "lbc: minibatch of the teacher's cloning")
      ->check(CLI::PositiveNumber);
  app.add_option("--data-memory", o.data_memory_gb,
                 "GB the demonstrations and initial data may take (default: the memory available now)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--eval-every", o.eval_every, "environment steps between evaluations")->check(CLI::PositiveNumber);
  app.add_option("--eval-episodes", o.eval_episodes, "whole games per evaluation")->check(CLI::PositiveNumber);
  app.add_option("--threads", o.threads, "threads stepping the 8 copies (results do not depend on it)")
      ->check(CLI::PositiveNumber);
  app.add_option("--out", o.out, "output folder");
  std::filesystem::path resume;
  add_checkpoint_options(app, o.checkpoint, resume);
  CLI11_PARSE(app, argc, argv);
  if (list_games) {
    for (const auto name : arcade::game_names) std::printf("%s\n", std::string(name).c_str());
    return 0;
  }
  for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(argv[i]);
  try {
    if (o.game.empty() || o.algo.empty()) throw invalid_argument("--game, --algo and --out are required (or --list-games)");
    resolve_output_folder(o.out, resume, o.checkpoint);
    if (o.checkpoint.resume && o.algo == "expert") throw invalid_argument("--resume: --algo expert trains nothing");
    o.out = group.own_folder(o.out);
    (void)process::QueryBudget::ratio(o.budget);
    if (!(o.pi1_epsilon >= 0 && o.pi1_epsilon <= 1)) {
      throw invalid_argument(hoil::detail::concat("--pi1-epsilon ", o.pi1_epsilon, " is outside [0, 1]"));
    }
    return arcade::with_game(o.game, [&](auto game) {
      using Game = typename decltype(game)::type;
      if (o.algo == "expert") return run_expert<Game>(o);
      if (o.algo == "ppo") return run_ppo<Game>(o);
      with_algorithm(o.algo, [](auto) {});  // an unknown name gets the list of algorithms
      if (std::ranges::find(AtariAlgorithms::names, std::string_view(o.algo)) == AtariAlgorithms::names.end()) {
        throw invalid_argument(hoil::detail::concat("--algo ", o.algo, " is not available on the arcade games; "
                                                    "hoil-atari runs expert, ppo, iwre, gail, iw, gail-rand, iw-rand, tpil, bc and lbc "
                                                    "(GAMA is omitted on Atari, as in the paper)"));
      }
      return AtariAlgorithms::dispatch(o.algo, [&](auto algorithm) { return run_hoil<Game, typename decltype(algorithm)::type>(o); });
    });
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "hoil-atari: %s\n", e.what());
    return 130;
  } catch (const hoil::error& e) {
    std::fprintf(stderr, "hoil-atari: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) { return hoil::examples::run_in_process_group("hoil-atari", argc, argv, run); }
