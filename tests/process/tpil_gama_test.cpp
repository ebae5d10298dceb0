// TPIL and GAMA (hoil/algo/tpil.hpp, gama.hpp). Finite differences: the gradient-reversal layer
// (identity forward, -factor times the gradient backward), TPIL's class/domain step (the heads
// descend their losses, the encoder class - factor * domain) and alignment step, GAMA's psi and
// D steps; an action index that TPIL's input layers one-hot code is not standardised. On the
// two-view toy task (two_view_reach.hpp): both learners run to the end with finite rewards and
// within the budget, the same seed gives the same run, TPIL queries and ends clearly above its
// pretrained pi_2, and GAMA (pi_1 through psi) ends clearly above random actions and above its
// untrained self; GAMA refuses data without pi_1 and saves psi.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ratio>
#include <string>
#include <vector>

#include "check.hpp"
#include "gradient_check.hpp"
#include "hoil/algo/gama.hpp"
#include "hoil/algo/tpil.hpp"
#include "hoil/core/archive.hpp"
#include "hoil/nn/dense.hpp"
#include "hoil/nn/gradient_reversal.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/one_hot.hpp"
#include "hoil/nn/sequential.hpp"
#include "process/toy_learner.hpp"
#include "process/two_view_reach.hpp"

namespace {

using namespace hoil;
using Env = test::TwoViewReach;

using test::ToyLearner;
using test::toy_settings;
constexpr std::size_t copies = test::toy_copies;
constexpr std::uint64_t steps_per_iteration = test::toy_iteration_steps;

// Double-precision models for the finite differences (O_E instances of 3 rows, O_L of 4).
struct DoubleNetworks : test::TpilNetworks<double, 3, 4, 5, 4, 3> {
  using gama_map = nn::Mlp<double, nn::Tanh, 4, 5, 3>;
  using gama_discriminator = nn::Mlp<double, nn::Tanh, 3, 4, 1>;
};

// Central differences of `loss()` w.r.t. every parameter of `net`, against `analytic`.
template <typename Net, typename Loss>
void check_against_differences(const std::string& what, Net& net, const std::vector<double>& analytic, Loss loss) {
  auto p = net.parameters();
  HOIL_CHECK_MSG(analytic.size() == p.size(), what + ": gradient size");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double saved = p[i], h = 1e-6;
    p[i] = saved + h;
    const double plus = loss();
    p[i] = saved - h;
    const double minus = loss();
    p[i] = saved;
    const double numerical = (plus - minus) / (2 * h);
    HOIL_CHECK_MSG(test::close(analytic[i], numerical, 1e-5, 1e-8),
                   what + ": parameter " + std::to_string(i) + " analytic " + std::to_string(analytic[i]) +
                       ", finite difference " + std::to_string(numerical));
  }
}

template <typename Net>
std::vector<double> gradients_of(Net& net) {
  return {net.gradients().begin(), net.gradients().end()};
}

template <typename Net>
bool all_zero(Net& net) {
  return std::ranges::all_of(net.gradients(), [](double g) { return g == 0.0; });
}

// Forward is the identity; backward gives -0.2 times the true derivative to the input and
// leaves the later layers' parameter gradients exact.
void gradient_reversal_layer() {
  using Reversal = nn::GradientReversal<double, 4, std::ratio<1, 5>>;
  static_assert(Reversal::parameter_count == 0 && Reversal::factor == 0.2);
  HOIL_CHECK(Reversal::signature() == "GradientReversal(4,x0.2)");
  Rng rng(3);
  nn::Sequential<nn::RealInput, Reversal> alone(1);
  const Matrix<double> x = test::random_matrix(4, 3, rng);
  HOIL_CHECK(alone.forward(x) == x);

  using Net = nn::Sequential<nn::RealInput, Reversal, nn::Dense<double, 4, 2, nn::Tanh>>;
  Net net(2);
  test::check_parameter_gradients("reversal + dense parameters", net, x, rng);
  const Matrix<double> projection = test::random_matrix(2, 3, rng);
  Matrix<double> probe = x;
  net.forward(probe);
  const Matrix<double> reversed = net.backward_to_input(projection);
  for (Eigen::Index i = 0; i < probe.size(); ++i) {
    const double saved = probe.data()[i], h = 1e-6;
    probe.data()[i] = saved + h;
    const double plus = (net.forward(probe).array() * projection.array()).sum();
    probe.data()[i] = saved - h;
    const double minus = (net.forward(probe).array() * projection.array()).sum();
    probe.data()[i] = saved;
    const double numerical = (plus - minus) / (2 * h);
    HOIL_CHECK_MSG(test::close(reversed.data()[i], -0.2 * numerical, 1e-6, 1e-9),
                   "reversed input gradient " + std::to_string(i) + ": " + std::to_string(reversed.data()[i]) +
                       " vs -0.2 * " + std::to_string(numerical));
  }
}

// TPIL's step: the heads' gradients are those of class + domain loss; the encoder's (both input
// layers and the trunk) those of class - 0.2 * domain loss. Alignment: E_L's gradient is the
// alignment loss's, every other network's zero.
void tpil_gradients() {
  Rng rng(11);
  const Matrix<double> expert_reference = test::random_matrix(3, 30, rng), learner_reference = test::random_matrix(4, 30, rng);
  const std::array<MatrixRef<double>, 2> expert_parts{expert_reference.leftCols(10), expert_reference.rightCols(20)};
  process::TpilModel<DoubleNetworks> model(5, 1e-3, expert_parts, learner_reference);
  const Matrix<double> expert = test::random_matrix(3, 6, rng), learner = test::random_matrix(4, 5, rng);
  const auto losses = model.gradients(expert, 2, learner);
  HOIL_CHECK(std::isfinite(losses.class_loss) && std::isfinite(losses.domain_loss));
  const auto heads = [&] {
    const auto l = model.gradients(expert, 2, learner);
    return l.class_loss + l.domain_loss;
  };
  const auto encoder = [&] {
    const auto l = model.gradients(expert, 2, learner);
    return l.class_loss - 0.2 * l.domain_loss;
  };
  const auto class_head = gradients_of(model.class_head()), domain_head = gradients_of(model.domain_head()),
             trunk = gradients_of(model.trunk()), expert_input = gradients_of(model.expert_input()),
             learner_input = gradients_of(model.learner_input());
  check_against_differences("TPIL class head", model.class_head(), class_head, heads);
  check_against_differences("TPIL domain head", model.domain_head(), domain_head, heads);
  check_against_differences("TPIL trunk", model.trunk(), trunk, encoder);
  check_against_differences("TPIL O_E input layer", model.expert_input(), expert_input, encoder);
  check_against_differences("TPIL O_L input layer", model.learner_input(), learner_input, encoder);

  const Matrix<double> paired_expert = test::random_matrix(3, 5, rng);
  HOIL_CHECK(model.alignment_gradients(learner, paired_expert) > 0);
  HOIL_CHECK(all_zero(model.trunk()) && all_zero(model.expert_input()) && all_zero(model.class_head()) &&
             all_zero(model.domain_head()));
  check_against_differences("TPIL alignment, O_L input layer", model.learner_input(), gradients_of(model.learner_input()),
                            [&] { return model.alignment_gradients(learner, paired_expert); });
  HOIL_CHECK_THROWS(invalid_argument, model.gradients(expert, 0, learner), "needs demonstrations");
  HOIL_CHECK_THROWS(invalid_argument, model.alignment_gradients(learner, expert), "paired O_L instances");
}

// Input layers that one-hot code the action (AtariNetworks' TPIL): the index reaches them as it
// is, the view's features standardised by the reference's statistics; the class logits and the
// alignment loss are those of the networks on inputs made so by hand.
struct OneHotNetworks : test::TpilNetworks<double, 3, 4, 5, 4, 3> {
  using tpil_expert_input = nn::Sequential<nn::RealInput, nn::OneHotLastRow<double, 2, 4>, nn::Dense<double, 6, 5, nn::Tanh>>;
  using tpil_learner_input = nn::Sequential<nn::RealInput, nn::OneHotLastRow<double, 3, 4>, nn::Dense<double, 7, 5, nn::Tanh>>;
};

// Rows but the last standardised by `reference`'s statistics; the last (an action index) kept.
Matrix<double> standardised_but_index(const Matrix<double>& reference, const Matrix<double>& instances) {
  Matrix<double> out = instances;
  for (Eigen::Index r = 0; r + 1 < instances.rows(); ++r) {
    const double mean = reference.row(r).mean();
    const double variance = (reference.row(r).array() - mean).square().mean();
    out.row(r) = (instances.row(r).array() - mean) / std::sqrt(variance + 1e-8);
  }
  return out;
}

Matrix<double> with_indices(Matrix<double> m, std::size_t seed) {
  for (Eigen::Index c = 0; c < m.cols(); ++c) m(m.rows() - 1, c) = double((std::size_t(c) * 3 + seed) % 4);
  return m;
}

void tpil_passes_an_action_index() {
  Rng rng(13);
  const Matrix<double> expert_reference = with_indices(test::random_matrix(3, 40, rng), 0);
  const Matrix<double> learner_reference = with_indices(test::random_matrix(4, 40, rng), 1);
  process::TpilModel<OneHotNetworks> model(6, 1e-3, std::array{MatrixRef<double>(expert_reference)}, learner_reference);
  const Matrix<double> learner = with_indices(test::random_matrix(4, 6, rng), 2), expert = with_indices(test::random_matrix(3, 6, rng), 3);
  auto learner_input = model.learner_input();
  auto expert_input = model.expert_input();
  auto trunk = model.trunk();
  auto class_head = model.class_head();
  const Matrix<double> f_l = trunk.forward(learner_input.forward(standardised_but_index(learner_reference, learner)));
  const Matrix<double> expected_logits = class_head.forward(f_l);
  HOIL_CHECK_MSG(model.class_logits(learner).isApprox(expected_logits, 1e-12),
                 "TPIL's class logits: the O_L instances' index was standardised, or their features were not");
  const Matrix<double> f_e = trunk.forward(expert_input.forward(standardised_but_index(expert_reference, expert)));
  const double expected_alignment = 0.5 * (f_l - f_e).squaredNorm() / double(f_l.size());
  HOIL_CHECK_CLOSE(model.alignment_gradients(learner, expert), expected_alignment, 1e-12, 1e-15);
}

// GAMA's steps: psi's gradient is that of the adversarial + supervised terms (D unchanged, its
// gradient zero), D's that of its own loss.
void gama_gradients() {
  Rng rng(12);
  const Matrix<double> learner_reference = test::random_matrix(4, 30, rng), expert_reference = test::random_matrix(3, 30, rng);
  process::GamaModel<DoubleNetworks> model(6, 1e-3, learner_reference, expert_reference);
  const Matrix<double> unpaired = test::random_matrix(4, 5, rng), paired_learner = test::random_matrix(4, 3, rng),
                       paired_expert = test::random_matrix(3, 3, rng);
  const auto losses = model.map_gradients(unpaired, paired_learner, paired_expert);
  HOIL_CHECK(losses.adversarial > 0 && losses.supervised > 0);
  HOIL_CHECK(all_zero(model.discriminator()));
  check_against_differences("GAMA psi", model.map_network(), gradients_of(model.map_network()), [&] {
    const auto l = model.map_gradients(unpaired, paired_learner, paired_expert);
    return l.adversarial + l.supervised;
  });
  model.discriminator_gradients(unpaired, paired_expert);
  check_against_differences("GAMA D", model.discriminator(), gradients_of(model.discriminator()),
                            [&] { return model.discriminator_gradients(unpaired, paired_expert); });
  // psi's output, mapped back to raw O_E coordinates, is what standardisation maps to it.
  Matrix<double> raw;
  model.expert_views(paired_learner, raw);
  const Matrix<double> mapped = model.map(paired_learner);
  for (Eigen::Index i = 0; i < 3; ++i) {
    const double mu = expert_reference.row(i).mean();
    const double sd = std::sqrt((expert_reference.row(i).array() - mu).square().mean() + 1e-8);
    HOIL_CHECK_CLOSE(raw(i, 1), mapped(i, 1) * sd + mu, 1e-9, 1e-12);
  }
}

struct Run {
  std::vector<double> returns;
  std::uint64_t queries = 0;
  double seconds = 0;
};

// Trains to the end, checking every report, then evaluates 30 episodes.
template <typename Algorithm>
Run train(const process::HoilData& data, const process::LearnerSettings& settings, std::uint64_t seed, std::size_t iterations) {
  const auto start = std::chrono::steady_clock::now();
  ToyLearner<Algorithm> learner(std::vector<Env>(copies), data, settings, seed, iterations * steps_per_iteration);
  const std::string name(Algorithm::name);
  std::size_t done = 0;
  while (!learner.finished()) {
    const process::LearnerIteration it = learner.iterate();
    ++done;
    HOIL_CHECK_MSG(std::isfinite(it.ppo.mean_reward) && std::isfinite(it.ppo.policy_loss), name + ": non-finite report");
    HOIL_CHECK_MSG(it.queries <= std::uint64_t(0.2 * double(learner.env_steps())), name + ": more queries than the budget allows");
    HOIL_CHECK_MSG(!it.regions.has_value(), name + ": regions reported without D1 and g1");
  }
  HOIL_CHECK_MSG(done == iterations && learner.env_steps() == iterations * steps_per_iteration, name + ": iteration count");
  Run run{.returns = learner.evaluate(Env{}, 30, 99), .queries = learner.queries(), .seconds = 0};
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const double r : run.returns) HOIL_CHECK_MSG(std::isfinite(r), name + ": non-finite return");
  return run;
}

// Uniformly random actions on the task's evaluation episodes.
double random_actions(std::size_t episodes, std::uint64_t seed) {
  Env env;
  Rng rng(seed);
  double total = 0;
  for (std::size_t e = 0; e < episodes; ++e) {
    env.reset(Rng::derive(99, e).next());
    for (;;) {
      const StepResult r = env.step({float(rng.uniform(-1, 1))});
      total += r.reward;
      if (r.truncated) break;
    }
  }
  return total / double(episodes);
}

// TPIL queries, and its class head's reward takes pi_2 clearly above where behaviour cloning on
// pi_1's data left it (the paper finds TPIL unstable; on this task it ends between about -40 and
// -5 over seeds, from about -60).
void tpil_runs() {
  const auto toy = test::two_view_reach_data(5);
  ToyLearner<algo::TPIL> pretrained(std::vector<Env>(copies), toy.data, toy_settings(), 1, 1);
  const double before = test::mean(pretrained.evaluate(Env{}, 30, 99));
  const Run run = train<algo::TPIL>(toy.data, toy_settings(), 1, 40);
  const double after = test::mean(run.returns);
  std::printf("TPIL %.2f (%llu queries, %.1f s); pretrained %.2f, expert %.2f, pi_1 %.2f\n", after,
              static_cast<unsigned long long>(run.queries), run.seconds, before, toy.expert_return, toy.pi1_return);
  HOIL_CHECK_MSG(run.queries > 0, "TPIL made no queries");
  HOIL_CHECK_MSG(after > before + 10.0, "TPIL " + std::to_string(after) + " is not clearly above its pretrained pi_2 " + std::to_string(before));
  // More than one buffer of pairs, so the encoder aligned them at least once.
  HOIL_CHECK_MSG(run.queries >= toy_settings().query_buffer, "TPIL never filled its query buffer");
}

void gama_beats_random() {
  const auto toy = test::two_view_reach_data(5);
  process::LearnerSettings s = toy_settings();
  s.policy_pretraining.epochs = 0;  // psi learns in iterate() alone
  ToyLearner<algo::GAMA> untrained(std::vector<Env>(copies), toy.data, s, 2, steps_per_iteration);
  const double before = test::mean(untrained.evaluate(Env{}, 30, 99));
  const Run run = train<algo::GAMA>(toy.data, s, 2, 20);
  const double random = random_actions(30, 4), after = test::mean(run.returns);
  std::printf("GAMA %.2f (%llu queries, %.1f s); untrained %.2f, random actions %.2f\n", after,
              static_cast<unsigned long long>(run.queries), run.seconds, before, random);
  HOIL_CHECK_MSG(run.queries > 0, "GAMA made no queries");
  HOIL_CHECK_MSG(after > random + 5.0, "GAMA " + std::to_string(after) + " is not clearly above random actions " + std::to_string(random));
  HOIL_CHECK_MSG(after > before + 2.0, "GAMA " + std::to_string(after) + " is not clearly above its untrained self " + std::to_string(before));
}

template <typename Algorithm>
void same_seed_same_result() {
  const auto toy = test::two_view_reach_data(6);
  const auto run = [&](std::uint64_t seed) {
    ToyLearner<Algorithm> learner(std::vector<Env>(copies), toy.data, toy_settings(), seed, 4 * steps_per_iteration);
    while (!learner.finished()) learner.iterate();
    return std::pair(learner.evaluate(Env{}, 5, 3), learner.queries());
  };
  const auto a = run(4), b = run(4), c = run(5);
  HOIL_CHECK_MSG(a == b, std::string(Algorithm::name) + ": two runs with one seed differ");
  HOIL_CHECK_MSG(a != c, std::string(Algorithm::name) + ": runs with different seeds agree");
}

void gama_needs_pi_1_and_saves_psi() {
  auto toy = test::two_view_reach_data(7, 2);
  process::HoilData without = toy.data;
  without.auxiliary_policy = nullptr;
  HOIL_CHECK_THROWS(invalid_argument,
                    (ToyLearner<algo::GAMA>(std::vector<Env>(1), without, toy_settings(), 1, 1000)),
                    "HoilData::auxiliary_policy is empty; GAMA acts as pi_1(psi(o_L))");
  HOIL_CHECK_THROWS(invalid_argument, (ToyLearner<algo::GAMA>(std::vector<Env>{}, toy.data, toy_settings(), 1, 1000)),
                    "at least one environment copy");
  process::HoilData wrong = toy.data;
  wrong.initial_learner.conservativeResize(4, Eigen::NoChange);
  HOIL_CHECK_THROWS(invalid_argument, (ToyLearner<algo::TPIL>(std::vector<Env>(1), wrong, toy_settings(), 1, 1000)),
                    "initial data (O_L) have 4 rows");

  ToyLearner<algo::GAMA> learner(std::vector<Env>(1), toy.data, toy_settings(), 1, 1000);
  const auto path = std::filesystem::temp_directory_path() / "hoil_tpil_gama_test_psi.hoil";
  learner.save_policy(path);
  const ArchiveReader reader(path);
  HOIL_CHECK(reader.text("gama/map/signature") == test::ToyNetworks::gama_map::signature());
  const auto saved = reader.values<float>("gama/map/parameters", test::ToyNetworks::gama_map::parameter_count);
  HOIL_CHECK(std::ranges::equal(saved, learner.model().map_network().parameters()));
  std::filesystem::remove(path);
}

}  // namespace

int main() {
  return test::run("process_tpil_gama", [] {
    gradient_reversal_layer();
    tpil_gradients();
    tpil_passes_an_action_index();
    gama_gradients();
    gama_needs_pi_1_and_saves_psi();
    same_seed_same_result<algo::TPIL>();
    same_seed_same_result<algo::GAMA>();
    tpil_runs();
    gama_beats_random();
  });
}
