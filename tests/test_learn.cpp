// The trainer's pieces: the message-passing operation's gradients, the network against the
// inference engine on real frames, and model files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "cases/case_config.hpp"
#include "dataset/trajectory.hpp"
#include "io/hdf5_file.hpp"
#include "io/model_file.hpp"
#include "learn/gnn_network.hpp"
#include "learn/message_passing.hpp"
#include "learn/training_data.hpp"
#include "pressure/gnn/gnn_inference.hpp"

namespace fs = std::filesystem;
using isph::learn::GraphTensors;

namespace {

// Points of a lattice of spacing dx jittered by up to 30 % of dx.
std::vector<float> jittered_points(int nx, int ny, double dx, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5; };
  std::vector<float> xy;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      xy.push_back(static_cast<float>((i + 0.6 * u()) * dx));
      xy.push_back(static_cast<float>((j + 0.6 * u()) * dx));
    }
  return xy;
}

GraphTensors random_graph(bool normalised, std::size_t* nodes = nullptr) {
  const auto xy = jittered_points(9, 7, 0.1, 11);
  isph::GnnGraph g;
  isph::build_gnn_graph(xy.data(), xy.size() / 2, 1.7 * 0.1, normalised, g);
  if (nodes) *nodes = g.nodes;
  return isph::learn::to_tensors(g);
}

double max_abs(const torch::Tensor& t) { return t.abs().max().item<double>(); }

}  // namespace

TEST(MessagePassing, MatchesThePerEdgeComputationForwardAndBackward) {
  for (bool normalised : {false, true}) {
    const GraphTensors g = random_graph(normalised);
    torch::manual_seed(3);
    const torch::Tensor h0 = torch::randn({g.nodes, 5});
    const torch::Tensor c = torch::randn({g.nodes, 5});
    torch::Tensor a = h0.clone().requires_grad_(true), b = h0.clone().requires_grad_(true);
    const torch::Tensor ma = isph::learn::aggregate(a, g), mb = isph::learn::aggregate_per_edge(b, g);
    // Both sum the same few (< 10) float products per entry: equal to float rounding.
    EXPECT_LT(max_abs(ma - mb), 1e-5 * max_abs(mb)) << "normalised " << normalised;
    (ma * c).sum().backward();
    (mb * c).sum().backward();
    EXPECT_LT(max_abs(a.grad() - b.grad()), 1e-5 * max_abs(b.grad())) << "normalised " << normalised;
  }
}

TEST(MessagePassing, GradientEqualsFiniteDifferences) {
  // L(h) = sum_i c_i . (A h)_i is linear in h, so a central difference is exact up to rounding:
  // in double precision (the operation is float32, so the comparison is at float precision).
  for (bool normalised : {false, true}) {
    const GraphTensors g = random_graph(normalised);
    torch::manual_seed(4);
    const torch::Tensor h = torch::randn({g.nodes, 3}).requires_grad_(true);
    const torch::Tensor c = torch::randn({g.nodes, 3});
    (isph::learn::aggregate(h, g) * c).sum().backward();
    const torch::Tensor grad = h.grad();
    auto loss = [&](const torch::Tensor& x) { return (isph::learn::aggregate(x, g) * c).sum().item<double>(); };
    const double eps = 0.5;  // linear: any step is exact; a large one keeps float rounding small against it
    for (int probe = 0; probe < 12; ++probe) {
      const std::int64_t i = (probe * 37) % g.nodes, k = probe % 3;
      torch::Tensor hp = h.detach().clone(), hm = h.detach().clone();
      hp[i][k] += eps;
      hm[i][k] -= eps;
      const double fd = (loss(hp) - loss(hm)) / (2 * eps);
      EXPECT_NEAR(grad[i][k].item<double>(), fd, 1e-4 * (1.0 + std::abs(fd))) << "node " << i << " normalised " << normalised;
    }
  }
}

TEST(MessagePassing, RejectsAnAsymmetricGraph) {
  isph::GnnGraph g;
  g.nodes = 2;
  g.offset = {0, 1, 1};
  g.column = {1};
  g.weight = {1.0f};
  EXPECT_THROW(isph::learn::to_tensors(g), std::invalid_argument);
}

TEST(GnnInference, EqualsTheLibtorchForwardOnRealFrames) {
  // Frames of a small dam break, ISPH_CQ, and a network with random weights and the frames' own
  // normalisation: the engine (float32, BLAS) and libtorch (float32) compute the same sums in
  // different orders; over widths of 32 that leaves differences of a few float ulps (~1e-6).
  const isph::CaseConfig config = isph::load_case(std::string(ISPH_CASES_DIR) + "/dam_break_zhang_s31.toml",
                                                  {"resolution.dx=0.04", "solver.scheme=\"cq\"", "time.end=0.2", "time.output_interval=0.0"});
  const isph::Trajectory t = isph::record_trajectory(config, 3, 0.05);
  for (int mode = 0; mode < 3; ++mode) {
    const bool normalised = mode == 1;
    isph::GnnArchitecture arch;
    arch.normalised_aggregation = normalised;
    arch.predict_increment = mode == 2;
    torch::manual_seed(5 + mode);
    isph::learn::GnnNetwork net(arch);
    isph::GnnNormalisation z;
    z.input_mean = {0.1f, -0.2f, -30.0f, 100.0f};
    z.input_std = {0.3f, 0.3f, 200.0f, 700.0f};
    z.output_mean = 250.0f, z.output_std = 800.0f;
    isph::GnnInference engine(isph::learn::to_model(net, z));
    for (std::size_t f = 0; f < t.frames; ++f) {
      const std::size_t n = t.n_fluid;
      std::vector<float> raw(n * 4), out(n);
      torch::Tensor x = torch::empty({static_cast<std::int64_t>(n), 4}), previous = torch::empty({static_cast<std::int64_t>(n)});
      for (std::size_t i = 0; i < n; ++i) {
        const auto v = t.gnn_inputs(f, i);
        for (int c = 0; c < 4; ++c) raw[i * 4 + c] = v[c], x[i][c] = (v[c] - z.input_mean[c]) / z.input_std[c];
        previous[i] = v[3];
      }
      isph::GnnGraph g;
      isph::build_gnn_graph(t.position.data() + t.at(f, 0) * 2, n, arch.r0_over_dx * t.dx, normalised, g);
      engine.run(raw.data(), g, out.data());
      torch::NoGradGuard no_grad;
      torch::Tensor ref = net->forward(x, isph::learn::to_tensors(g)) * z.output_std + z.output_mean;
      if (arch.predict_increment) ref = ref + previous;
      const torch::Tensor got = torch::from_blob(out.data(), {static_cast<std::int64_t>(n)}, torch::kFloat32);
      EXPECT_LT(max_abs(got - ref), 1e-5 * max_abs(ref)) << "frame " << f << " mode " << mode;
    }
  }
}

TEST(ModelFile, RoundTripAndClearErrors) {
  const fs::path dir = fs::temp_directory_path() / "isph_test_model";
  fs::create_directories(dir);
  isph::GnnArchitecture arch;
  arch.width = 16, arch.layers = 3, arch.r0_over_dx = 2.0;
  torch::manual_seed(1);
  isph::learn::GnnNetwork net(arch);
  isph::GnnNormalisation z;
  z.input_std = {1, 2, 3, 4};
  z.output_std = 5;
  isph::ModelRecord r;
  r.model = isph::learn::to_model(net, z);
  r.dx = 0.02;
  r.metrics = R"({"test_rel_l2": 0.05})";
  const std::string path = (dir / "model.h5").string();
  isph::write_model_file(path, r);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const isph::ModelRecord back = isph::read_model_file(path);
  EXPECT_EQ(back.model.arch.width, 16);
  EXPECT_EQ(back.model.arch.layers, 3);
  EXPECT_DOUBLE_EQ(back.dx, 0.02);
  EXPECT_EQ(back.metrics, r.metrics);
  EXPECT_EQ(back.model.layers[2].neighbour.weight, r.model.layers[2].neighbour.weight);
  EXPECT_EQ(back.model.decoder2.bias, r.model.decoder2.bias);
  // A network loaded from the file computes what the original does.
  isph::learn::GnnNetwork again(arch);
  isph::learn::load_model(again, back.model);
  const GraphTensors g = random_graph(false);
  const torch::Tensor x = torch::randn({g.nodes, 4});
  EXPECT_EQ(max_abs(again->forward(x, g) - net->forward(x, g)), 0.0);

  // The frame's pressure scale round-trips, and a file written before the option (without the
  // attribute) reads as a model without it.
  EXPECT_FALSE(back.model.arch.frame_pressure_scale);
  r.model.arch.frame_pressure_scale = true;
  isph::write_model_file(path, r);
  EXPECT_TRUE(isph::read_model_file(path).model.arch.frame_pressure_scale);
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t a = H5Gopen2(f, "architecture", H5P_DEFAULT);
    ASSERT_GE(H5Adelete(a, "pressure_scale"), 0);
    H5Gclose(a);
    H5Fclose(f);
  }
  EXPECT_FALSE(isph::open_hdf5_file(path).open_group("architecture").has_attribute("pressure_scale"));
  EXPECT_FALSE(isph::read_model_file(path).model.arch.frame_pressure_scale);

  auto error_of = [](const std::string& p) {
    try {
      isph::read_model_file(p);
    } catch (const isph::ModelFileError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of((dir / "missing.h5").string()).find("no such file"), std::string::npos);
  std::ofstream(dir / "text.h5") << "not a model\n";
  EXPECT_NE(error_of((dir / "text.h5").string()).find("not an HDF5 file"), std::string::npos);
  {
    // A model for other inputs: the same layout with a different input list.
    auto f = isph::create_hdf5_file((dir / "other_inputs.h5").string());
    f.set_attribute("format", std::string("isph-gnn-pressure-model"));
    f.set_attribute("format_version", std::int64_t{1});
    f.set_attribute("inputs", std::string("u_star,v_star,pressure"));
  }
  const std::string e = error_of((dir / "other_inputs.h5").string());
  EXPECT_NE(e.find("other_inputs.h5"), std::string::npos) << e;
  EXPECT_NE(e.find("u_star,v_star,pressure"), std::string::npos) << e;
}

TEST(TrainingData, WallWeightsFollowEq21) {
  const double dx = 0.02;
  EXPECT_EQ(isph::learn::wall_loss_weight(true, 0.01, dx), 0.0f);
  EXPECT_EQ(isph::learn::wall_loss_weight(false, 2.9 * dx, dx), 3.0f);
  EXPECT_EQ(isph::learn::wall_loss_weight(false, 5.9 * dx, dx), 2.0f);
  EXPECT_EQ(isph::learn::wall_loss_weight(false, 6.1 * dx, dx), 1.0f);
}
