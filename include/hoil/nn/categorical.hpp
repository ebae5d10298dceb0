// Categorical<T, A>: the policy head for A discrete actions over logits (A x B) from a network.
// log pi(k) = z_k - logsumexp(z), entropy = -sum_k p_k log p_k; computed from shifted logits
// (z - max z), so large logits neither overflow nor lose the log-probabilities.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"

namespace hoil::nn {

template <typename T, std::size_t A>
class Categorical {
public:
  static_assert(A > 1, "hoil::nn::Categorical: at least two actions");
  using scalar_type = T;
  using action_type = std::int32_t;
  static constexpr std::size_t action_size = A;

  static std::string signature() { return hoil::detail::concat("Categorical(", A, ")"); }

  // out (A x B) = log softmax(logits)
  static void log_softmax(const MatrixRef<T>& logits, Matrix<T>& out) {
    check_logits(logits, "log_softmax");
    out = logits.rowwise() - logits.colwise().maxCoeff();
    out.rowwise() -= out.array().exp().colwise().sum().log().matrix();
  }

  static void sample(const MatrixRef<T>& logits, Rng& rng, std::vector<action_type>& actions) {
    Matrix<T> log_p;
    log_softmax(logits, log_p);
    actions.resize(static_cast<std::size_t>(logits.cols()));
    for (Eigen::Index b = 0; b < logits.cols(); ++b) {
      const double u = rng.uniform();
      double cumulative = 0.0;
      action_type chosen = static_cast<action_type>(A - 1);
      for (std::size_t k = 0; k < A; ++k) {
        cumulative += std::exp(static_cast<double>(log_p(Eigen::Index(k), b)));
        if (u < cumulative) {
          chosen = static_cast<action_type>(k);
          break;
        }
      }
      actions[static_cast<std::size_t>(b)] = chosen;
    }
  }

  // The most probable action of each column.
  static void mode(const MatrixRef<T>& logits, std::vector<action_type>& actions) {
    check_logits(logits, "mode");
    actions.resize(static_cast<std::size_t>(logits.cols()));
    for (Eigen::Index b = 0; b < logits.cols(); ++b) {
      Eigen::Index best = 0;
      logits.col(b).maxCoeff(&best);
      actions[static_cast<std::size_t>(b)] = static_cast<action_type>(best);
    }
  }

  // out (1 x B) = log pi(actions)
  static void log_prob(const MatrixRef<T>& logits, std::span<const action_type> actions, Matrix<T>& out) {
    check_actions(logits, actions, "log_prob");
    Matrix<T> log_p;
    log_softmax(logits, log_p);
    out.resize(1, logits.cols());
    for (Eigen::Index b = 0; b < logits.cols(); ++b) out(0, b) = log_p(actions[std::size_t(b)], b);
  }

  // out (1 x B) = entropy of each column's distribution
  static void entropy(const MatrixRef<T>& logits, Matrix<T>& out) {
    Matrix<T> log_p;
    log_softmax(logits, log_p);
    out = -(log_p.array().exp() * log_p.array()).colwise().sum().matrix();
  }

  // Backward of L = sum_b dlogp_b * log pi(a_b): writes dL/dlogits = dlogp * (onehot(a) - p).
  static void backward_log_prob(const MatrixRef<T>& logits, std::span<const action_type> actions,
                                const MatrixRef<T>& dlogp, Matrix<T>& dlogits) {
    check_actions(logits, actions, "backward_log_prob");
    check_row(logits, dlogp, "backward_log_prob", "dlogp");
    log_softmax(logits, dlogits);
    dlogits = -dlogits.array().exp();
    for (Eigen::Index b = 0; b < logits.cols(); ++b) dlogits(actions[std::size_t(b)], b) += T(1);
    dlogits.array().rowwise() *= dlogp.array().row(0);
  }

  // Backward of L = sum_b dentropy_b * H_b: adds dL/dlogits = -dentropy * p * (log p + H).
  static void backward_entropy(const MatrixRef<T>& logits, const MatrixRef<T>& dentropy, Matrix<T>& dlogits) {
    check_row(logits, dentropy, "backward_entropy", "dentropy");
    if (dlogits.rows() != logits.rows() || dlogits.cols() != logits.cols()) dlogits.setZero(logits.rows(), logits.cols());
    Matrix<T> log_p;
    log_softmax(logits, log_p);
    const auto p = log_p.array().exp().eval();
    const auto h = (-(p * log_p.array()).colwise().sum()).eval();
    dlogits.array() -= (p * (log_p.array().rowwise() + h)).rowwise() * dentropy.array().row(0);
  }

private:
  static void check_logits(const MatrixRef<T>& logits, const char* where) {
    if (static_cast<std::size_t>(logits.rows()) != A) {
      throw invalid_argument(hoil::detail::concat("Categorical::", where, ": logits have ", logits.rows(),
                                                  " rows, expected ", A));
    }
  }
  static void check_actions(const MatrixRef<T>& logits, std::span<const action_type> actions, const char* where) {
    check_logits(logits, where);
    require_size(actions.size(), static_cast<std::size_t>(logits.cols()), "Categorical::", where,
                 ": number of actions");
    for (std::size_t b = 0; b < actions.size(); ++b) {
      if (actions[b] < 0 || static_cast<std::size_t>(actions[b]) >= A) {
        throw invalid_argument(hoil::detail::concat("Categorical::", where, ": action ", actions[b],
                                                    " at position ", b, " is not in [0, ", A, ")"));
      }
    }
  }
  static void check_row(const MatrixRef<T>& logits, const MatrixRef<T>& row, const char* where, const char* what) {
    check_logits(logits, where);
    if (row.rows() != 1 || row.cols() != logits.cols()) {
      throw invalid_argument(hoil::detail::concat("Categorical::", where, ": ", what, " is ", row.rows(), " x ",
                                                  row.cols(), ", expected 1 x ", logits.cols()));
    }
  }
};

}  // namespace hoil::nn
