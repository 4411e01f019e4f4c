// The stage form's sweeps (stage_form.hpp) with the k stage gradients of one sweep evaluated
// side by side in the lanes of a SIMD register, for headers generated with --simd-stages.
//
// Why: within a sweep the k evaluations grad H(z_1 + Y_m) are independent, and on small
// systems they are most of a step's time (libm's sin and cos two thirds of it on the double
// pendulum, docs/bench/profile_work_precision.md). The generated kernels are templates on
// the number type (as for tfem::batch_stepper, docs/batch.md), so one call with a batch of W
// doubles evaluates W stages. This is the stage parallelism of IRKGL-SIMD (Antonana,
// Alberdi, Makazaga & Murua, 2022), here in the generated straight-line code.
//
// What changes against stage_form.hpp: only where the gradients come from. The maps, the
// residual and the fixed point's decisions are the same code on the same doubles; the lanes'
// +, -, *, / and sqrt are IEEE as in scalar code, while xsimd's sin, cos and exp may differ
// from glibc's in the last bit, so a trajectory may differ from the scalar header's by
// rounding (tests/batch/test_stage_lanes.cpp).
//
// The width W is that of the widest register the compiler may use (-march decides: 2 doubles
// for plain x86-64 SSE2, 4 with AVX2, 8 with AVX-512), lowered to the smallest power of two
// that holds the k stages. Lanes beyond the last stage repeat it (a valid state, so no
// spurious fault); their results are dropped.
#pragma once
#include <xsimd/xsimd.hpp>

#include "stage_form.hpp"

namespace tfem::forms {

// The lanes used for `count` independent evaluations: a power of two, at most the native width.
template <int count>
constexpr int stage_lane_width() {
  constexpr int native = static_cast<int>(xsimd::batch<double>::size);
  int w = 2;
  while (w < count && w < native) w *= 2;
  return w < native ? w : native;
}

// out(m, i, value) for m < count, i < n_out, of kernel(z, g) on the lane type, with the lanes'
// inputs z_i = in(m, i), i < n_in, taken W stages at a time. Returns 1 if the kernel reports a
// fault (its mask, tfem/lanes.hpp) in a lane that holds a stage, else 0.
template <int count, int n_in, int n_out, class In, class Kernel, class Out>
TFEM_FORMS_INLINE int lanes_apply(In in, Kernel kernel, Out out) {
  constexpr int W = stage_lane_width<count>();
  using L = xsimd::make_sized_batch_t<double, static_cast<std::size_t>(W)>;
  for (int first = 0; first < count; first += W) {
    const int used = count - first < W ? count - first : W;
    alignas(64) double lanes_in[n_in][W];
    for (int j = 0; j < W; ++j) {
      const int m = first + (j < used ? j : used - 1);
      for (int i = 0; i < n_in; ++i) lanes_in[i][j] = in(m, i);
    }
    L z[n_in], g[n_out];
    for (int i = 0; i < n_in; ++i) z[i] = L::load_aligned(lanes_in[i]);
    if (kernel(z, g) & ((1 << used) - 1)) return 1;
    alignas(64) double lanes_out[n_out][W];
    for (int i = 0; i < n_out; ++i) g[i].store_aligned(lanes_out[i]);
    for (int j = 0; j < used; ++j)
      for (int i = 0; i < n_out; ++i) out(first + j, i, lanes_out[i][j]);
  }
  return 0;
}

// G[m] = grad H(z_1 + Y_m), m = 1..k, as stage_gradients.
template <class S>
TFEM_FORMS_INLINE int stage_lanes_gradients(const typename S::parameters& P, const double* z1, const double* y,
                                            double (*G)[S::n_state]) {
  constexpr int ns = S::n_state;
  return lanes_apply<S::n_quad, ns, ns>([&](int m, int i) { return z1[i] + y[m * ns + i]; },
                                        [&](const auto* z, auto* g) { return S::gradient(P, z, g); },
                                        [&](int m, int i, double v) { G[m][i] = v; });
}

// stage_gauss_seidel_map (H = T(p) + V(q)) with both halves' gradients from the lanes.
template <class S>
TFEM_FORMS_INLINE int stage_lanes_gauss_seidel_map(const typename S::parameters& P, const double* z1,
                                                   const double* y, double h, double* phi) {
  constexpr int n = S::ndof, ns = S::n_state, nq = S::n_quad;
  double g[nq][n];
  auto keep = [&](int m, int i, double v) { g[m][i] = v; };
  if (const int fault = lanes_apply<nq, n, n>([&](int m, int i) { return z1[i] + y[m * ns + i]; },
                                              [&](const auto* z, auto* out) { return S::gradient_q(P, z, out); },
                                              keep))
    return fault;
  for (int l = 0; l < nq; ++l)
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int m = 0; m < nq; ++m) s += S::a[l][m] * g[m][i];
      phi[l * ns + n + i] = -h * s;
    }
  // gradient_p reads z[ndof..n_state): the lanes carry a full state whose q half is unused.
  if (const int fault = lanes_apply<nq, ns, n>(
          [&](int m, int i) { return i < n ? z1[i] : z1[i] + phi[m * ns + i]; },
          [&](const auto* z, auto* out) { return S::gradient_p(P, z, out); }, keep))
    return fault;
  for (int l = 0; l < nq; ++l)
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int m = 0; m < nq; ++m) s += S::a[l][m] * g[m][i];
      phi[l * ns + i] = h * s;
    }
  return 0;
}

}  // namespace tfem::forms
