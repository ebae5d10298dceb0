// hoil-density-ratio-demo: trains a discriminator the way IWRE trains D1, and checks it against
// the answer known in closed form.
//
// Positives ("demonstrations") and negatives ("initial data") are 11-dimensional Gaussians with
// the same covariance sigma^2 I and means mu_+ and mu_-. With the GAIL/IWRE discriminator loss
// (eq. 5 in DESIGN.md's sign convention) the optimal logit is the log density ratio
//   z*(x) = log rho_+(x) / rho_-(x) = (mu_+ - mu_-) . (x - (mu_+ + mu_-) / 2) / sigma^2,
// so exp(z) is the importance weight alpha that IWRE gives the initial data, and the best
// possible accuracy is Phi(d / 2) with d = |mu_+ - mu_-| / sigma. The demo reports how close the
// trained network comes to both, writes its learning curve, and saves and reloads the network.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <span>
#include <vector>

#include <hoil/core/random.hpp>
#include <hoil/loss/objectives.hpp>
#include <hoil/nn/adam.hpp>
#include <hoil/nn/mlp.hpp>
#include <hoil/nn/serialize.hpp>

#include "cli_values.hpp"
#include "output_folder.hpp"

namespace {

constexpr std::size_t features = 11;  // Hopper's observation size
using Discriminator = hoil::nn::Mlp<float, hoil::nn::Tanh, features, 64, 64, 1>;

struct Settings {
  std::uint64_t steps = 3000;
  std::uint64_t seed = 1;
  std::size_t batch = 256;
  double learning_rate = 3e-4 * 10;
  double separation = 1.5;  // d = |mu_+ - mu_-| / sigma
  std::filesystem::path out = "out/density_ratio_demo";
};

struct Problem {
  Eigen::VectorXf mean_positive, mean_negative;
  float sigma = 1.0f;

  template <typename Columns>
  void sample(hoil::Rng& rng, const Eigen::VectorXf& mean, Columns&& batch) const {
    for (Eigen::Index b = 0; b < batch.cols(); ++b) {
      for (Eigen::Index i = 0; i < batch.rows(); ++i) batch(i, b) = mean(i) + sigma * float(rng.normal());
    }
  }
  [[nodiscard]] float optimal_logit(const Eigen::VectorXf& x) const {
    return (mean_positive - mean_negative).dot(x - (mean_positive + mean_negative) / 2) / (sigma * sigma);
  }
};

Problem make_problem(const Settings& s) {
  hoil::Rng rng = hoil::Rng::derive(s.seed, 0);
  Problem p;
  p.mean_positive.resize(features);
  Eigen::VectorXf direction(features);
  for (std::size_t i = 0; i < features; ++i) {
    p.mean_positive(Eigen::Index(i)) = float(rng.uniform(-1, 1));
    direction(Eigen::Index(i)) = float(rng.normal());
  }
  p.mean_negative = p.mean_positive + direction.normalized() * float(s.separation) * p.sigma;
  return p;
}

struct Evaluation {
  double accuracy = 0;
  double mean_abs_logit_error = 0;
};

Evaluation evaluate(Discriminator& d, const Problem& p, hoil::Rng& rng, std::size_t n) {
  hoil::Matrix<float> pos(features, Eigen::Index(n)), neg(features, Eigen::Index(n));
  p.sample(rng, p.mean_positive, pos);
  p.sample(rng, p.mean_negative, neg);
  Evaluation e;
  for (const auto* batch : {&pos, &neg}) {
    const bool positive = batch == &pos;
    const hoil::Matrix<float>& z = d.forward(*batch);
    for (Eigen::Index b = 0; b < z.cols(); ++b) {
      e.accuracy += ((z(0, b) > 0) == positive) ? 1.0 : 0.0;
      e.mean_abs_logit_error += std::abs(z(0, b) - p.optimal_logit(batch->col(b)));
    }
  }
  e.accuracy /= double(2 * n);
  e.mean_abs_logit_error /= double(2 * n);
  return e;
}

int run(const Settings& s) {
  hoil::examples::refuse_occupied_folder(s.out);
  hoil::examples::ensure_folder(s.out, "--out");
  const Problem problem = make_problem(s);
  Discriminator d(s.seed);
  hoil::nn::Adam<float, hoil::nn::LinearDecay> adam(Discriminator::parameter_count, {.learning_rate = s.learning_rate},
                                                    {.total_steps = s.steps, .final_fraction = 0.1});
  hoil::Rng rng = hoil::Rng::derive(s.seed, 1);
  hoil::Rng eval_rng = hoil::Rng::derive(s.seed, 2);
  const auto n = Eigen::Index(s.batch);
  // Positives in columns [0, n), negatives in [n, 2n): one forward and one backward pass of D
  // serve both halves of the objective.
  hoil::Matrix<float> batch(features, 2 * n);
  std::vector<float> gradient(2 * s.batch);
  std::span<float> g_pos(gradient.data(), s.batch), g_neg(gradient.data() + s.batch, s.batch);

  std::ofstream csv(s.out / "metrics.csv");
  csv << "step,wall_seconds,loss,eval_accuracy,eval_mean_abs_logit_error\n";
  const double bayes = 0.5 * std::erfc(-(s.separation / 2) / std::sqrt(2.0));
  std::printf("density-ratio demo: %zu features, separation %.2f, Bayes accuracy %.4f, seed %llu\n", features,
              s.separation, bayes, static_cast<unsigned long long>(s.seed));
  const auto start = std::chrono::steady_clock::now();
  const Evaluation untrained = evaluate(d, problem, eval_rng, 4096);
  csv << 0 << ',' << 0.0 << ",," << untrained.accuracy << ',' << untrained.mean_abs_logit_error << '\n';
  std::printf("untrained:     accuracy %.4f  |z - log ratio| %.3f\n", untrained.accuracy,
              untrained.mean_abs_logit_error);
  const std::uint64_t report_every = std::max<std::uint64_t>(1, s.steps / 10);
  for (std::uint64_t step = 1; step <= s.steps; ++step) {
    problem.sample(rng, problem.mean_positive, batch.leftCols(n));
    problem.sample(rng, problem.mean_negative, batch.rightCols(n));
    d.zero_gradients();
    const hoil::Matrix<float>& z = d.forward(batch);
    const std::span<const float> z_pos(z.data(), s.batch), z_neg(z.data() + s.batch, s.batch);
    const float loss = hoil::loss::gail_discriminator_objective(hoil::loss::logits<0>(z_pos, g_pos),
                                                                hoil::loss::logits<1>(z_neg, g_neg))
                           .evaluate();
    d.backward(Eigen::Map<const hoil::Matrix<float>>(gradient.data(), 1, 2 * n));
    adam.step(d.parameters(), d.gradients());
    if (step % report_every == 0 || step == s.steps) {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const Evaluation e = evaluate(d, problem, eval_rng, 4096);
      csv << step << ',' << seconds << ',' << loss << ',' << e.accuracy << ',' << e.mean_abs_logit_error << '\n';
      std::printf("step %6llu/%llu  %6.2fs  loss %.4f  accuracy %.4f (Bayes %.4f)  |z - log ratio| %.3f\n",
                  static_cast<unsigned long long>(step), static_cast<unsigned long long>(s.steps), seconds, loss,
                  e.accuracy, bayes, e.mean_abs_logit_error);
      std::fflush(stdout);
    }
  }
  csv.close();

  const auto model = s.out / "discriminator.hoil";
  hoil::nn::save(model, d, adam);
  Discriminator reloaded(s.seed + 1);
  hoil::nn::Adam<float, hoil::nn::LinearDecay> reloaded_adam(Discriminator::parameter_count,
                                                              {.learning_rate = s.learning_rate},
                                                              {.total_steps = s.steps, .final_fraction = 0.1});
  hoil::nn::load(model, reloaded, reloaded_adam);
  const bool same = (reloaded.forward(batch) - d.forward(batch)).cwiseAbs().maxCoeff() == 0.0f;
  const Evaluation final_eval = evaluate(d, problem, eval_rng, 20000);
  std::printf("final: accuracy %.4f of Bayes %.4f; mean |z - log ratio| %.3f; saved %s (reload %s)\n",
              final_eval.accuracy, bayes, final_eval.mean_abs_logit_error, model.c_str(),
              same ? "identical" : "DIFFERS");
  std::printf("wrote %s\n", (s.out / "metrics.csv").c_str());
  // A trained discriminator that is not within 2 points of the best possible accuracy has failed.
  return same && final_eval.accuracy > bayes - 0.02 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  CLI::App app{"Train a discriminator as IWRE trains D1, and compare exp(logit) with the true density ratio."};
  app.add_option("--steps", s.steps, "Adam steps")->check(hoil::examples::positive);
  app.add_option("--seed", s.seed, "random seed");
  app.add_option("--batch", s.batch, "samples per class per step")->check(hoil::examples::positive);
  app.add_option("--learning-rate", s.learning_rate, "Adam's initial learning rate (decays linearly to 10%)")
      ->check(hoil::examples::positive);
  app.add_option("--separation", s.separation, "distance of the class means in standard deviations")
      ->check(hoil::examples::positive);
  app.add_option("--out", s.out, "output folder (metrics.csv, discriminator.hoil)");
  hoil::examples::check_values(app);
  CLI11_PARSE(app, argc, argv);
  try {
    return run(s);
  } catch (const std::exception& e) {  // hoil::error, and the file system's or the allocator's refusals
    std::fprintf(stderr, "hoil-density-ratio-demo: %s\n", e.what());
    return 2;
  }
}
