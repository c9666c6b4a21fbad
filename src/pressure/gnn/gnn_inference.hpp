#pragma once
// A float32 CPU inference engine for the message-passing network of gnn_model.hpp.
//
// Layout: node features are row-major (node, channel). Every dense layer is one single-threaded
// cblas_sgemm per tile of kTileRows consecutive nodes; the tiles are split over the OpenMP threads
// in contiguous chunks (schedule(static)), and the cheap per-node work (bias, GELU, LayerNorm,
// residual, decoder head) runs on the tile while it is still in cache. The aggregation M = A y is
// a CSR SpMM done tile by tile, row-parallel, straight into the tile's GEMM operand [y | M], so
// that S y + B M is a single GEMM with K = 2 width against [S | B] and M never goes to memory.
// It needs every node's y, so a layer reads one y buffer and writes the next layer's into the
// other (double buffering; one barrier per layer).
//
// Deterministic: the tiles are fixed by the node count alone, each tile and each SpMM row is
// computed by one thread in a fixed order, and nothing is reduced across threads, so the output
// does not depend on the thread count. The per-node kernels exist compiled for SSE2 (generic),
// AVX2 and AVX-512; all three do the same float operations in the same order without fused
// multiply-adds, so they give the same bits (the sgemm kernel is OpenBLAS's choice).
//
// No allocation once warm: buffers grow only when a graph has more nodes than capacity() (or more
// threads run than before); allocations() counts those growths.
//
// Precision (GnnPrecision): float32 throughout, or the dense layers whose outputs are a multiple
// of 16 wide, up to 64 (at the default widths the encoder's second layer and the message-passing
// layers; the decoder's 8-wide layer and its head stay float32), with bfloat16 operands and float
// sums (bf16_dense.hpp: AVX512_BF16 where the CPU has it, with
// the AVX-512 kernels; the same bits by plain code otherwise, much slower). Every other step stays
// in float32.
#include <cstddef>
#include <memory>
#include <vector>

#include "pressure/gnn/bf16_dense.hpp"
#include "pressure/gnn/gnn_graph.hpp"
#include "pressure/gnn/gnn_model.hpp"
#include "pressure/gnn/gnn_precision.hpp"

namespace isph {

// Which compiled variant of the per-node kernels runs (not the sgemm's).
enum class GnnKernels { generic, avx2, avx512 };
const char* to_string(GnnKernels k);
bool gnn_kernels_supported(GnnKernels k);  // by this CPU
GnnKernels best_gnn_kernels();             // the widest supported

class GnnInference {
 public:
  // Rows per tile: at width 32 a tile's [y | M] operand is 64 kB and its hidden layer 32 kB, so
  // a tile's working set stays in L2 (128 to 1024 rows measured within noise of each other).
  static constexpr std::size_t kTileRows = 256;

  // Copies and packs the weights; throws std::invalid_argument where check_gnn_model does, or
  // where the CPU cannot run `kernels`.
  explicit GnnInference(const GnnModel& model, GnnKernels kernels = best_gnn_kernels(),
                        GnnPrecision precision = GnnPrecision::fp32);

  // inputs: graph.nodes x kGnnInputs row-major raw (unstandardised) values, in the order of
  // kGnnInputNames; out: graph.nodes raw outputs (p - p_s). The graph must be a valid CSR of
  // graph.nodes nodes (build_gnn_graph's); a graph whose arrays disagree in size throws
  // std::invalid_argument. Not reentrant: one run at a time per object.
  void run(const float* inputs, const GnnGraph& graph, float* out);

  // Grows the buffers to hold n nodes now (optional: run grows them when needed).
  void reserve(std::size_t nodes);

  std::size_t capacity() const { return capacity_; }        // nodes the buffers hold now
  std::size_t allocations() const { return allocations_; }  // how many times the buffers grew
  GnnKernels kernels() const { return kernels_; }
  GnnPrecision precision() const { return precision_; }
  // Whether the bfloat16 products run on AVX512_BF16 (precision bf16 with the AVX-512 kernels on
  // a CPU that has it) rather than in plain code.
  bool bf16_hardware() const { return bf16_hardware_; }
  const GnnArchitecture& architecture() const { return arch_; }

  struct KernelSet;  // the per-node kernels of one instruction set (gnn_inference.cpp)

 private:
  struct FreeDeleter {
    void operator()(float* p) const;
  };
  using Buffer = std::unique_ptr<float[], FreeDeleter>;
  static Buffer allocate(std::size_t floats);

  struct PackedLayer {
    std::vector<float> gamma, beta;  // LayerNorm, width
    float eps = 1e-5f;
    std::vector<float> self_neighbour;  // width x 2 width: row o = [S row o | B row o]
    std::vector<float> self_bias;       // b_S
    std::vector<float> out_weight;      // C, width x width
    std::vector<float> out_bias;        // b_C
    Bf16Weights self_neighbour_bf16, out_weight_bf16;  // precision bf16
  };

  struct Scratch {
    float* operand;        // kTileRows x 2 width: [y | M] of a tile
    float* hidden;         // kTileRows x max(width, decoder width)
    std::uint32_t* pairs;  // kTileRows x width: a bf16 product's operand rounded
  };
  // C (rows x out) = A (rows x in) W^T + beta C: float32's sgemm, or bf16_dense where `wb` is
  // packed (precision bf16 and a shape it takes).
  void dense(std::size_t rows, int out, int in, const float* a, int lda, const float* w, const Bf16Weights& wb,
             float beta, float* c, int ldc, const Scratch& s) const;
  void ensure_threads(std::size_t threads);
  // Stages on the tile [row0, row0 + rows), with the calling thread's scratch.
  void encode_tile(const float* inputs, std::size_t row0, std::size_t rows, const Scratch& s);
  void layer_tile(std::size_t layer, const GnnGraph& graph, std::size_t row0, std::size_t rows, const Scratch& s);
  // h of the tile is complete except for its last bias: adds it, then either the LayerNorm of
  // layer `next` into its y, or (next == layers) the decoder into out.
  void finish_tile(const float* pending_bias, std::size_t next, std::size_t row0, std::size_t rows, const Scratch& s,
                   float* out);

  GnnArchitecture arch_;
  GnnKernels kernels_;
  GnnPrecision precision_;
  bool bf16_hardware_ = false;
  const KernelSet* k_;
  int width_ = 0, decoder_width_ = 0;
  std::vector<float> encoder1_t_;  // W1 transposed: kGnnInputs x width (vectorises over channels)
  std::vector<float> encoder1_bias_, encoder2_weight_, encoder2_bias_;
  Bf16Weights encoder2_bf16_, decoder1_bf16_;  // precision bf16, where the shape allows
  std::vector<PackedLayer> layers_;
  std::vector<float> decoder1_weight_, decoder1_bias_, decoder2_weight_;
  float decoder2_bias_ = 0.0f;
  GnnNormalisation normalisation_;
  const float* run_inputs_ = nullptr;  // the inputs of the run in progress

  std::size_t capacity_ = 0, allocations_ = 0, threads_ = 0;
  Buffer h_;        // capacity x width: the node embedding (residual stream)
  Buffer y_[2];     // capacity x width each: LayerNorm outputs, layer l reads y_[l % 2]
  Buffer scratch_;  // threads x (operand_floats_ + hidden_floats_ + pairs_words_)
  std::size_t operand_floats_ = 0, hidden_floats_ = 0, pairs_words_ = 0;
};

}  // namespace isph
