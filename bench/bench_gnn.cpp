// A first measurement of the paper's speed-up claim (Sec. 4.2, Fig. 25: the GNN's pressure
// prediction replaces the PPE solve): for still water in a long tank at the paper's Table 1
// resolution (dx = 0.01 m, depth 0.25 m up to 2e5 particles, 0.5 m above), the time of one PPE
// solve (BiCGSTAB with Jacobi and with ILU(0), relative residual 1e-6) against one forward pass
// of the width-32, 2-layer network with random weights (GnnInference), and the graph build apart.
// Not a test: it prints figures.
//   build/bench/isph_bench_gnn [N_FLUID ...] [--reps R] [--precision fp32|bf16]
//   (default 1e4 1e5 8e5, R = 3, fp32; bf16: the dense layers' products in bfloat16, GnnPrecision)
// The PPE times come from the project's own Simulation: a dam-break case whose column fills the
// whole tank is water at rest with hydrostatic pressure; the first step is a warm-up, the next R
// steps are timed (timings().solve: preconditioner setup + BiCGSTAB, not the assembly, which is
// shown apart). The GNN runs on that simulation's fluid particles, warm-up first, median of R.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cases/case_config.hpp"
#include "pressure/gnn/gnn_graph.hpp"
#include "pressure/gnn/gnn_inference.hpp"
#include "pressure/gnn/gnn_model.hpp"
#include "sim/simulation.hpp"

extern "C" char* openblas_get_corename(void);

namespace {

using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t0) { return std::chrono::duration<double>(clock_type::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

constexpr double kDx = 0.01;

struct Tank {
  double length, depth;
};

// Table 1's shape: depth 0.25 m up to 2e5 particles, 0.5 m above; the length gives N.
Tank tank_for(double n_fluid) {
  const double depth = n_fluid > 3e5 ? 0.5 : 0.25;
  const double rows = std::round(depth / kDx);
  return {std::max(1.0, std::round(n_fluid / rows)) * kDx, depth};
}

isph::CaseConfig still_water_case(const Tank& t, const std::string& solver) {
  // The cap on particles is raised to the case's own size (it guards typing mistakes in dx).
  const double cap = 2.0 * (t.length / kDx + 100.0) * (t.depth / kDx + 10.0);
  const std::string toml = fmt::format(
      "[case]\nname = \"still_water_bench\"\nkind = \"dam_break\"\n"
      "[geometry]\ntank_length = {0}\ntank_height = {1}\ncolumn_width = {0}\ncolumn_height = {2}\n"
      "[resolution]\ndx = {3}\nmax_particles = {4:.0f}\n"
      "[time]\nend = 1.0\n"
      "[solver]\nlinear_solver = \"{5}\"\ntolerance = 1e-6\n",
      t.length, t.depth + 0.1, t.depth, kDx, cap, solver);
  isph::CaseConfig c = isph::parse_case(toml, "bench_gnn");
  if (c.estimated_particles() > c.max_particles) throw std::runtime_error("particle estimate above the cap");
  return c;
}

struct PpeResult {
  std::size_t n_fluid = 0, n_total = 0;
  double construct_s = 0, warmup_step_s = 0;
  double solve_s = 0, assembly_s = 0;  // medians over the timed steps
  int iterations = 0;                  // median over the timed steps
  int warmup_iterations = 0;
};

// Runs 1 + reps steps; keeps the simulation for the GNN part when `keep` is given.
PpeResult time_ppe(const Tank& t, const std::string& solver, int reps, std::unique_ptr<isph::Simulation>* keep) {
  PpeResult r;
  const isph::CaseConfig c = still_water_case(t, solver);
  auto t0 = clock_type::now();
  auto sim = std::make_unique<isph::Simulation>(c);
  r.construct_s = seconds_since(t0);
  r.n_fluid = sim->particles().n_fluid, r.n_total = sim->particles().size();
  t0 = clock_type::now();
  r.warmup_iterations = sim->step().ppe_iterations;
  r.warmup_step_s = seconds_since(t0);
  std::vector<double> solve, assembly, iterations;
  for (int k = 0; k < reps; ++k) {
    const isph::StepTimings before = sim->timings();
    iterations.push_back(sim->step().ppe_iterations);
    solve.push_back(sim->timings().solve - before.solve);
    assembly.push_back(sim->timings().assembly - before.assembly);
  }
  r.solve_s = median(solve), r.assembly_s = median(assembly), r.iterations = static_cast<int>(median(iterations));
  if (keep) *keep = std::move(sim);
  return r;
}

// The paper's network (width 32, 2 layers) with weights uniform in +-sqrt(3 / fan-in).
isph::GnnModel random_model() {
  isph::GnnModel m = isph::make_gnn_model_shapes(isph::GnnArchitecture{});
  std::mt19937 rng(2024);
  auto fill = [&](isph::DenseLayer& d) {
    const double a = std::sqrt(3.0 / d.in);
    for (float& w : d.weight) w = static_cast<float>(a * (2.0 * (rng() + 0.5) / 4294967296.0 - 1.0));
    for (float& b : d.bias) b = static_cast<float>(0.1 * (2.0 * (rng() + 0.5) / 4294967296.0 - 1.0));
  };
  fill(m.encoder1), fill(m.encoder2), fill(m.decoder1), fill(m.decoder2);
  for (auto& l : m.layers) fill(l.self), fill(l.neighbour), fill(l.out);
  return m;
}

struct GnnResult {
  double graph_s = 0, forward_s = 0, first_forward_s = 0;
  std::size_t edges = 0;
};

GnnResult time_gnn(const isph::Particles& P, int reps, isph::GnnPrecision precision) {
  GnnResult r;
  const std::size_t n = P.n_fluid;
  const isph::GnnModel model = random_model();
  // Inputs u*, v*, gamma, p_previous - p_s; their values do not change the cost.
  std::vector<float> in(n * isph::kGnnInputs), out(n);
  for (std::size_t i = 0; i < n; ++i) {
    in[4 * i + 0] = static_cast<float>(P.u[i]);
    in[4 * i + 1] = static_cast<float>(P.v[i]);
    in[4 * i + 2] = 0.0f;
    in[4 * i + 3] = static_cast<float>(P.p[i] - P.p_s[i]);
  }
  isph::GnnGraph graph;
  std::vector<double> graph_s, forward_s;
  const double r0 = model.arch.r0_over_dx * P.dx;
  for (int k = 0; k <= reps; ++k) {  // k = 0: warm-up (first touch of the graph's storage)
    const auto t0 = clock_type::now();
    isph::build_gnn_graph(P.x.data(), P.y.data(), n, r0, model.arch.normalised_aggregation, graph);
    if (k > 0) graph_s.push_back(seconds_since(t0));
  }
  isph::GnnInference engine(model, isph::best_gnn_kernels(), precision);
  for (int k = 0; k <= reps; ++k) {  // k = 0: warm-up (buffer allocation, first touch)
    const auto t0 = clock_type::now();
    engine.run(in.data(), graph, out.data());
    if (k > 0) forward_s.push_back(seconds_since(t0));
    else r.first_forward_s = seconds_since(t0);
  }
  r.graph_s = median(graph_s), r.forward_s = median(forward_s), r.edges = graph.edges();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> sizes;
  int reps = 3;
  isph::GnnPrecision precision = isph::GnnPrecision::fp32;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--reps" && a + 1 < argc) reps = std::max(1, std::atoi(argv[++a]));
    else if (arg == "--precision" && a + 1 < argc) {
      if (!isph::parse_gnn_precision(argv[++a], precision)) {
        std::fprintf(stderr, "isph_bench_gnn: --precision must be %s\n", isph::gnn_precision_names());
        return 2;
      }
    } else sizes.push_back(std::stod(arg));
  }
  if (sizes.empty()) sizes = {1e4, 1e5, 8e5};
  const char* coretype = std::getenv("OPENBLAS_CORETYPE");
  fmt::print("GNN forward vs PPE solve, still water, dx = {} m, {} OpenMP threads, OpenBLAS core {} (OPENBLAS_CORETYPE={}), "
             "median of {} after one warm-up; the network in {}\n",
             kDx, omp_get_max_threads(), openblas_get_corename(), coretype ? coretype : "unset", reps,
             isph::to_string(precision));

  struct Row {
    Tank tank;
    PpeResult jacobi, ilu0;
    GnnResult gnn;
  };
  std::vector<Row> rows;
  for (const double n : sizes) {
    Row row;
    row.tank = tank_for(n);
    row.jacobi = time_ppe(row.tank, "bicgstab_jacobi", reps, nullptr);
    std::unique_ptr<isph::Simulation> sim;
    row.ilu0 = time_ppe(row.tank, "bicgstab_ilu0", reps, &sim);
    row.gnn = time_gnn(sim->particles(), reps, precision);
    sim.reset();
    fmt::print("  N = {} fluid ({} with walls), tank {} m x {} m: Simulation construction {:.2f} s / {:.2f} s, "
               "warm-up step {:.2f} s ({} it) / {:.2f} s ({} it) (Jacobi / ILU0); {} graph edges; first GNN call {:.4f} s\n",
               row.ilu0.n_fluid, row.ilu0.n_total, row.tank.length, row.tank.depth, row.jacobi.construct_s,
               row.ilu0.construct_s, row.jacobi.warmup_step_s, row.jacobi.warmup_iterations, row.ilu0.warmup_step_s,
               row.ilu0.warmup_iterations, row.gnn.edges, row.gnn.first_forward_s);
    std::fflush(stdout);
    rows.push_back(row);
  }

  fmt::print("\n{:>8} | {:>18} {:>18} {:>10} | {:>9} {:>10} | {:>15} {:>15}\n", "N fluid", "PPE Jacobi s (it)",
             "PPE ILU0 s (it)", "ILU0 asm s", "graph s", "GNN fwd s", "x vs Jacobi", "x vs ILU0");
  for (const Row& r : rows) {
    const double g = r.gnn.forward_s, gg = r.gnn.forward_s + r.gnn.graph_s;
    fmt::print("{:>8} | {:>12.4f} ({:>3}) {:>12.4f} ({:>3}) {:>10.4f} | {:>9.4f} {:>10.4f} | {:>6.1f} ({:>5.1f}) {:>6.1f} ({:>5.1f})\n",
               r.ilu0.n_fluid, r.jacobi.solve_s, r.jacobi.iterations, r.ilu0.solve_s, r.ilu0.iterations,
               r.ilu0.assembly_s, r.gnn.graph_s, g, r.jacobi.solve_s / g, r.jacobi.solve_s / gg, r.ilu0.solve_s / g,
               r.ilu0.solve_s / gg);
  }
  fmt::print("speed-up = PPE solve / GNN forward; in parentheses / (GNN forward + graph build). The PPE solve includes the "
             "preconditioner setup; ILU0 asm = the PPE assembly, which the GNN does not need but whose source term it does.\n");
  return 0;
}
