// Conv2d<T, H, W, C, F, K, S, Activation>: F filters of K x K over an H x W x C input, stride S,
// no padding, by im2col and one matrix product for the whole batch.
//
// Feature maps are stored HWC per sample (channel fastest), the layout of Pixels<H, W, C>. With
// that layout the product Weights (F x K*K*C) * Columns (K*K*C x positions*B), stored
// column-major, is already the batch of output maps in HWC order: no transposes anywhere.
// Parameters, in the layer's slice: Weights (column index (ky*K + kx)*C + c), then bias (F).
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/workspace.hpp"
#include "hoil/nn/activation.hpp"
#include "hoil/nn/layer.hpp"

namespace hoil::nn {

template <typename T, std::size_t H, std::size_t W, std::size_t C, std::size_t F, std::size_t K,
          std::size_t S, typename Activation = Relu>
class Conv2d {
public:
  static_assert(K <= H && K <= W, "hoil::nn::Conv2d: kernel larger than the input");
  static_assert(S > 0 && C > 0 && F > 0, "hoil::nn::Conv2d: stride, channels and filters must be positive");
  static constexpr std::size_t output_height = (H - K) / S + 1;
  static constexpr std::size_t output_width = (W - K) / S + 1;
  static constexpr std::size_t positions = output_height * output_width;
  static constexpr std::size_t patch_size = K * K * C;

  using scalar_type = T;
  static constexpr std::size_t input_size = H * W * C;
  static constexpr std::size_t output_size = positions * F;
  static constexpr std::size_t parameter_count = F * patch_size + F;

  static std::string signature() {
    return hoil::detail::concat("Conv2d(", H, "x", W, "x", C, "->", F, ",k", K, ",s", S, ",",
                                Activation::name, ")");
  }

  static void initialize(std::span<T> parameters, Rng& rng) {
    detail::fill_uniform(parameters.first(F * patch_size),
                         Activation::init_bound(patch_size, K * K * F), rng);
    std::ranges::fill(parameters.subspan(F * patch_size), T(0));
  }

  void forward(const T* parameters, const Matrix<T>& input, Matrix<T>& output) {
    const Eigen::Index batch = input.cols();
    im2col(input);
    output.resize(output_size, batch);
    auto maps = Eigen::Map<Matrix<T>>(output.data(), F, positions * batch);
    maps.noalias() = weights(parameters) * columns_.matrix();
    maps.colwise() += bias(parameters);
    maps.array() = Activation::of(maps.array());
  }

  // Uses the columns kept by the forward pass of the same batch.
  void backward(const T* parameters, T* gradients, const Matrix<T>& input, const Matrix<T>& output,
                Matrix<T>& output_gradient, Matrix<T>* input_gradient) {
    const Eigen::Index batch = input.cols();
    auto maps_gradient = Eigen::Map<Matrix<T>>(output_gradient.data(), F, positions * batch);
    const auto maps = Eigen::Map<const Matrix<T>>(output.data(), F, positions * batch);
    Activation::backward(maps_gradient, maps);
    Eigen::Map<Matrix<T>>(gradients, F, patch_size).noalias() += maps_gradient * columns_.matrix().transpose();
    Eigen::Map<Eigen::Vector<T, Eigen::Dynamic>>(gradients + F * patch_size, F) +=
        maps_gradient.rowwise().sum();
    if (input_gradient != nullptr) {
      column_gradient_.resize(patch_size, positions * batch).noalias() = weights(parameters).transpose() * maps_gradient;
      col2im(batch, *input_gradient);
    }
  }

private:
  static auto weights(const T* p) { return Eigen::Map<const Matrix<T>>(p, F, patch_size); }
  static auto bias(const T* p) {
    return Eigen::Map<const Eigen::Vector<T, Eigen::Dynamic>>(p + F * patch_size, F);
  }

  // Column (b*positions + oy*output_width + ox) holds the K x K x C patch under that output
  // position; a kernel row of a patch is K*C contiguous input values.
  void im2col(const Matrix<T>& input) {
    const Eigen::Index batch = input.cols();
    auto columns = columns_.resize(patch_size, positions * batch);
    for (Eigen::Index b = 0; b < batch; ++b) {
      const T* sample = input.col(b).data();
      for (std::size_t oy = 0; oy < output_height; ++oy) {
        for (std::size_t ox = 0; ox < output_width; ++ox) {
          T* column = columns.col(b * Eigen::Index(positions) + Eigen::Index(oy * output_width + ox)).data();
          for (std::size_t ky = 0; ky < K; ++ky) {
            const T* row = sample + ((oy * S + ky) * W + ox * S) * C;
            std::copy_n(row, K * C, column + ky * K * C);
          }
        }
      }
    }
  }

  // The adjoint of im2col: adds each column's gradient back onto the input positions it read.
  void col2im(Eigen::Index batch, Matrix<T>& input_gradient) const {
    input_gradient.setZero(input_size, batch);
    for (Eigen::Index b = 0; b < batch; ++b) {
      T* sample = input_gradient.col(b).data();
      for (std::size_t oy = 0; oy < output_height; ++oy) {
        for (std::size_t ox = 0; ox < output_width; ++ox) {
          const T* column =
              column_gradient_.matrix().col(b * Eigen::Index(positions) + Eigen::Index(oy * output_width + ox)).data();
          for (std::size_t ky = 0; ky < K; ++ky) {
            T* row = sample + ((oy * S + ky) * W + ox * S) * C;
            const T* source = column + ky * K * C;
            for (std::size_t i = 0; i < K * C; ++i) row[i] += source[i];
          }
        }
      }
    }
  }

  // Sized by the batch; they keep their memory when it shrinks (workspace.hpp).
  Workspace<T> columns_;
  Workspace<T> column_gradient_;
};

}  // namespace hoil::nn
