// hoil-collect: rolls out a saved policy (from hoil-expert) on a MuJoCo task and writes the
// episodes as a demonstration dataset in HDF5 (Minari's layout), with the expert's view, the
// learner's view and the full observation of every step:
//
//   hoil-collect --task Hopper --policy experts/Hopper/policy --episodes 20 --seed 7 --out demos/Hopper.h5
//
// Actions are the policy's deterministic ones unless --stochastic is given.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include <hoil/data.hpp>
#include <hoil/env/mujoco.hpp>

#include "cli_values.hpp"
#include "memory_limit.hpp"
#include "output_folder.hpp"
#include "pipeline.hpp"
#include "ppo_defaults.hpp"

namespace {

struct Options {
  std::string task;
  std::filesystem::path policy;
  std::size_t episodes = 20;
  std::uint64_t seed = 1;
  bool stochastic = false;
  std::filesystem::path out;
};

template <typename Task>
int collect(const Options& o, const std::string& command_line) {
  using Env = hoil::mujoco::Environment<Task>;
  // Everything that can refuse the run before anything is made for --out: its name, the memory
  // the episodes would take (they are kept in memory, and the file is built in memory as well;
  // every episode at the time limit), the policy file.
  hoil::data::require_file_name(o.out);
  constexpr double floats_per_step = double(Env::expert_space::flat_size() + Env::learner_space::flat_size() +
                                            Task::observation_size + Task::action_size + 2);  // + reward, flags
  hoil::examples::require_memory(2 * double(o.episodes) * double(Task::time_limit + 1) * floats_per_step * sizeof(float),
                                 hoil::detail::concat("--episodes ", o.episodes, ": episodes of up to ", Task::time_limit,
                                                      " steps, kept in memory"));
  const auto agent = hoil::examples::load_expert<Task>(o.policy);
  hoil::examples::refuse_existing_output(o.out);  // makes its folder
  hoil::data::require_writable(o.out);
  hoil::Rng action_rng = hoil::Rng::derive(o.seed, 1);
  std::vector<double> returns;
  const hoil::data::Dataset dataset = hoil::examples::record_episodes<Task>(
      [&](const Env& env) { return agent->act(env.full_view(env.state()), !o.stochastic, action_rng); }, o.episodes,
      o.seed, "PPO expert from " + o.policy.string() + (o.stochastic ? " (sampled)" : " (deterministic)"), command_line,
      returns);
  hoil::data::write_dataset(o.out, dataset);
  const double mean = std::accumulate(returns.begin(), returns.end(), 0.0) / double(returns.size());
  std::printf("wrote %s: %zu episodes of %s, mean return %.1f\n", o.out.c_str(), o.episodes,
              std::string(Task::name).c_str(), mean);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Roll out a saved policy and write a demonstration dataset (HDF5, Minari layout)."};
  app.add_option("--task", o.task, "Hopper, Walker2d, Swimmer, Reacher or Humanoid")->required();
  app.add_option("--policy", o.policy, "a policy file written by hoil-expert")->required();
  app.add_option("--episodes", o.episodes, "episodes to record")->check(hoil::examples::positive);
  app.add_option("--seed", o.seed, "random seed (episode resets, sampled actions)");
  app.add_flag("--stochastic", o.stochastic, "sample actions instead of taking the policy's mean");
  app.add_option("--out", o.out, "output file (.h5)")->required();
  hoil::examples::check_values(app);
  CLI11_PARSE(app, argc, argv);
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  try {
    return hoil::mujoco::with_task(o.task, [&](auto task) { return collect<typename decltype(task)::type>(o, command_line); });
  } catch (const std::exception& e) {  // hoil::error, and the file system's or the allocator's refusals
    std::fprintf(stderr, "hoil-collect: %s\n", e.what());
    return 2;
  }
}
