// Central finite differences for the loss tests: an expression holds views of its batches, so
// perturbing one element of a batch and evaluating the same expression again probes dL/dx_i.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "check.hpp"

namespace hoil::test {

// Compares `analytic` with (L(x + h e_i) - L(x - h e_i)) / 2h for every i; `loss()` evaluates
// the expression (which also overwrites its gradient buffers, hence the copy in `analytic`).
template <typename Loss>
void check_finite_differences(const std::string& what, std::vector<double>& x, const std::vector<double>& analytic,
                              Loss loss, double h = 1e-6, double rel = 1e-6, double abs = 1e-9) {
  HOIL_CHECK_MSG(x.size() == analytic.size(), what + ": gradient size");
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double saved = x[i];
    x[i] = saved + h;
    const double plus = loss();
    x[i] = saved - h;
    const double minus = loss();
    x[i] = saved;
    const double numerical = (plus - minus) / (2 * h);
    if (!close(analytic[i], numerical, rel, abs)) {
      fail(__FILE__, __LINE__,
           what + "[" + std::to_string(i) + "]: analytic " + std::to_string(analytic[i]) + ", numerical " +
               std::to_string(numerical));
    }
  }
}

inline bool all_finite(const std::vector<float>& v) {
  for (const float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace hoil::test
