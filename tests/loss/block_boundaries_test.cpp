// Evaluation runs over blocks of hl::block_size samples; a batch that is not a multiple of the
// block (1, block - 1, block + 1, a large odd n) must still give every sample its own gradient and
// count it once in every sum. Checked against the scalar closed forms in long double, for the
// GAIL and IWRE D2/g2 objectives, with segments of different lengths and the largest D1 logit in
// the last block (the running maximum of the weight normalisation must rescale earlier blocks).
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "check.hpp"
#include "hoil/core/random.hpp"
#include "hoil/loss.hpp"

namespace hl = hoil::loss;

namespace {

using ld = long double;
ld softplus(ld z) { return z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z)); }
ld sigmoid(ld z) { return 1 / (1 + std::exp(-z)); }

std::vector<float> batch(hoil::Rng& rng, std::size_t n, double scale) {
  std::vector<float> v(n);
  for (auto& x : v) x = static_cast<float>(scale * rng.normal());
  return v;
}

void check_all(const std::string& what, const std::vector<float>& got, const std::vector<ld>& want, double rel, double abs) {
  HOIL_CHECK_MSG(got.size() == want.size(), what + ": size");
  for (std::size_t i = 0; i < got.size(); ++i) {
    HOIL_CHECK_MSG(hoil::test::close(static_cast<double>(got[i]), static_cast<double>(want[i]), rel, abs),
                   what + "[" + std::to_string(i) + "] = " + std::to_string(got[i]) + ", expected " +
                       std::to_string(static_cast<double>(want[i])));
  }
}

void gail(std::size_t np, std::size_t nn, hoil::Rng& rng) {
  const auto zp = batch(rng, np, 3.0), zn = batch(rng, nn, 3.0);
  std::vector<float> gp(np, 7.f), gn(nn, 7.f);  // stale values that must all be overwritten
  const float value = hl::gail_discriminator_objective(hl::logits<0>(zp, gp), hl::logits<1>(zn, gn)).evaluate();
  ld vp = 0, vn = 0;
  std::vector<ld> ep(np), en(nn);
  for (std::size_t i = 0; i < np; ++i) {
    vp += softplus(-zp[i]);
    ep[i] = (sigmoid(zp[i]) - 1) / static_cast<ld>(np);
  }
  for (std::size_t i = 0; i < nn; ++i) {
    vn += softplus(zn[i]);
    en[i] = sigmoid(zn[i]) / static_cast<ld>(nn);
  }
  const std::string n = " (n = " + std::to_string(np) + " + " + std::to_string(nn) + ")";
  HOIL_CHECK_MSG(hoil::test::close(value, static_cast<double>(vp / np + vn / nn), 1e-5, 0), "GAIL value" + n);
  // sigmoid(z) - 1 cancels for large z: float keeps it to about 1e-7 absolute, times 1/n.
  check_all("GAIL d/dz positives" + n, gp, ep, 1e-4, 1e-7 / static_cast<double>(np));
  check_all("GAIL d/dz negatives" + n, gn, en, 1e-4, 1e-7 / static_cast<double>(nn));
}

void iwre(std::size_t np, std::size_t nn, hoil::Rng& rng) {
  auto z1 = batch(rng, np, 1.0);
  z1.back() = 2.5f;  // the largest clipped alpha sits in the last block
  const auto zp = batch(rng, np, 2.0), zn = batch(rng, nn, 2.0), sp = batch(rng, np, 1.5), sn = batch(rng, nn, 1.5);
  std::vector<float> dzp(np, 7.f), dzn(nn, 7.f), dsp(np, 7.f), dsn(nn, 7.f);
  const float value = hl::iwre_d2_g2_objective(hl::logits<0>(zp, dzp), hl::logits<1>(zn, dzn), hl::logits<2>(sp, dsp),
                                               hl::logits<3>(sn, dsn), z1)
                          .evaluate();
  // Eqs. 9 + 17 directly: w = min(e^z1, 20) / mean, m = np + nn, G = sum g, Q = sum l g.
  std::vector<ld> w(np), lp(np), ln(nn);
  ld wsum = 0;
  for (std::size_t i = 0; i < np; ++i) wsum += w[i] = std::min<ld>(std::exp(static_cast<ld>(z1[i])), 20);
  ld G = 0, Q = 0, mp = 0, mn = 0;
  for (std::size_t i = 0; i < np; ++i) {
    w[i] *= static_cast<ld>(np) / wsum;
    lp[i] = w[i] * softplus(-zp[i]);
    G += sigmoid(sp[i]);
    Q += lp[i] * sigmoid(sp[i]);
    mp += lp[i];
  }
  for (std::size_t i = 0; i < nn; ++i) {
    ln[i] = softplus(zn[i]);
    G += sigmoid(sn[i]);
    Q += ln[i] * sigmoid(sn[i]);
    mn += ln[i];
  }
  const ld m = static_cast<ld>(np + nn);
  const ld h = std::max<ld>(0, 0.8L - G / m);
  const ld expected = mp / np + mn / nn + Q / G + h * h;
  std::vector<ld> ezp(np), ezn(nn), esp(np), esn(nn);
  for (std::size_t i = 0; i < np; ++i) {
    const ld g = sigmoid(sp[i]);
    ezp[i] = (1 / static_cast<ld>(np) + g / G) * w[i] * (sigmoid(zp[i]) - 1);
    esp[i] = ((lp[i] - Q / G) / G - 2 * h / m) * g * (1 - g);
  }
  for (std::size_t i = 0; i < nn; ++i) {
    const ld g = sigmoid(sn[i]);
    ezn[i] = (1 / static_cast<ld>(nn) + g / G) * sigmoid(zn[i]);
    esn[i] = ((ln[i] - Q / G) / G - 2 * h / m) * g * (1 - g);
  }
  const std::string n = " (n = " + std::to_string(np) + " + " + std::to_string(nn) + ")";
  HOIL_CHECK_MSG(hoil::test::close(value, static_cast<double>(expected), 1e-5, 0), "IWRE value" + n);
  // The s gradients are differences of nearly equal terms; their float error is relative to
  // the size of the terms, hence the absolute tolerance scaled by 1/m.
  check_all("IWRE d/dz2 initial" + n, dzp, ezp, 1e-4, 1e-7 / static_cast<double>(m));
  check_all("IWRE d/dz2 learner" + n, dzn, ezn, 1e-4, 1e-7 / static_cast<double>(m));
  check_all("IWRE d/ds initial" + n, dsp, esp, 1e-3, 1e-6 / static_cast<double>(m));
  check_all("IWRE d/ds learner" + n, dsn, esn, 1e-3, 1e-6 / static_cast<double>(m));
}

}  // namespace

int main() {
  return hoil::test::run("test_loss_block_boundaries", [] {
    hoil::Rng rng(11);
    const std::size_t b = hl::block_size;
    for (const std::size_t n : {std::size_t{1}, b - 1, b, b + 1, 2 * b + 3, std::size_t{100003}}) {
      gail(n, n, rng);
      iwre(n, n, rng);
    }
    // Segments of different lengths, each crossing block boundaries at its own place.
    gail(b + 1, 3 * b - 1, rng);
    iwre(1, b + 1, rng);
    iwre(2 * b + 5, 7, rng);
  });
}
