// GnnInference (float32, GEMM tiles, CSR SpMM) against a plain double-precision forward pass of
// gnn_model.hpp's network, and its promises: no allocation once warm, the same bits on every call
// and every thread count, invalid models rejected.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include "pressure/gnn/bf16_dense.hpp"
#include "pressure/gnn/gnn_graph.hpp"
#include "pressure/gnn/gnn_inference.hpp"
#include "pressure/gnn/gnn_model.hpp"

namespace isph {
namespace {

// Uniform numbers from mt19937 by our own mapping (std::uniform_real_distribution's output is not
// specified across standard libraries).
class Uniform {
 public:
  explicit Uniform(unsigned seed) : rng_(seed) {}
  double operator()(double a, double b) { return a + (b - a) * ((static_cast<double>(rng_()) + 0.5) / 4294967296.0); }

 private:
  std::mt19937 rng_;
};

// Weights uniform in +-sqrt(3 / in) (unit variance of a pre-activation fed unit-variance inputs),
// so every activation stays O(1) and GELU's curvature is exercised; a non-trivial normalisation.
GnnModel random_model(const GnnArchitecture& arch, unsigned seed) {
  GnnModel m = make_gnn_model_shapes(arch);
  Uniform u(seed);
  auto fill = [&](DenseLayer& d) {
    const double a = std::sqrt(3.0 / d.in);
    for (float& w : d.weight) w = static_cast<float>(u(-a, a));
    for (float& b : d.bias) b = static_cast<float>(u(-0.5, 0.5));
  };
  fill(m.encoder1), fill(m.encoder2), fill(m.decoder1), fill(m.decoder2);
  for (MessagePassingLayer& mp : m.layers) {
    for (float& g : mp.norm.gamma) g = static_cast<float>(u(0.5, 1.5));
    for (float& b : mp.norm.beta) b = static_cast<float>(u(-0.3, 0.3));
    fill(mp.self), fill(mp.neighbour), fill(mp.out);
  }
  m.normalisation.input_mean = {0.1f, -0.2f, 5.0f, 100.0f};
  m.normalisation.input_std = {0.05f, 0.08f, 2.0f, 300.0f};
  m.normalisation.output_mean = 3.0f;
  m.normalisation.output_std = 2.5f;
  return m;
}

struct Points {
  std::vector<double> x, y;
  std::size_t size() const { return x.size(); }
};

// nx x ny lattice points of spacing dx, each moved by up to +-0.2 dx in x and y.
Points jittered_lattice(int nx, int ny, double dx, unsigned seed) {
  Uniform u(seed);
  Points p;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      p.x.push_back((i + u(-0.2, 0.2)) * dx);
      p.y.push_back((j + u(-0.2, 0.2)) * dx);
    }
  return p;
}

// Raw inputs spread over about +-1.7 standard deviations around the model's means.
std::vector<float> random_inputs(const GnnModel& m, std::size_t n, unsigned seed) {
  Uniform u(seed);
  std::vector<float> in(n * kGnnInputs);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < kGnnInputs; ++k)
      in[i * kGnnInputs + k] =
          static_cast<float>(m.normalisation.input_mean[k] + m.normalisation.input_std[k] * u(-1.7, 1.7));
  return in;
}

// The forward pass of gnn_model.hpp, written out plainly in double precision.
std::vector<double> reference_forward(const GnnModel& m, const std::vector<float>& inputs, const GnnGraph& g) {
  using Matrix = std::vector<std::vector<double>>;  // [node][channel]
  const std::size_t n = g.nodes;
  auto gelu = [](double x) { return 0.5 * x * (1.0 + std::tanh(std::sqrt(2.0 / M_PI) * (x + 0.044715 * x * x * x))); };
  auto linear = [&](const DenseLayer& d, const Matrix& x) {
    Matrix y(n, std::vector<double>(d.out));
    for (std::size_t i = 0; i < n; ++i)
      for (int o = 0; o < d.out; ++o) {
        double s = d.bias.empty() ? 0.0 : d.bias[o];
        for (int k = 0; k < d.in; ++k) s += static_cast<double>(d.weight[o * d.in + k]) * x[i][k];
        y[i][o] = s;
      }
    return y;
  };
  auto apply_gelu = [&](Matrix x) {
    for (auto& row : x)
      for (double& v : row) v = gelu(v);
    return x;
  };
  Matrix f(n, std::vector<double>(kGnnInputs));
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < kGnnInputs; ++k)
      f[i][k] = (inputs[i * kGnnInputs + k] - static_cast<double>(m.normalisation.input_mean[k])) / m.normalisation.input_std[k];
  Matrix h = linear(m.encoder2, apply_gelu(linear(m.encoder1, f)));
  const int w = m.arch.width;
  for (const MessagePassingLayer& mp : m.layers) {
    Matrix y(n, std::vector<double>(w)), agg(n, std::vector<double>(w, 0.0));
    for (std::size_t i = 0; i < n; ++i) {
      double mean = 0.0, var = 0.0;
      for (double v : h[i]) mean += v / w;
      for (double v : h[i]) var += (v - mean) * (v - mean) / w;
      for (int c = 0; c < w; ++c) y[i][c] = (h[i][c] - mean) / std::sqrt(var + mp.norm.eps) * mp.norm.gamma[c] + mp.norm.beta[c];
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t e = g.offset[i]; e < g.offset[i + 1]; ++e)
        for (int c = 0; c < w; ++c) agg[i][c] += static_cast<double>(g.weight[e]) * y[g.column[e]][c];
    Matrix pre = linear(mp.self, y);
    const Matrix from_neighbours = linear(mp.neighbour, agg);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < w; ++c) pre[i][c] += from_neighbours[i][c];
    const Matrix update = linear(mp.out, apply_gelu(pre));
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < w; ++c) h[i][c] += update[i][c];
  }
  const Matrix q = linear(m.decoder2, apply_gelu(linear(m.decoder1, h)));
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = q[i][0] * m.normalisation.output_std + m.normalisation.output_mean;
  return out;
}

// Largest |out - ref| / (|ref| + output_std). The float32 engine rounds at unit roundoff
// u = 6e-8; a dot product of K <= 64 terms of random sign loses about sqrt(K) u = 5e-7 relative,
// and about ten such stages run in series (encoder 2, per layer LayerNorm, SpMM and 2 GEMMs,
// decoder 2) with O(1) gain each, plus a few ulp from the rational tanh: a few 1e-6 expected,
// 1e-5 allowed. The output_std term measures near-zero outputs against the network's own output
// scale (q is O(1) in standardised units), where a pure relative error would be meaningless.
double max_relative_error(const std::vector<float>& out, const std::vector<double>& ref, const GnnModel& m) {
  double worst = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i)
    worst = std::max(worst, std::abs(out[i] - ref[i]) / (std::abs(ref[i]) + m.normalisation.output_std));
  return worst;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Sets the OpenMP thread count for a scope and restores it.
class ThreadCount {
 public:
  explicit ThreadCount(int n) : saved_(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~ThreadCount() { omp_set_num_threads(saved_); }

 private:
  int saved_;
};

constexpr double kDx = 0.01;
constexpr double kTolerance = 1e-5;

void expect_matches_reference(const GnnArchitecture& arch, int nx, int ny, unsigned seed) {
  const GnnModel model = random_model(arch, seed);
  const Points pts = jittered_lattice(nx, ny, kDx, seed + 1);
  const std::vector<float> in = random_inputs(model, pts.size(), seed + 2);
  GnnInference engine(model);
  for (const bool normalised : {false, true}) {
    GnnGraph g;
    build_gnn_graph(pts.x.data(), pts.y.data(), pts.size(), arch.r0_over_dx * kDx, normalised, g);
    ASSERT_GT(g.edges(), 4 * pts.size());  // about 8 neighbours each: the aggregation matters
    std::vector<float> out(pts.size());
    engine.run(in.data(), g, out.data());
    const std::vector<double> ref = reference_forward(model, in, g);
    double spread = 0.0;
    for (double r : ref) spread = std::max(spread, std::abs(r - model.normalisation.output_mean));
    EXPECT_GT(spread, 0.1 * model.normalisation.output_std);  // the outputs are not all the same
    const double err = max_relative_error(out, ref, model);
    EXPECT_LT(err, kTolerance) << "normalised = " << normalised;
    std::printf("[ info ] width %d, %d layers, %zu nodes, %zu edges, normalised %d: max relative error %.2e\n",
                arch.width, arch.layers, g.nodes, g.edges(), normalised, err);
  }
}

TEST(GnnInference, MatchesDoublePrecisionReference) {
  expect_matches_reference(GnnArchitecture{}, 20, 10, 11);  // width 32, 2 layers: 200 nodes, one tile
}

TEST(GnnInference, MatchesReferenceOverManyTilesAndOtherShapes) {
  // 3 200 nodes: thirteen tiles, the last partial; a width other than 32 takes the generic SpMM.
  expect_matches_reference(GnnArchitecture{}, 64, 50, 21);
  GnnArchitecture other;
  other.width = 24, other.layers = 3, other.decoder_width = 5;
  expect_matches_reference(other, 30, 20, 31);
  GnnArchitecture no_layers;
  no_layers.layers = 0;
  expect_matches_reference(no_layers, 20, 10, 41);
}

TEST(GnnInference, NoAllocationOnceWarmAndSameBits) {
  const ThreadCount threads(2);
  const GnnModel model = random_model(GnnArchitecture{}, 5);
  const Points pts = jittered_lattice(20, 10, kDx, 6);
  const std::vector<float> in = random_inputs(model, pts.size(), 7);
  GnnGraph g;
  build_gnn_graph(pts.x.data(), pts.y.data(), pts.size(), 1.7 * kDx, true, g);
  GnnInference engine(model);
  EXPECT_EQ(engine.capacity(), 0u);
  std::vector<float> first(pts.size()), second(pts.size());
  engine.run(in.data(), g, first.data());
  const std::size_t allocations = engine.allocations();
  EXPECT_GE(engine.capacity(), pts.size());
  engine.run(in.data(), g, second.data());
  EXPECT_EQ(engine.allocations(), allocations);
  EXPECT_TRUE(same_bits(first, second));

  // A smaller graph (the first 150 points) fits the buffers, and gives what a fresh engine gives.
  const std::size_t m = 150;
  GnnGraph small;
  build_gnn_graph(pts.x.data(), pts.y.data(), m, 1.7 * kDx, true, small);
  std::vector<float> warm(m), fresh(m);
  engine.run(in.data(), small, warm.data());
  EXPECT_EQ(engine.allocations(), allocations);
  GnnInference(model).run(in.data(), small, fresh.data());
  EXPECT_TRUE(same_bits(warm, fresh));
}

TEST(GnnInference, SameBitsOnEveryThreadCount) {
  const GnnModel model = random_model(GnnArchitecture{}, 8);
  const Points pts = jittered_lattice(64, 50, kDx, 9);  // 3 200 nodes, thirteen tiles
  const std::vector<float> in = random_inputs(model, pts.size(), 10);
  GnnGraph g;
  build_gnn_graph(pts.x.data(), pts.y.data(), pts.size(), 1.7 * kDx, true, g);
  GnnInference engine(model);
  std::vector<std::vector<float>> out;
  for (const int t : {1, 2, 3}) {
    const ThreadCount threads(t);
    out.emplace_back(pts.size());
    engine.run(in.data(), g, out.back().data());
  }
  EXPECT_TRUE(same_bits(out[0], out[1]));
  EXPECT_TRUE(same_bits(out[0], out[2]));
}

TEST(GnnGraph, MatchesABruteForceSearchOnEveryThreadCount) {
  // Every row: the other points closer than r0, by index, weighted r0/r - 1 (divided by the row's
  // sum when normalised), exactly as a brute-force double loop writes them; and the same arrays
  // from 1, 2 and 3 threads (the rows are built in parallel).
  const Points pts = jittered_lattice(40, 30, kDx, 12);
  const double r0 = 1.7 * kDx;
  for (const bool normalised : {false, true}) {
    GnnGraph expected;
    expected.nodes = pts.size();
    expected.offset.assign(1, 0);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      std::vector<std::pair<std::uint32_t, float>> row;
      for (std::size_t j = 0; j < pts.size(); ++j) {
        const double dx = pts.x[i] - pts.x[j], dy = pts.y[i] - pts.y[j], r2 = dx * dx + dy * dy;
        if (j != i && r2 < r0 * r0 && r2 > 0.0)
          row.emplace_back(static_cast<std::uint32_t>(j), static_cast<float>(r0 / std::sqrt(r2) - 1.0));
      }
      double sum = 0.0;
      for (const auto& e : row) sum += e.second;
      const double scale = normalised && sum > 0.0 ? 1.0 / sum : 1.0;
      for (const auto& e : row) {
        expected.column.push_back(e.first);
        expected.weight.push_back(static_cast<float>(e.second * scale));
      }
      expected.offset.push_back(static_cast<std::uint32_t>(expected.column.size()));
    }
    ASSERT_GT(expected.edges(), 4 * pts.size());
    for (const int t : {1, 2, 3}) {
      const ThreadCount threads(t);
      GnnGraph g;
      build_gnn_graph(pts.x.data(), pts.y.data(), pts.size(), r0, normalised, g);
      EXPECT_EQ(g.nodes, expected.nodes);
      EXPECT_EQ(g.offset, expected.offset) << t << " threads";
      EXPECT_EQ(g.column, expected.column) << t << " threads";
      EXPECT_TRUE(same_bits(g.weight, expected.weight)) << t << " threads";
    }
  }
}

TEST(GnnInference, SameBitsFromEveryKernelVariant) {
  // The AVX2 and AVX-512 builds of the per-node kernels must round exactly as the generic one.
  const GnnModel model = random_model(GnnArchitecture{}, 14);
  GnnArchitecture odd;  // width 24: the generic aggregation and the vector loops' remainders
  odd.width = 24, odd.decoder_width = 5;
  const GnnModel odd_model = random_model(odd, 15);
  const Points pts = jittered_lattice(40, 30, kDx, 16);
  const std::vector<float> in = random_inputs(model, pts.size(), 17);
  GnnGraph g;
  build_gnn_graph(pts.x.data(), pts.y.data(), pts.size(), 1.7 * kDx, true, g);
  for (const GnnModel* m : {&model, &odd_model}) {
    std::vector<float> generic(pts.size());
    GnnInference(*m, GnnKernels::generic).run(in.data(), g, generic.data());
    for (const GnnKernels k : {GnnKernels::avx2, GnnKernels::avx512}) {
      if (!gnn_kernels_supported(k)) {
        std::printf("[ info ] this CPU has no %s: not compared\n", to_string(k));
        continue;
      }
      std::vector<float> out(pts.size());
      GnnInference(*m, k).run(in.data(), g, out.data());
      EXPECT_TRUE(same_bits(generic, out)) << to_string(k) << ", width " << m->arch.width;
    }
  }
}

TEST(GnnInference, RejectsInvalidModelAndGraph) {
  GnnModel bad = random_model(GnnArchitecture{}, 12);
  bad.layers[1].neighbour.weight.pop_back();
  EXPECT_THROW(GnnInference{bad}, std::invalid_argument);
  GnnModel bad_std = random_model(GnnArchitecture{}, 12);
  bad_std.normalisation.input_std[2] = 0.0f;
  EXPECT_THROW(GnnInference{bad_std}, std::invalid_argument);

  GnnInference engine(random_model(GnnArchitecture{}, 13));
  GnnGraph g;
  g.nodes = 3;
  g.offset = {0, 0, 0};  // one entry short
  std::vector<float> in(3 * kGnnInputs, 0.0f), out(3);
  EXPECT_THROW(engine.run(in.data(), g, out.data()), std::invalid_argument);
}

// ---- The frame's pressure scale (GnnArchitecture::frame_pressure_scale) ------------------------

TEST(GnnPressureScale, IsTheRmsOfThePreviousPressureWithoutOutliersAtLeastItsFloor) {
  // Channel 3 holds p_previous - p_s; the frame's largest p_s is 1 000 Pa, so 1e9 Pa is an outlier
  // (above 20 times it) and is left out: rms(3, -4, 0) = sqrt(25 / 3).
  std::vector<float> in(4 * kGnnInputs, 0.0f);
  const float p[4] = {3.0f, -4.0f, 0.0f, 1e9f};
  for (int i = 0; i < 4; ++i) in[i * kGnnInputs + 3] = p[i];
  EXPECT_DOUBLE_EQ(gnn_pressure_scale(in.data(), 4, 1000.0), std::sqrt(25.0 / 3.0));
  // Near rest the floor holds: 1e-3 of the largest p_s (10 Pa here) against an rms of 5 Pa.
  for (int i = 0; i < 4; ++i) in[i * kGnnInputs + 3] = i % 2 ? 5.0f : -5.0f;
  EXPECT_DOUBLE_EQ(gnn_pressure_scale(in.data(), 4, 1e4), 10.0);
  // Nothing to take a scale from: 1 Pa.
  for (float& v : in) v = 0.0f;
  EXPECT_EQ(gnn_pressure_scale(in.data(), 4, 0.0), 1.0);

  // Applied: gamma to gamma dx^2 / s and p to p / s, u* left alone; a model without it is untouched.
  std::vector<float> frame = {0.5f, -0.25f, 8.0e4f, 30.0f, 0.1f, 0.2f, -2.0e4f, -40.0f};
  const std::vector<float> raw = frame;
  GnnArchitecture plain, scaled;
  scaled.frame_pressure_scale = true;
  EXPECT_EQ(apply_gnn_pressure_scale(plain, frame.data(), 2, 0.01, 1000.0), 1.0);
  EXPECT_EQ(frame, raw);
  const double s = apply_gnn_pressure_scale(scaled, frame.data(), 2, 0.01, 1000.0);
  EXPECT_DOUBLE_EQ(s, std::sqrt((30.0 * 30.0 + 40.0 * 40.0) / 2.0));  // 35.36 Pa
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(frame[i * kGnnInputs + 0], raw[i * kGnnInputs + 0]);
    EXPECT_EQ(frame[i * kGnnInputs + 1], raw[i * kGnnInputs + 1]);
    EXPECT_FLOAT_EQ(frame[i * kGnnInputs + 2], static_cast<float>(raw[i * kGnnInputs + 2] * 1e-4 / s));
    EXPECT_FLOAT_EQ(frame[i * kGnnInputs + 3], static_cast<float>(raw[i * kGnnInputs + 3] / s));
  }
}

TEST(GnnPressureScale, TheNetworksPressureScalesWithTheFramesPressure) {
  // With the frame's scale taken out, a frame whose gamma and p_previous - p_s (and p_s) are four
  // times another's gets four times its output, to the bit (a power of two commutes with every
  // rounding on the way); without it the network's map is not homogeneous.
  GnnArchitecture arch;
  arch.frame_pressure_scale = true;
  const GnnModel model = random_model(arch, 14);
  const Points pts = jittered_lattice(20, 10, kDx, 15);
  GnnGraph g;
  build_gnn_graph(pts.x.data(), pts.y.data(), pts.size(), 1.7 * kDx, false, g);
  const std::size_t n = pts.size();
  std::vector<float> base = random_inputs(random_model(GnnArchitecture{}, 16), n, 17);
  std::vector<float> four = base;
  for (std::size_t i = 0; i < n; ++i) four[i * kGnnInputs + 2] *= 4.0f, four[i * kGnnInputs + 3] *= 4.0f;
  auto pressure = [&](const GnnModel& m, std::vector<float> in, double p_s_max) {
    const double s = apply_gnn_pressure_scale(m.arch, in.data(), n, kDx, p_s_max);
    std::vector<float> out(n);
    GnnInference(m).run(in.data(), g, out.data());
    std::vector<double> p(n);
    for (std::size_t i = 0; i < n; ++i) p[i] = out[i] * s;
    return p;
  };
  const std::vector<double> p1 = pressure(model, base, 2000.0), p4 = pressure(model, four, 8000.0);
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(p4[i], 4.0 * p1[i]) << "node " << i;
  GnnModel unscaled = model;
  unscaled.arch.frame_pressure_scale = false;
  const std::vector<double> q1 = pressure(unscaled, base, 2000.0), q4 = pressure(unscaled, four, 8000.0);
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(q4[i] - 4.0 * q1[i]) / (std::abs(q1[i]) + 1.0));
  EXPECT_GT(worst, 0.01);
}

}  // namespace
}  // namespace isph

namespace isph {
namespace {

// ---- The bfloat16 precision (bf16_dense.hpp, GnnPrecision::bf16) ---------------------------------

// Largest |C - C_ref| over sum_k |a_k w_k| of its row and column: the error of a dot product
// against the sum of its terms' magnitudes, which bounds it whatever the cancellation.
double dense_error(std::size_t rows, int out, int in, const std::vector<float>& a, const std::vector<float>& w,
                   const std::vector<float>& c0, float beta, const std::vector<float>& c, bool rounded) {
  const auto value = [&](float x) { return rounded ? static_cast<double>(from_bf16(to_bf16(x))) : static_cast<double>(x); };
  double worst = 0.0;
  for (std::size_t r = 0; r < rows; ++r)
    for (int o = 0; o < out; ++o) {
      double s = beta * c0[r * out + o], m = std::abs(beta * c0[r * out + o]);
      for (int k = 0; k < in; ++k) {
        s += value(a[r * in + k]) * value(w[o * in + k]);
        m += std::abs(static_cast<double>(a[r * in + k]) * w[o * in + k]);
      }
      worst = std::max(worst, std::abs(c[r * out + o] - s) / m);
    }
  return worst;
}

TEST(Bf16Dense, IsTheFloatSumOfTheRoundedOperandsProductsOnEveryPath) {
  // Against the exact products of the operands rounded to bfloat16, summed in double: the float
  // sum of in + 1 terms is within (in + 1) u = 65 x 6e-8 of the terms' magnitudes. Against the
  // operands themselves: rounding each to 8 significant bits moves it by at most 2^-9 of itself,
  // a product by at most 2^-8 of itself (plus the float sum): 2^-8 + 65 u. The instruction and the
  // plain code must give the same bits (shapes with every block count, rows that leave a partial
  // block, an input width with a 16-wide and a scalar remainder, beta 0 and 1).
  const bool hardware = bf16_hardware_supported();
  if (!hardware) std::printf("[ info ] this CPU has no AVX512_BF16: the plain code alone is checked\n");
  Uniform u(51);
  for (const int out : {16, 32, 48, 64})
    for (const int in : {64, 32, 50})
      for (const float beta : {0.0f, 1.0f}) {
        const std::size_t rows = 23;
        std::vector<float> a(rows * in), w(static_cast<std::size_t>(out) * in), c0(rows * out);
        for (float& x : a) x = static_cast<float>(u(-2.0, 2.0));
        for (float& x : w) x = static_cast<float>(u(-0.3, 0.3));
        for (float& x : c0) x = static_cast<float>(u(-1.0, 1.0));
        const Bf16Weights packed = pack_bf16_weights(w.data(), out, in);
        std::vector<std::uint32_t> pairs(rows * in / 2);
        std::vector<float> plain = c0, fast = c0;
        bf16_dense(rows, a.data(), in, packed, beta, plain.data(), out, pairs.data(), false);
        EXPECT_LT(dense_error(rows, out, in, a, w, c0, beta, plain, true), (in + 1) * 6e-8) << out << " x " << in;
        EXPECT_LT(dense_error(rows, out, in, a, w, c0, beta, plain, false), std::ldexp(1.0, -8) + (in + 1) * 6e-8);
        if (!hardware) continue;
        bf16_dense(rows, a.data(), in, packed, beta, fast.data(), out, pairs.data(), true);
        EXPECT_TRUE(same_bits(plain, fast)) << out << " x " << in << ", beta " << beta;
      }
}

TEST(Bf16Dense, PlainCodeFlushesTinyValuesAsTheInstruction) {
  // Operands of about 2^-63 and sums of about 2^-126: products below the smallest normal float,
  // denormal operands and C values, and sums that fall into the denormal range. The instruction
  // and the plain code must still give the same bits.
  if (!bf16_hardware_supported()) {
    std::printf("[ info ] this CPU has no AVX512_BF16: nothing to compare\n");
    return;
  }
  Uniform u(57);
  const int out = 32, in = 64;
  const std::size_t rows = 13;
  std::vector<float> a(rows * in), w(static_cast<std::size_t>(out) * in), c0(rows * out);
  const auto tiny = [&](double lo_exp, double hi_exp) {
    const double m = std::ldexp(1.0, static_cast<int>(std::floor(u(lo_exp, hi_exp))));
    return static_cast<float>((u(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * m * u(1.0, 2.0));
  };
  for (float& x : a) x = tiny(-66.0, -60.0);
  for (float& x : w) x = tiny(-66.0, -60.0);
  for (float& x : c0) x = tiny(-128.0, -124.0);
  const Bf16Weights packed = pack_bf16_weights(w.data(), out, in);
  std::vector<std::uint32_t> pairs(rows * in / 2);
  std::size_t denormal_products = 0;
  for (std::size_t r = 0; r < rows; ++r)
    for (int k = 0; k < in; ++k) denormal_products += std::abs(from_bf16(to_bf16(a[r * in + k])) * from_bf16(to_bf16(w[k]))) < FLT_MIN;
  ASSERT_GT(denormal_products, 100u);
  for (const float beta : {0.0f, 1.0f}) {
    std::vector<float> plain = c0, fast = c0;
    bf16_dense(rows, a.data(), in, packed, beta, plain.data(), out, pairs.data(), false);
    bf16_dense(rows, a.data(), in, packed, beta, fast.data(), out, pairs.data(), true);
    EXPECT_TRUE(same_bits(plain, fast)) << "beta " << beta;
  }
}

TEST(Bf16Dense, RoundsAsTheInstruction) {
  // Nearest even (ties to the even 8-bit significand), denormals to signed zero, NaN made quiet,
  // the largest float to infinity.
  EXPECT_EQ(to_bf16(1.0f + 1.0f / 256), 0x3f80);
  EXPECT_EQ(to_bf16(1.0f + 3.0f / 256), 0x3f82);
  EXPECT_EQ(to_bf16(1e-39f), 0x0000);
  EXPECT_EQ(to_bf16(-1e-39f), 0x8000);
  EXPECT_EQ(to_bf16(std::bit_cast<float>(0x7f800001u)), 0x7fc0);
  EXPECT_EQ(to_bf16(std::bit_cast<float>(0x7f7fffffu)), 0x7f80);
  EXPECT_EQ(from_bf16(0x3f82), 1.0f + 2.0f / 128);
}

TEST(GnnInference, Bf16IsWithinItsRoundingOfTheReferenceAndTheSameOnEveryPath) {
  // The dense layers of width-32 outputs (the encoder's second, two per message-passing layer)
  // in bfloat16: each moves its output by at most 2^-8 of its terms' magnitudes (above), O(1) of
  // the output's own scale for these unit-variance activations, and five of them run in series
  // with O(1) gain: 5 x 2^-8 = 0.02 of the output scale allowed against the double reference.
  // The same bits from the AVX-512 kernels (the instruction) and the generic ones (plain code),
  // and on every thread count.
  const GnnModel model = random_model(GnnArchitecture{}, 61);
  const Points pts = jittered_lattice(64, 50, kDx, 62);
  const std::vector<float> in = random_inputs(model, pts.size(), 63);
  GnnGraph g;
  build_gnn_graph(pts.x.data(), pts.y.data(), pts.size(), 1.7 * kDx, false, g);
  std::vector<float> generic(pts.size());
  GnnInference plain(model, GnnKernels::generic, GnnPrecision::bf16);
  EXPECT_FALSE(plain.bf16_hardware());
  plain.run(in.data(), g, generic.data());
  const std::vector<double> ref = reference_forward(model, in, g);
  const double err = max_relative_error(generic, ref, model);
  std::vector<float> fp32(pts.size());
  GnnInference(model).run(in.data(), g, fp32.data());
  const double err32 = max_relative_error(fp32, ref, model);
  std::printf("[ info ] bf16: max relative error %.2e (float32 %.2e)\n", err, err32);
  EXPECT_LT(err, 5 * std::ldexp(1.0, -8));
  EXPECT_GT(err, 10 * err32);  // the bfloat16 path did run
  if (!gnn_kernels_supported(GnnKernels::avx512)) return;
  GnnInference fast(model, GnnKernels::avx512, GnnPrecision::bf16);
  EXPECT_EQ(fast.bf16_hardware(), bf16_hardware_supported());
  for (const int threads : {1, 2, 3}) {
    const ThreadCount scope(threads);
    std::vector<float> out(pts.size());
    fast.run(in.data(), g, out.data());
    EXPECT_TRUE(same_bits(generic, out)) << threads << " threads";
  }
}

}  // namespace
}  // namespace isph
