#pragma once
// Dense products with bfloat16 operands and float sums: the reduced precision the network's
// inference engine offers (GnnPrecision::bf16, gnn_inference.hpp). C = A W^T + beta C with A and
// W rounded to bfloat16 (8 significant bits, round to nearest even) and each product of two of
// them, exact in float, added to a float sum: AVX512_BF16's VDPBF16PS, which does two products a
// lane per instruction, so a core does twice the multiply-adds a cycle that float FMAs do.
//
// Where the CPU lacks AVX512_BF16 the same operations run in plain code in the instruction's
// order and with its rounding, so both give the same bits: per output, for each pair of input
// columns (2p, 2p + 1), the odd column's product is added first and then the even one's, each
// product exactly and each sum rounded once to float; denormal inputs (the operands and the C
// that beta = 1 adds to) count as zero, and denormal sums become zero (measured on this
// project's machine; bf16_dense's tests compare the two on ordinary and on tiny values).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace isph {

std::uint16_t to_bf16(float x);  // as VCVTNE2PS2BF16: nearest even, denormals to zero, NaN quiet
float from_bf16(std::uint16_t b);
bool bf16_hardware_supported();  // AVX512_BF16 on this CPU

// W (out x in, row-major) rounded to bfloat16 and packed for bf16_dense: for each pair p of input
// columns, out words, word o holding W[o][2p] in its low half and W[o][2p + 1] in its high half.
struct Bf16Weights {
  int out = 0, in = 0;
  std::vector<std::uint32_t> packed;  // (in / 2) x out
};

// Whether bf16_dense takes a layer of this shape: out a multiple of 16 up to 64, in even.
bool bf16_dense_shape(int out, int in);
Bf16Weights pack_bf16_weights(const float* w, int out, int in);  // a shape bf16_dense takes

// C (rows x w.out, ldc) = A (rows x w.in, lda) W^T + beta C, beta 0 or 1, the products in
// bfloat16 as above. `pairs` is scratch of rows x w.in / 2 words (A rounded). `hardware`: by
// VDPBF16PS (needs bf16_hardware_supported()), else by the plain code; the same bits.
void bf16_dense(std::size_t rows, const float* a, int lda, const Bf16Weights& w, float beta, float* c, int ldc,
                std::uint32_t* pairs, bool hardware);

}  // namespace isph
