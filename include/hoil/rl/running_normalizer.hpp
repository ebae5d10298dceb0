// RunningNormalizer: per-feature running mean and variance of observations (Chan et al.'s
// parallel update of Welford's algorithm, so a batch, or another process's statistics, merges in
// one step), used to standardise a policy's inputs: clip((x - mean) / sqrt(var + eps), +-clip).
// This is what PPO implementations call observation normalisation (SB3's VecNormalize).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/parallel/communicator.hpp"

namespace hoil::rl {

template <typename T>
class RunningNormalizer {
public:
  struct Settings {
    double clip = 10.0;      // SB3's default clip_obs
    double epsilon = 1e-8;   // keeps constant features finite
  };

  explicit RunningNormalizer(std::size_t features, Settings settings = {})
      : settings_(settings), mean_(features, 0.0), m2_(features, 0.0), batch_means_(features), batch_squares_(features),
        batch_deviations_(features) {
    if (!(settings.clip > 0) || !(settings.epsilon > 0 && std::isfinite(settings.epsilon))) {
      throw invalid_argument(hoil::detail::concat("hoil::rl::RunningNormalizer: need clip > 0 and a finite epsilon > 0; got clip ",
                                                  settings.clip, ", epsilon ", settings.epsilon));
    }
  }

  [[nodiscard]] std::size_t features() const noexcept { return mean_.size(); }
  [[nodiscard]] double count() const noexcept { return count_; }
  [[nodiscard]] double mean(std::size_t i) const { return mean_.at(i); }
  [[nodiscard]] double variance(std::size_t i) const { return count_ > 0 ? m2_.at(i) / count_ : 1.0; }

  // Adds the columns of `batch` (features x B) to the statistics.
  void update(const MatrixRef<T>& batch) { update(std::span<const MatrixRef<T>>(&batch, 1)); }

  // Adds the columns of every part, in order, as one batch: the statistics of the parts'
  // concatenation, without building it. Two sweeps over the columns, which are contiguous (a row
  // of a batch of frame stacks is 28,224 floats apart): each feature's sum and sum of squared
  // deviations add its samples in column order.
  void update(std::span<const MatrixRef<T>> parts) {
    Eigen::Index columns = 0;
    for (const auto& part : parts) {
      require_size("RunningNormalizer::update feature count", static_cast<std::size_t>(part.rows()), features());
      columns += part.cols();
    }
    if (columns == 0) return;
    const auto n = static_cast<double>(columns);
    auto means = Eigen::Map<Eigen::ArrayXd>(batch_means_.data(), Eigen::Index(features()));
    auto squares = Eigen::Map<Eigen::ArrayXd>(batch_squares_.data(), Eigen::Index(features()));
    means.setZero();
    for (const auto& part : parts) {
      for (Eigen::Index j = 0; j < part.cols(); ++j) means += part.col(j).template cast<double>().array();
    }
    means /= n;
    squares.setZero();
    auto deviations = Eigen::Map<Eigen::ArrayXd>(batch_deviations_.data(), Eigen::Index(features()));
    for (const auto& part : parts) {
      for (Eigen::Index j = 0; j < part.cols(); ++j) {
        // Each square is stored, rounded, before it is added: in one expression GCC fused them into
        // a multiply-add, which rounds once and changed the statistics' last bits.
        deviations = (part.col(j).template cast<double>().array() - means).square();
        squares += deviations;
      }
    }
    for (std::size_t i = 0; i < features(); ++i) merge(i, n, means(Eigen::Index(i)), squares(Eigen::Index(i)));
    count_ += n;
  }

  // Adds every rank's `local` statistics, rank after rank, so that each rank ends with the same
  // statistics of all ranks' samples. Collective.
  void merge_from_ranks(const parallel::Communicator& communicator, const RunningNormalizer& local) {
    require_size("RunningNormalizer::merge_from_ranks feature count", local.features(), features());
    const std::size_t n = features(), stride = 1 + 2 * n;
    std::vector<double> mine(stride);
    mine[0] = local.count_;
    std::ranges::copy(local.mean_, mine.begin() + 1);
    std::ranges::copy(local.m2_, mine.begin() + 1 + std::ptrdiff_t(n));
    const std::vector<double> all = communicator.gather(std::span<const double>(mine));
    for (std::size_t r = 0; r < std::size_t(communicator.size()); ++r) {
      const double* at = all.data() + r * stride;  // count, means, sums of squared deviations
      if (at[0] == 0) continue;
      for (std::size_t i = 0; i < n; ++i) merge(i, at[0], at[1 + i], at[1 + n + i]);
      count_ += at[0];
    }
  }

  // out = clip((batch - mean) / sqrt(var + eps)), column by column (contiguous in memory: a batch
  // of frame stacks has 28,224 rows).
  void normalize(const MatrixRef<T>& batch, Matrix<T>& out) const {
    require_size("RunningNormalizer::normalize feature count", static_cast<std::size_t>(batch.rows()), features());
    out.resize(batch.rows(), batch.cols());
    const T clip = T(settings_.clip);
    Eigen::Array<T, Eigen::Dynamic, 1> shift(batch.rows()), scale(batch.rows());
    for (std::size_t i = 0; i < features(); ++i) {
      shift(Eigen::Index(i)) = T(mean_[i]);
      scale(Eigen::Index(i)) = T(1.0 / std::sqrt(variance(i) + settings_.epsilon));
    }
    for (Eigen::Index j = 0; j < batch.cols(); ++j) {
      out.col(j) = ((batch.col(j).array() - shift) * scale).max(-clip).min(clip).matrix();
    }
  }

  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    writer.add_scalar<double>(p + "count", count_);
    writer.add<double>(p + "mean", mean_);
    writer.add<double>(p + "m2", m2_);
  }

  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    const double count = reader.finite_values<double>(p + "count", 1).front();
    auto mean = reader.finite_values<double>(p + "mean", features());
    auto m2 = reader.finite_values<double>(p + "m2", features());
    if (count < 0) reader.fail_field(p + "count", hoil::detail::concat("is ", count, "; expected >= 0"));
    for (std::size_t i = 0; i < m2.size(); ++i) {
      // m2 is a sum of squared deviations: never negative, and zero when nothing was counted.
      if (m2[i] < 0 || (count == 0 && m2[i] != 0)) {
        reader.fail_field(p + "m2", hoil::detail::concat("[", i, "] is ", m2[i], " with count ", count,
                                                         "; expected >= 0, and 0 when the count is 0"));
      }
    }
    count_ = count;
    mean_ = std::move(mean);
    m2_ = std::move(m2);
  }

private:
  void merge(std::size_t i, double n, double batch_mean, double batch_m2) {
    const double total = count_ + n;
    const double delta = batch_mean - mean_[i];
    mean_[i] += delta * n / total;
    m2_[i] += batch_m2 + delta * delta * count_ * n / total;
  }

  Settings settings_;
  std::vector<double> mean_;
  std::vector<double> m2_;
  double count_ = 0.0;
  // update()'s per-feature batch means, sums of squared deviations and one column's squared
  // deviations, kept to allocate once.
  std::vector<double> batch_means_;
  std::vector<double> batch_squares_;
  std::vector<double> batch_deviations_;
};

}  // namespace hoil::rl
