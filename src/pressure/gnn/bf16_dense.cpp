#include "pressure/gnn/bf16_dense.hpp"

#include <immintrin.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace isph {

std::uint16_t to_bf16(float x) {
  std::uint32_t b = std::bit_cast<std::uint32_t>(x);
  if ((b & 0x7fffffffu) > 0x7f800000u) return static_cast<std::uint16_t>((b >> 16) | 0x40u);  // NaN, made quiet
  if ((b & 0x7f800000u) == 0) return static_cast<std::uint16_t>((b >> 16) & 0x8000u);      // zero, denormal
  b += 0x7fffu + ((b >> 16) & 1u);
  return static_cast<std::uint16_t>(b >> 16);
}

float from_bf16(std::uint16_t b) { return std::bit_cast<float>(static_cast<std::uint32_t>(b) << 16); }

bool bf16_hardware_supported() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512bf16") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512vl");
}

bool bf16_dense_shape(int out, int in) { return out > 0 && out <= 64 && out % 16 == 0 && in > 0 && in % 2 == 0; }

Bf16Weights pack_bf16_weights(const float* w, int out, int in) {
  if (!bf16_dense_shape(out, in)) throw std::invalid_argument("pack_bf16_weights: a layer of a shape bf16_dense does not take");
  Bf16Weights p;
  p.out = out;
  p.in = in;
  p.packed.resize(static_cast<std::size_t>(in / 2) * out);
  for (int q = 0; q < in / 2; ++q)
    for (int o = 0; o < out; ++o)
      p.packed[static_cast<std::size_t>(q) * out + o] =
          std::uint32_t{to_bf16(w[o * in + 2 * q])} | (std::uint32_t{to_bf16(w[o * in + 2 * q + 1])} << 16);
  return p;
}

namespace {

// A denormal made zero, its sign kept (the instruction's flush of its inputs and results).
float flush(float x) { return std::fabs(x) < FLT_MIN ? std::copysign(0.0f, x) : x; }

// t + a b rounded once to float and flushed, as the instruction adds a product: a b of two
// bfloat16 values is exact in double, and so is its sum with a float wherever the two are within
// 29 binary orders of each other; further apart, the smaller is below half a float unit of the
// larger, and rounding the double sum to float gives the correctly rounded float sum all the same.
float add_product(float t, float a, float b) {
  return flush(static_cast<float>(static_cast<double>(t) + static_cast<double>(a) * static_cast<double>(b)));
}

__attribute__((optimize("fp-contract=off"))) void plain_dense(std::size_t rows, const float* a, int lda, const Bf16Weights& w, float beta, float* c, int ldc,
                 std::uint32_t* pairs) {
  const int half = w.in / 2;
  for (std::size_t r = 0; r < rows; ++r)
    for (int q = 0; q < half; ++q)
      pairs[r * half + q] = std::uint32_t{to_bf16(a[r * lda + 2 * q])} | (std::uint32_t{to_bf16(a[r * lda + 2 * q + 1])} << 16);
  const auto low = [](std::uint32_t v) { return from_bf16(static_cast<std::uint16_t>(v & 0xffffu)); };
  const auto high = [](std::uint32_t v) { return from_bf16(static_cast<std::uint16_t>(v >> 16)); };
  for (std::size_t r = 0; r < rows; ++r)
    for (int o = 0; o < w.out; ++o) {
      float t = beta != 0.0f ? flush(c[r * ldc + o]) : 0.0f;
      for (int q = 0; q < half; ++q) {
        const std::uint32_t x = pairs[r * half + q], v = w.packed[static_cast<std::size_t>(q) * w.out + o];
        t = add_product(t, flush(high(x)), flush(high(v)));
        t = add_product(t, flush(low(x)), flush(low(v)));
      }
      c[r * ldc + o] = t;
    }
}

#define ISPH_BF16_TARGET __attribute__((target("avx512f,avx512bw,avx512vl,avx512bf16")))

// A's rows rounded to bfloat16 pairs, 32 and then 16 floats an instruction, the rest (an even
// count) a pair at a time.
ISPH_BF16_TARGET void round_rows(std::size_t rows, const float* a, int lda, int in, std::uint32_t* pairs) {
  for (std::size_t r = 0; r < rows; ++r) {
    const float* ar = a + r * lda;
    std::uint32_t* out = pairs + r * (in / 2);
    int k = 0;
    for (; k + 32 <= in; k += 32)
      _mm512_storeu_si512(out + k / 2, (__m512i)_mm512_cvtne2ps_pbh(_mm512_loadu_ps(ar + k + 16), _mm512_loadu_ps(ar + k)));
    for (; k + 16 <= in; k += 16)
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + k / 2), (__m256i)_mm512_cvtneps_pbh(_mm512_loadu_ps(ar + k)));
    for (; k < in; k += 2) out[k / 2] = std::uint32_t{to_bf16(ar[k])} | (std::uint32_t{to_bf16(ar[k + 1])} << 16);
  }
}

// kRows rows of C, kBlocks blocks of 16 outputs: kRows x kBlocks accumulators in registers, the
// weights of a pair of input columns loaded once for all the rows.
template <int kBlocks, int kRows>
ISPH_BF16_TARGET inline __attribute__((always_inline)) void row_block(const std::uint32_t* pairs, int half,
                                                                       const std::uint32_t* packed, bool accumulate,
                                                                       float* c, int ldc) {
  __m512 acc[kRows][kBlocks];
#pragma GCC unroll 8
  for (int r = 0; r < kRows; ++r)
#pragma GCC unroll 4
    for (int b = 0; b < kBlocks; ++b) acc[r][b] = accumulate ? _mm512_loadu_ps(c + r * ldc + 16 * b) : _mm512_setzero_ps();
  for (int q = 0; q < half; ++q) {
    __m512bh wq[kBlocks];
#pragma GCC unroll 4
    for (int b = 0; b < kBlocks; ++b) wq[b] = (__m512bh)_mm512_loadu_si512(packed + (q * kBlocks + b) * 16);
#pragma GCC unroll 8
    for (int r = 0; r < kRows; ++r) {
      const __m512bh x = (__m512bh)_mm512_set1_epi32(static_cast<int>(pairs[r * half + q]));
#pragma GCC unroll 4
      for (int b = 0; b < kBlocks; ++b) acc[r][b] = _mm512_dpbf16_ps(acc[r][b], x, wq[b]);
    }
  }
#pragma GCC unroll 8
  for (int r = 0; r < kRows; ++r)
#pragma GCC unroll 4
    for (int b = 0; b < kBlocks; ++b) _mm512_storeu_ps(c + r * ldc + 16 * b, acc[r][b]);
}

template <int kBlocks>
ISPH_BF16_TARGET void hardware_dense(std::size_t rows, const float* a, int lda, const Bf16Weights& w, float beta,
                                     float* c, int ldc, std::uint32_t* pairs) {
  const int half = w.in / 2;
  round_rows(rows, a, lda, w.in, pairs);
  constexpr int kRows = kBlocks <= 2 ? 6 : 3;  // at most 12 accumulators of the 32 registers
  const bool accumulate = beta != 0.0f;
  std::size_t r = 0;
  for (; r + kRows <= rows; r += kRows)
    row_block<kBlocks, kRows>(pairs + r * half, half, w.packed.data(), accumulate, c + r * ldc, ldc);
  for (; r < rows; ++r) row_block<kBlocks, 1>(pairs + r * half, half, w.packed.data(), accumulate, c + r * ldc, ldc);
}

}  // namespace

void bf16_dense(std::size_t rows, const float* a, int lda, const Bf16Weights& w, float beta, float* c, int ldc,
                std::uint32_t* pairs, bool hardware) {
  if (!hardware) return plain_dense(rows, a, lda, w, beta, c, ldc, pairs);
  switch (w.out / 16) {
    case 1: return hardware_dense<1>(rows, a, lda, w, beta, c, ldc, pairs);
    case 2: return hardware_dense<2>(rows, a, lda, w, beta, c, ldc, pairs);
    case 3: return hardware_dense<3>(rows, a, lda, w, beta, c, ldc, pairs);
    case 4: return hardware_dense<4>(rows, a, lda, w, beta, c, ldc, pairs);
    default: throw std::invalid_argument("bf16_dense: a layer of a shape it does not take");
  }
}

}  // namespace isph
