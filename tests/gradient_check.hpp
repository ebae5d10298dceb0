// Central finite differences against a network's analytical gradients, in double precision.
// The scalar probed is L = sum(R .* forward(x)) for a fixed random R, so dL/dOutput = R.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "check.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"

namespace hoil::test {

inline Matrix<double> random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double scale = 1.0) {
  Matrix<double> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = scale * rng.normal();
  return m;
}

struct GradientCheckOptions {
  double step = 1e-6;
  double relative_tolerance = 1e-5;
  double absolute_tolerance = 1e-8;
  std::size_t max_parameters = 0;  // 0: every parameter; else a random sample of that many
  // With max_parameters: that many from each layer's range (from its start to the next one's, the
  // last to the end) instead of from the whole, so that a large layer does not take the sample.
  std::vector<std::size_t> layer_starts = {};
};

namespace detail {
// `count` distinct indices drawn from [begin, end), all of them when the range is smaller.
inline void sample_range(std::size_t begin, std::size_t end, std::size_t count, Rng& rng, std::vector<std::size_t>& out) {
  std::vector<std::size_t> range(end - begin);
  for (std::size_t i = 0; i < range.size(); ++i) range[i] = begin + i;
  const std::size_t take = std::min(count, range.size());
  for (std::size_t i = 0; i < take; ++i) std::swap(range[i], range[i + rng.below(range.size() - i)]);
  out.insert(out.end(), range.begin(), range.begin() + std::ptrdiff_t(take));
}
}  // namespace detail

// Returns the number of mismatches (each one also reported as a failure).
template <typename Net, typename Input>
std::size_t check_parameter_gradients(const std::string& what, Net& net, const Input& input, Rng& rng,
                                      GradientCheckOptions options = {}) {
  const Matrix<double> projection = random_matrix(Net::output_size, input.cols(), rng);
  const auto loss = [&] { return (net.forward(input).array() * projection.array()).sum(); };

  net.zero_gradients();
  net.forward(input);
  net.backward(projection);
  const std::vector<double> analytical(net.gradients().begin(), net.gradients().end());

  std::vector<std::size_t> indices;
  if (options.max_parameters == 0) {
    for (std::size_t i = 0; i < analytical.size(); ++i) indices.push_back(i);
  } else if (options.layer_starts.empty()) {
    detail::sample_range(0, analytical.size(), options.max_parameters, rng, indices);
  } else {
    const std::vector<std::size_t>& starts = options.layer_starts;
    for (std::size_t k = 0; k < starts.size(); ++k) {
      const std::size_t end = k + 1 < starts.size() ? starts[k + 1] : analytical.size();
      HOIL_CHECK_MSG(starts[k] < end && end <= analytical.size(), what + ": layer starts must rise within the parameters");
      if (!(starts[k] < end && end <= analytical.size())) return 1;
      detail::sample_range(starts[k], end, options.max_parameters, rng, indices);
    }
  }

  std::size_t mismatches = 0;
  auto parameters = net.parameters();
  for (const std::size_t i : indices) {
    const double saved = parameters[i];
    parameters[i] = saved + options.step;
    const double plus = loss();
    parameters[i] = saved - options.step;
    const double minus = loss();
    parameters[i] = saved;
    const double numerical = (plus - minus) / (2 * options.step);
    if (!close(analytical[i], numerical, options.relative_tolerance, options.absolute_tolerance)) {
      ++mismatches;
      fail(__FILE__, __LINE__,
           what + ": parameter " + std::to_string(i) + " analytical " + std::to_string(analytical[i]) +
               " vs finite difference " + std::to_string(numerical));
    }
  }
  return mismatches;
}

// The same for dLoss/dInput, through backward_to_input.
template <typename Net>
std::size_t check_input_gradients(const std::string& what, Net& net, const Matrix<double>& input, Rng& rng,
                                  GradientCheckOptions options = {}) {
  const Matrix<double> projection = random_matrix(Net::output_size, input.cols(), rng);
  Matrix<double> probe = input;
  const auto loss = [&] { return (net.forward(probe).array() * projection.array()).sum(); };
  net.forward(probe);
  const Matrix<double> analytical = net.backward_to_input(projection);
  std::size_t mismatches = 0;
  for (Eigen::Index i = 0; i < probe.size(); ++i) {
    const double saved = probe.data()[i];
    probe.data()[i] = saved + options.step;
    const double plus = loss();
    probe.data()[i] = saved - options.step;
    const double minus = loss();
    probe.data()[i] = saved;
    const double numerical = (plus - minus) / (2 * options.step);
    if (!close(analytical.data()[i], numerical, options.relative_tolerance, options.absolute_tolerance)) {
      ++mismatches;
      fail(__FILE__, __LINE__,
           what + ": input " + std::to_string(i) + " analytical " + std::to_string(analytical.data()[i]) +
               " vs finite difference " + std::to_string(numerical));
    }
  }
  return mismatches;
}

}  // namespace hoil::test
