#include "pressure/gnn/gnn_inference.hpp"

#include <cblas.h>
#include <omp.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

// OpenBLAS's thread control. Its cblas.h declares them, another vendor's may not; an identical
// redeclaration is harmless.
extern "C" {
int openblas_get_num_threads(void);
void openblas_set_num_threads(int num_threads);
}

namespace isph {
namespace {

// OpenBLAS single-threaded for the duration of a run: each OpenMP thread calls sgemm on its own
// tiles, and OpenBLAS's own threading on these narrow (K <= 64) products is 2-3x slower than the
// row split (ARCHITECTURE.md). Restores the caller's setting, also on an exception.
class OpenBlasSingleThreaded {
 public:
  OpenBlasSingleThreaded() : saved_(openblas_get_num_threads()) { openblas_set_num_threads(1); }
  ~OpenBlasSingleThreaded() { openblas_set_num_threads(saved_); }
  OpenBlasSingleThreaded(const OpenBlasSingleThreaded&) = delete;
  OpenBlasSingleThreaded& operator=(const OpenBlasSingleThreaded&) = delete;

 private:
  int saved_;
};

// C (rows x out, ldc) = A (rows x in, lda) W^T + beta C, W the (out, in) row-major weight.
void sgemm(std::size_t rows, int out, int in, const float* a, int lda, const float* w, float beta, float* c, int ldc) {
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, static_cast<int>(rows), out, in, 1.0f, a, lda, w, in, beta, c, ldc);
}

// The weight packed for bf16_dense where the precision asks for it and the shape allows; empty
// (float32's sgemm) otherwise.
Bf16Weights packed_if(GnnPrecision precision, const std::vector<float>& w, int out, int in) {
  if (precision != GnnPrecision::bf16 || !bf16_dense_shape(out, in)) return {};
  return pack_bf16_weights(w.data(), out, in);
}

// ---- Per-node kernel bodies, compiled once per instruction set below --------------------------
// Plain loops that gcc vectorises for the target of the function they are inlined into.

#define ISPH_INLINE inline __attribute__((always_inline))

// x with its magnitude limited to c, by integer operations on the bits (the order of non-negative
// floats is that of their bit patterns). A float comparison would do, but under gcc's default
// -ftrapping-math it keeps the loops that call it from being vectorised. NaN becomes +-c.
ISPH_INLINE float clamp_magnitude(float x, float c) {
  const std::int32_t limit = std::bit_cast<std::int32_t>(c);
  const std::int32_t bits = std::bit_cast<std::int32_t>(x);
  const std::int32_t magnitude = bits & 0x7fffffff;
  return std::bit_cast<float>((bits & INT32_MIN) | (magnitude > limit ? limit : magnitude));
}

// tanh as Eigen's float rational approximation (numerator degree 13, denominator 6, a few ulp
// over the clamp range; tanh(7.905) rounds to 1 in float). Plain arithmetic, so it vectorises;
// std::tanh is a libm call per element and would cost more than all the GEMMs together.
ISPH_INLINE float tanh_rational(float x) {
  x = clamp_magnitude(x, 7.90531110763549805f);
  const float x2 = x * x;
  float p = x2 * -2.76076847742355e-16f + 2.00018790482477e-13f;
  p = x2 * p + -8.60467152213735e-11f;
  p = x2 * p + 5.12229709037114e-08f;
  p = x2 * p + 1.48572235717979e-05f;
  p = x2 * p + 6.37261928875436e-04f;
  p = x2 * p + 4.89352455891786e-03f;
  p = x * p;
  float q = x2 * 1.19825839466702e-06f + 1.18534705686654e-04f;
  q = x2 * q + 2.26843463243900e-03f;
  q = x2 * q + 4.89352518554385e-03f;
  return p / q;
}

// torch.nn.GELU(approximate="tanh").
ISPH_INLINE float gelu(float x) {
  const float u = 0.7978845608028654f * (x + 0.044715f * x * x * x);
  return 0.5f * x * (1.0f + tanh_rational(u));
}

// Sum of v[0..n) in eight interleaved partial sums combined in a fixed order: vectorisable (a
// single running sum is a serial dependency chain gcc may not reorder) and the same in every
// variant.
ISPH_INLINE float lane_sum(const float* v, int n) {
  float s[8] = {};
  int k = 0;
  for (; k + 8 <= n; k += 8)
    for (int l = 0; l < 8; ++l) s[l] += v[k + l];
  float t = ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
  for (; k < n; ++k) t += v[k];
  return t;
}

// The bodies take the width as a template parameter where it is the common one (kWidth = 32:
// constant trip counts, fully unrolled and vectorised) and as `width` otherwise (kWidth = 0).
// Both forms do the same operations in the same order.

// a (rows x width) = gelu(W1 f + b1), f = (raw - mean) / std; w1t is W1 transposed.
template <int kWidth>
ISPH_INLINE void encode_hidden_body(const float* raw, std::size_t rows, const float* mean, const float* stdev,
                                    const float* w1t, const float* b1, int runtime_width, float* a) {
  const int width = kWidth > 0 ? kWidth : runtime_width;
  for (std::size_t r = 0; r < rows; ++r) {
    float f[kGnnInputs];
    for (int k = 0; k < kGnnInputs; ++k) f[k] = (raw[r * kGnnInputs + k] - mean[k]) / stdev[k];
    float* ar = a + r * width;
    for (int o = 0; o < width; ++o) {
      float s = b1[o];
      for (int k = 0; k < kGnnInputs; ++k) s += w1t[k * width + o] * f[k];
      ar[o] = gelu(s);
    }
  }
}

// v (rows x width, contiguous) = gelu(v + bias).
template <int kWidth>
ISPH_INLINE void bias_gelu_body(float* v, const float* bias, std::size_t rows, int runtime_width) {
  const int width = kWidth > 0 ? kWidth : runtime_width;
  for (std::size_t r = 0; r < rows; ++r) {
    float* row = v + r * width;
    for (int c = 0; c < width; ++c) row[c] = gelu(row[c] + bias[c]);
  }
}

ISPH_INLINE void add_bias_body(float* h, const float* bias, std::size_t rows, int width) {
  for (std::size_t r = 0; r < rows; ++r)
    for (int c = 0; c < width; ++c) h[r * width + c] += bias[c];
}

template <int kLanes>
struct Vec {
  typedef float type __attribute__((vector_size(4 * kLanes)));
};

// lane_sum of 32 values (of their squares if kSquares), its eight partial sums as explicit
// vectors of up to 8 lanes: the same additions in the same order, but vectorised (gcc leaves
// lane_sum's partial sums scalar).
template <int kLanes, bool kSquares>
ISPH_INLINE float lane_sum32(const float* v) {
  constexpr int kL = kLanes < 8 ? kLanes : 8;
  using V = typename Vec<kL>::type;
  V s[8 / kL] = {};
  for (int k = 0; k < 32; k += 8)
    for (int p = 0; p < 8 / kL; ++p) {
      V x;
      std::memcpy(&x, v + k + p * kL, sizeof x);
      s[p] += kSquares ? x * x : x;
    }
  float t[8];
  std::memcpy(t, s, sizeof t);
  return ((t[0] + t[1]) + (t[2] + t[3])) + ((t[4] + t[5]) + (t[6] + t[7]));
}

// h += bias; y = LayerNorm(h) as torch: biased variance, eps inside the square root, then the
// affine map. Both h and y are rows x width, contiguous.
template <int kWidth, int kLanes>
ISPH_INLINE void bias_layer_norm_body(float* h, const float* bias, std::size_t rows, int runtime_width,
                                      const float* gamma, const float* beta, float eps, float* y) {
  const int width = kWidth > 0 ? kWidth : runtime_width;
  const float inv_w = 1.0f / static_cast<float>(width);
  for (std::size_t r = 0; r < rows; ++r) {
    float* hr = h + r * width;
    float* yr = y + r * width;
    for (int c = 0; c < width; ++c) hr[c] += bias[c];
    float mean, var;
    if constexpr (kWidth == 32) {
      mean = lane_sum32<kLanes, false>(hr) * inv_w;
      for (int c = 0; c < width; ++c) yr[c] = hr[c] - mean;
      var = lane_sum32<kLanes, true>(yr);
    } else {
      mean = lane_sum(hr, width) * inv_w;
      for (int c = 0; c < width; ++c) yr[c] = hr[c] - mean;
      float s[8] = {};  // lane_sum of the squares
      int k = 0;
      for (; k + 8 <= width; k += 8)
        for (int l = 0; l < 8; ++l) s[l] += yr[k + l] * yr[k + l];
      var = ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
      for (; k < width; ++k) var += yr[k] * yr[k];
    }
    const float inv_std = 1.0f / std::sqrt(var * inv_w + eps);
    for (int c = 0; c < width; ++c) yr[c] = yr[c] * inv_std * gamma[c] + beta[c];
  }
}

// out = (D2 d + d2) std + mean for each of the rows (d: rows x dw, already gelu'd).
ISPH_INLINE void decoder_head_body(const float* d, std::size_t rows, int dw, const float* w2, float b2, float out_std,
                                   float out_mean, float* out) {
  for (std::size_t r = 0; r < rows; ++r) {
    float q = b2;
    for (int k = 0; k < dw; ++k) q += w2[k] * d[r * dw + k];
    out[r] = q * out_std + out_mean;
  }
}

// The GEMM operand of a message-passing layer for the tile [row0, row0 + rows): x row r =
// [y_i | M_i], i = row0 + r, M_i = sum_j w_ij y_j over the CSR row i in column order (y: nodes x
// width). At width 32 the accumulators are explicit vectors of kLanes floats, held in registers
// (gcc otherwise keeps them in memory); any other width takes the plain loop. Both add w_ij y_jc
// in the same order.
template <int kLanes>
ISPH_INLINE void gather_messages_body(const GnnGraph& g, std::size_t row0, std::size_t rows, const float* y, int width,
                                      float* x) {
  const std::uint32_t* offset = g.offset.data();
  const std::uint32_t* column = g.column.data();
  const float* weight = g.weight.data();
  const std::size_t w = static_cast<std::size_t>(width);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = row0 + r;
    float* xr = x + r * 2 * w;
    std::memcpy(xr, y + i * w, w * sizeof(float));
    if (width == 32) {
      using V = typename Vec<kLanes>::type;
      constexpr int kVectors = 32 / kLanes;
      V acc[kVectors] = {};
      for (std::uint32_t e = offset[i]; e < offset[i + 1]; ++e) {
        const float* yj = y + column[e] * std::size_t{32};
        const float wij = weight[e];
        for (int v = 0; v < kVectors; ++v) {
          V yv;
          std::memcpy(&yv, yj + v * kLanes, sizeof yv);
          acc[v] += wij * yv;
        }
      }
      std::memcpy(xr + 32, acc, sizeof acc);
    } else {
      float* m = xr + w;
      std::fill(m, m + w, 0.0f);
      for (std::uint32_t e = offset[i]; e < offset[i + 1]; ++e) {
        const float wij = weight[e];
        const float* yj = y + column[e] * w;
        for (std::size_t c = 0; c < w; ++c) m[c] += wij * yj[c];
      }
    }
  }
}

}  // namespace

struct GnnInference::KernelSet {
  void (*encode_hidden)(const float*, std::size_t, const float*, const float*, const float*, const float*, int, float*);
  void (*bias_gelu)(float*, const float*, std::size_t, int);
  void (*add_bias)(float*, const float*, std::size_t, int);
  void (*bias_layer_norm)(float*, const float*, std::size_t, int, const float*, const float*, float, float*);
  void (*decoder_head)(const float*, std::size_t, int, const float*, float, float, float, float*);
  void (*gather_messages)(const GnnGraph&, std::size_t, std::size_t, const float*, int, float*);
};

namespace {

// One KernelSet per instruction set: the bodies above inlined into functions compiled for it,
// each calling the width-32 form where it applies. fp-contract=off: AVX-512 implies FMA in gcc,
// and a fused multiply-add rounds once where the generic build rounds twice; without it the
// variants would differ in the last bit.
#define ISPH_GNN_KERNEL_SET(NAME, TARGET, LANES)                                                                     \
  TARGET void NAME##_encode_hidden(const float* raw, std::size_t rows, const float* mean, const float* stdev,        \
                                   const float* w1t, const float* b1, int width, float* a) {                        \
    if (width == 32) encode_hidden_body<32>(raw, rows, mean, stdev, w1t, b1, width, a);                             \
    else encode_hidden_body<0>(raw, rows, mean, stdev, w1t, b1, width, a);                                          \
  }                                                                                                                 \
  TARGET void NAME##_bias_gelu(float* v, const float* bias, std::size_t rows, int width) {                          \
    if (width == 32) bias_gelu_body<32>(v, bias, rows, width);                                                      \
    else bias_gelu_body<0>(v, bias, rows, width);                                                                   \
  }                                                                                                                 \
  TARGET void NAME##_add_bias(float* h, const float* bias, std::size_t rows, int width) {                           \
    add_bias_body(h, bias, rows, width);                                                                            \
  }                                                                                                                 \
  TARGET void NAME##_bias_layer_norm(float* h, const float* bias, std::size_t rows, int width, const float* gamma,  \
                                     const float* beta, float eps, float* y) {                                      \
    if (width == 32) bias_layer_norm_body<32, LANES>(h, bias, rows, width, gamma, beta, eps, y);                    \
    else bias_layer_norm_body<0, LANES>(h, bias, rows, width, gamma, beta, eps, y);                                 \
  }                                                                                                                 \
  TARGET void NAME##_decoder_head(const float* d, std::size_t rows, int dw, const float* w2, float b2,              \
                                  float out_std, float out_mean, float* out) {                                      \
    decoder_head_body(d, rows, dw, w2, b2, out_std, out_mean, out);                                                 \
  }                                                                                                                 \
  TARGET void NAME##_gather_messages(const GnnGraph& g, std::size_t row0, std::size_t rows, const float* y,         \
                                     int width, float* x) {                                                         \
    gather_messages_body<LANES>(g, row0, rows, y, width, x);                                                        \
  }                                                                                                                 \
  const GnnInference::KernelSet NAME = {NAME##_encode_hidden,   NAME##_bias_gelu,    NAME##_add_bias,               \
                                        NAME##_bias_layer_norm, NAME##_decoder_head, NAME##_gather_messages};

ISPH_GNN_KERNEL_SET(generic_kernels, __attribute__((optimize("fp-contract=off"))), 4)
ISPH_GNN_KERNEL_SET(avx2_kernels, __attribute__((target("avx2"), optimize("fp-contract=off"))), 8)
ISPH_GNN_KERNEL_SET(avx512_kernels,
                    __attribute__((target("avx512f,prefer-vector-width=512"), optimize("fp-contract=off"))), 16)
#undef ISPH_GNN_KERNEL_SET

const GnnInference::KernelSet& kernel_set(GnnKernels k) {
  switch (k) {
    case GnnKernels::avx512: return avx512_kernels;
    case GnnKernels::avx2: return avx2_kernels;
    case GnnKernels::generic: break;
  }
  return generic_kernels;
}

}  // namespace

const char* to_string(GnnPrecision p) { return p == GnnPrecision::bf16 ? "bf16" : "fp32"; }

const char* gnn_precision_names() { return "\"fp32\" or \"bf16\""; }

bool parse_gnn_precision(const std::string& name, GnnPrecision& out) {
  if (name == "fp32") out = GnnPrecision::fp32;
  else if (name == "bf16") out = GnnPrecision::bf16;
  else return false;
  return true;
}

const char* to_string(GnnKernels k) {
  switch (k) {
    case GnnKernels::avx512: return "avx512";
    case GnnKernels::avx2: return "avx2";
    case GnnKernels::generic: break;
  }
  return "generic";
}

bool gnn_kernels_supported(GnnKernels k) {
  __builtin_cpu_init();
  switch (k) {
    case GnnKernels::avx512: return __builtin_cpu_supports("avx512f");
    case GnnKernels::avx2: return __builtin_cpu_supports("avx2");
    case GnnKernels::generic: break;
  }
  return true;
}

GnnKernels best_gnn_kernels() {
  for (const GnnKernels k : {GnnKernels::avx512, GnnKernels::avx2})
    if (gnn_kernels_supported(k)) return k;
  return GnnKernels::generic;
}

void GnnInference::FreeDeleter::operator()(float* p) const { std::free(p); }

GnnInference::Buffer GnnInference::allocate(std::size_t floats) {
  if (floats == 0) return Buffer();
  const std::size_t bytes = (floats * sizeof(float) + 63) / 64 * 64;  // aligned_alloc wants a multiple
  float* p = static_cast<float*>(std::aligned_alloc(64, bytes));
  if (!p) throw std::bad_alloc();
  return Buffer(p);
}

GnnInference::GnnInference(const GnnModel& model, GnnKernels kernels, GnnPrecision precision)
    : kernels_(kernels), precision_(precision), k_(&kernel_set(kernels)) {
  check_gnn_model(model);
  if (!gnn_kernels_supported(kernels))
    throw std::invalid_argument(std::string("GnnInference: this CPU cannot run the ") + to_string(kernels) + " kernels");
  bf16_hardware_ = precision == GnnPrecision::bf16 && kernels == GnnKernels::avx512 && bf16_hardware_supported();
  arch_ = model.arch;
  width_ = arch_.width;
  decoder_width_ = arch_.decoder_width;
  const int w = width_;
  encoder1_t_.resize(static_cast<std::size_t>(kGnnInputs) * w);
  for (int o = 0; o < w; ++o)
    for (int k = 0; k < kGnnInputs; ++k) encoder1_t_[k * w + o] = model.encoder1.weight[o * kGnnInputs + k];
  encoder1_bias_ = model.encoder1.bias;
  encoder2_weight_ = model.encoder2.weight;
  encoder2_bias_ = model.encoder2.bias;
  for (const MessagePassingLayer& mp : model.layers) {
    PackedLayer p;
    p.gamma = mp.norm.gamma;
    p.beta = mp.norm.beta;
    p.eps = mp.norm.eps;
    p.self_neighbour.resize(static_cast<std::size_t>(w) * 2 * w);
    for (int o = 0; o < w; ++o) {
      std::copy_n(mp.self.weight.begin() + o * w, w, p.self_neighbour.begin() + o * 2 * w);
      std::copy_n(mp.neighbour.weight.begin() + o * w, w, p.self_neighbour.begin() + o * 2 * w + w);
    }
    p.self_bias = mp.self.bias;
    p.out_weight = mp.out.weight;
    p.out_bias = mp.out.bias;
    p.self_neighbour_bf16 = packed_if(precision, p.self_neighbour, w, 2 * w);
    p.out_weight_bf16 = packed_if(precision, p.out_weight, w, w);
    layers_.push_back(std::move(p));
  }
  encoder2_bf16_ = packed_if(precision, encoder2_weight_, w, w);
  decoder1_weight_ = model.decoder1.weight;
  decoder1_bias_ = model.decoder1.bias;
  decoder2_weight_ = model.decoder2.weight;
  decoder2_bias_ = model.decoder2.bias[0];
  decoder1_bf16_ = packed_if(precision, decoder1_weight_, arch_.decoder_width, w);
  normalisation_ = model.normalisation;
  // Per thread: the [y | M] operand of a tile and one tile of the widest hidden layer, each
  // rounded to 64 bytes so that threads never share a cache line.
  operand_floats_ = (kTileRows * 2 * static_cast<std::size_t>(w) + 15) / 16 * 16;
  hidden_floats_ = (kTileRows * static_cast<std::size_t>(std::max(w, decoder_width_)) + 15) / 16 * 16;
  pairs_words_ = precision == GnnPrecision::bf16 ? (kTileRows * static_cast<std::size_t>(w) + 15) / 16 * 16 : 0;
}

void GnnInference::dense(std::size_t rows, int out, int in, const float* a, int lda, const float* w,
                         const Bf16Weights& wb, float beta, float* c, int ldc, const Scratch& s) const {
  if (wb.packed.empty()) sgemm(rows, out, in, a, lda, w, beta, c, ldc);
  else bf16_dense(rows, a, lda, wb, beta, c, ldc, s.pairs, bf16_hardware_);
}

void GnnInference::reserve(std::size_t nodes) {
  if (nodes <= capacity_) return;
  h_ = allocate(nodes * width_);
  y_[0] = allocate(nodes * width_);
  y_[1] = allocate(nodes * width_);
  capacity_ = nodes;
  ++allocations_;
}

void GnnInference::ensure_threads(std::size_t threads) {
  if (threads <= threads_) return;
  scratch_ = allocate(threads * (operand_floats_ + hidden_floats_ + pairs_words_));
  threads_ = threads;
  ++allocations_;
}

void GnnInference::run(const float* inputs, const GnnGraph& graph, float* out) {
  const std::size_t n = graph.nodes;
  if (graph.offset.size() != n + 1 || graph.weight.size() != graph.column.size() || graph.offset[n] != graph.column.size())
    throw std::invalid_argument("GnnInference::run: the graph's offset, column and weight arrays do not fit its node count");
  if (n == 0) return;
  reserve(n);
  ensure_threads(static_cast<std::size_t>(omp_get_max_threads()));
  run_inputs_ = inputs;
  const OpenBlasSingleThreaded single;
  const std::size_t tiles = (n + kTileRows - 1) / kTileRows;
  const std::size_t layers = layers_.size();
#pragma omp parallel
  {
    Scratch s;
    s.operand = scratch_.get() + static_cast<std::size_t>(omp_get_thread_num()) * (operand_floats_ + hidden_floats_ + pairs_words_);
    s.hidden = s.operand + operand_floats_;
    s.pairs = reinterpret_cast<std::uint32_t*>(s.hidden + hidden_floats_);
#pragma omp for schedule(static)
    for (std::size_t t = 0; t < tiles; ++t) {
      const std::size_t row0 = t * kTileRows, rows = std::min(kTileRows, n - row0);
      encode_tile(inputs, row0, rows, s);
      finish_tile(encoder2_bias_.data(), 0, row0, rows, s, out);
    }
    // Each layer reads every node's y of the layer (its own buffer, complete after the barrier
    // that ends the loop before it) and writes the next layer's y into the other buffer.
    for (std::size_t l = 0; l < layers; ++l) {
#pragma omp for schedule(static)
      for (std::size_t t = 0; t < tiles; ++t) {
        const std::size_t row0 = t * kTileRows, rows = std::min(kTileRows, n - row0);
        layer_tile(l, graph, row0, rows, s);
        finish_tile(layers_[l].out_bias.data(), l + 1, row0, rows, s, out);
      }
    }
  }
}

// hidden = gelu(W1 f + b1) with f the standardised inputs (K = 4 is too narrow for a GEMM to
// pay), then h = hidden W2^T (its bias is added by finish_tile).
void GnnInference::encode_tile(const float* inputs, std::size_t row0, std::size_t rows, const Scratch& s) {
  const int w = width_;
  k_->encode_hidden(inputs + row0 * kGnnInputs, rows, normalisation_.input_mean.data(), normalisation_.input_std.data(),
                    encoder1_t_.data(), encoder1_bias_.data(), w, s.hidden);
  dense(rows, w, w, s.hidden, w, encoder2_weight_.data(), encoder2_bf16_, 0.0f, h_.get() + row0 * w, w, s);
}

// operand = [y | A y] of the tile; hidden = gelu(operand [S | B]^T + b_S); h += hidden C^T (b_C
// is added by finish_tile).
void GnnInference::layer_tile(std::size_t l, const GnnGraph& graph, std::size_t row0, std::size_t rows,
                              const Scratch& s) {
  const int w = width_;
  const PackedLayer& layer = layers_[l];
  k_->gather_messages(graph, row0, rows, y_[l % 2].get(), w, s.operand);
  dense(rows, w, 2 * w, s.operand, 2 * w, layer.self_neighbour.data(), layer.self_neighbour_bf16, 0.0f, s.hidden, w, s);
  k_->bias_gelu(s.hidden, layer.self_bias.data(), rows, w);
  dense(rows, w, w, s.hidden, w, layer.out_weight.data(), layer.out_weight_bf16, 1.0f, h_.get() + row0 * w, w, s);
}

void GnnInference::finish_tile(const float* pending_bias, std::size_t next, std::size_t row0, std::size_t rows,
                               const Scratch& s, float* out) {
  const int w = width_;
  float* h = h_.get() + row0 * w;
  if (next < layers_.size()) {
    const PackedLayer& layer = layers_[next];
    k_->bias_layer_norm(h, pending_bias, rows, w, layer.gamma.data(), layer.beta.data(), layer.eps,
                        y_[next % 2].get() + row0 * w);
    return;
  }
  // Decoder: q = D2 gelu(D1 h + d1) + d2, out = q std + mean.
  k_->add_bias(h, pending_bias, rows, w);
  const int dw = decoder_width_;
  dense(rows, dw, w, h, w, decoder1_weight_.data(), decoder1_bf16_, 0.0f, s.hidden, dw, s);
  k_->bias_gelu(s.hidden, decoder1_bias_.data(), rows, dw);
  k_->decoder_head(s.hidden, rows, dw, decoder2_weight_.data(), decoder2_bias_, normalisation_.output_std,
                   normalisation_.output_mean, out + row0);
  // An increment model's output is the change of p - p_s over the step (gnn_model.hpp).
  if (arch_.predict_increment)
    for (std::size_t r = 0; r < rows; ++r) out[row0 + r] += run_inputs_[(row0 + r) * kGnnInputs + 3];
}

}  // namespace isph
