#pragma once
/// \file kernels.hpp
/// The per-block kernels of the gmm plugin's EM pass and k-means (kernels.cpp; private to the
/// plugin). They work on plain arrays so that the compiler vectorises them at the width of the CPU
/// it runs on:
/// kernels.cpp compiles each kernel for x86-64-v3 (AVX2, FMA) and for generic x86-64, and the
/// dynamic loader picks the clone the CPU supports (GCC's target_clones; elsewhere one generic
/// version). Both clones compute the same values bit for bit (kernels.cpp), so the fit does not
/// depend on the CPU it runs on.
#include <cstddef>

namespace inklearn::gmm_plugin {

/// Samples per block: the kernels' buffers hold kBlock values per (component, coordinate).
constexpr std::ptrdiff_t kBlock = 256;

/// What the E-step needs of one component (pointers into its Factor; see em.hpp).
struct ComponentFactor {
  const double* mean;      ///< D values
  const double* inv_diag;  ///< 1 / L(j, j), D values
  const double* sub;       ///< sub(j, i) = L(j, i) / L(j, j) at sub[j + i D] (column-major D x D)
  double log_norm;         ///< log w - (D log 2 pi + log det Sigma) / 2 (-inf when w = 0)
};

/// One block of samples and the kernels' work buffers.
struct Block {
  const double* x;            ///< the first sample of the block, coordinate 0
  std::ptrdiff_t stride;      ///< coordinate j of sample b is x[b + j stride]
  std::ptrdiff_t len;         ///< samples in the block, 1..kBlock
  int d;                      ///< dimensions D
  int k;                      ///< components K
  const ComponentFactor* factors;  ///< K entries
  double* y;    ///< K D kBlock: whitened samples y = L^-1 (x - mu), (k, j) at y + (k D + j) kBlock
  double* lp;   ///< K kBlock: log w p(x), then the responsibilities
  double* top;  ///< kBlock: scratch
  double* sum;  ///< kBlock: scratch
};

/// E-step on the block: whitens it for every component, turns lp into responsibilities (a
/// log-sum-exp per sample) and returns the block's log-likelihood sum_b log p(x_b). Writes the
/// per-sample log p(x_b) to `per_sample` (len values) when it is not null.
double estep_block(const Block& block, double* per_sample);

/// Adds the block's M-step statistics in each component's whitened frame, after estep_block:
/// count[k] += sum r, first[j + k D] += sum r y_j, and second[i + j D + k D D] += sum r y_i y_j for
/// i <= j (the upper triangle of each component's D x D block).
void accumulate_block(const Block& block, double* count, double* first, double* second);

/// out[b] = sum_j (x_j[b] - centre_j)^2 for the len samples at x (layout of Block::x; centre: D
/// values), the coordinates added in the order j = 0, 1, ..
void squared_distances(const double* x, std::ptrdiff_t stride, std::ptrdiff_t len, int d, const double* centre,
                       double* out);

/// k-means' assignment on one block of samples (same layout as Block::x): for each sample b,
/// nearest[b] = the smallest squared distance to a centre and which[b] = its index (as a double;
/// ties: the lowest index). `centres` is D x K, column-major; `dist` is len values of scratch.
/// The distances are those of squared_distances.
void nearest_centres(const double* x, std::ptrdiff_t stride, std::ptrdiff_t len, int d, const double* centres, int k,
                     double* dist, double* nearest, double* which);

}  // namespace inklearn::gmm_plugin
