// Sweep specs, the draw of their cases, and the trajectory records: what a spec says is what
// is run, bad specs are named, draws are reproducible, and a trajectory survives its HDF5 file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>
#include <fstream>

#include "cases/case_config.hpp"
#include "dataset/dataset_file.hpp"
#include "dataset/sweep_spec.hpp"
#include "dataset/trajectory.hpp"
#include "io/hdf5_file.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::temp_directory_path() / "isph_test_dataset";

std::string write_spec(const std::string& body, const std::string& name = "spec.toml") {
  fs::create_directories(kDir);
  const fs::path p = kDir / name;
  std::ofstream(p) << "[sweep]\nbase_case = \"" << ISPH_CASES_DIR << "/sloshing_zhang_s32.toml\"\n" << body;
  return p.string();
}

const std::string kSpec = R"(train_cases = 6
test_cases = 3
seed = 7
frames = 4
frame_interval = 0.01
dx = 0.05
[sweep.vary]
"motion.amplitude" = [0.005, 0.015]
"motion.omega_ratio" = { choice = [0.6, 0.8, 0.9] }
)";

std::string error_of(const std::string& body) {
  try {
    isph::draw_sweep_cases(isph::load_sweep_spec(write_spec(body, "bad.toml")));
  } catch (const isph::CaseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SweepSpec, DrawsAreReproducibleInRangeAndOverrideTheCase) {
  const auto spec = isph::load_sweep_spec(write_spec(kSpec));
  const auto a = isph::draw_sweep_cases(spec), b = isph::draw_sweep_cases(spec);
  ASSERT_EQ(a.size(), 9u);
  EXPECT_EQ(a[0].split, "train");
  EXPECT_EQ(a[6].split, "test");
  EXPECT_EQ(a[6].index, 0);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].overrides, b[k].overrides);
    const double amp = a[k].parameters.at("motion.amplitude"), w = a[k].parameters.at("motion.omega_ratio");
    EXPECT_GE(amp, 0.005);
    EXPECT_LT(amp, 0.015);
    EXPECT_TRUE(w == 0.6 || w == 0.8 || w == 0.9) << w;
    const isph::CaseConfig c = isph::load_case(spec.base_case, a[k].overrides);
    EXPECT_DOUBLE_EQ(c.amplitude, amp);
    EXPECT_DOUBLE_EQ(c.dx, 0.05);
    EXPECT_EQ(c.scheme, "cq");
    EXPECT_NEAR(c.end, 4.5 * 0.01, 1e-12);
  }
  // A different seed draws different cases.
  const auto other = isph::draw_sweep_cases(isph::load_sweep_spec(write_spec(kSpec), {"sweep.seed=8"}));
  EXPECT_NE(other[0].overrides, a[0].overrides);
}

TEST(SweepSpec, TheBaseCaseIsNeverDrawn) {
  // A range of +-0.5 % around the base amplitude (0.01) with omega fixed at the base's 0.8:
  // every draw would be the validation case, so the spec is refused rather than looping.
  const std::string body = "train_cases = 2\ntest_cases = 0\nseed = 1\nframes = 1\nframe_interval = 0.01\ndx = 0.05\n"
                           "[sweep.vary]\n\"motion.amplitude\" = [0.00995, 0.01005]\n\"motion.omega_ratio\" = { choice = [0.8] }\n";
  EXPECT_NE(error_of(body).find("within 1 %"), std::string::npos) << error_of(body);
  // With the base excluded, a draw over both sides of it never lands within 1 % of it.
  const std::string wide = "train_cases = 60\ntest_cases = 0\nseed = 3\nframes = 1\nframe_interval = 0.01\ndx = 0.05\n"
                           "[sweep.vary]\n\"motion.amplitude\" = [0.0098, 0.0102]\n\"motion.omega_ratio\" = { choice = [0.8] }\n";
  for (const auto& c : isph::draw_sweep_cases(isph::load_sweep_spec(write_spec(wide, "wide.toml"))))
    EXPECT_GT(std::abs(c.parameters.at("motion.amplitude") - 0.01), 0.0001 - 1e-15);
}

TEST(SweepSpec, RelativeValuesMultiplyTheirReference) {
  const std::string body = "train_cases = 3\ntest_cases = 0\nseed = 2\nframes = 1\nframe_interval = 0.01\ndx = 0.05\n"
                           "[sweep.set]\n\"geometry.tank_height\" = { value = 2, times = \"geometry.water_depth\" }\n"
                           "[sweep.vary]\n\"geometry.water_depth\" = [0.3, 0.4]\n";
  for (const auto& c : isph::draw_sweep_cases(isph::load_sweep_spec(write_spec(body, "rel.toml"))))
    EXPECT_DOUBLE_EQ(c.parameters.at("geometry.tank_height"), 2 * c.parameters.at("geometry.water_depth"));
}

TEST(SweepSpec, BadSpecsAreNamed) {
  const std::string common = "train_cases = 1\ntest_cases = 1\nseed = 1\nframes = 2\nframe_interval = 0.01\ndx = 0.05\n";
  EXPECT_NE(error_of(common + "[sweep.vary]\n\"motion.amplitud\" = [0.0, 0.01]\n").find("motion.amplitud"), std::string::npos);
  EXPECT_NE(error_of(common + "[sweep.vary]\n\"motion.amplitude\" = [0.02, 0.01]\n").find("lo <= hi"), std::string::npos);
  EXPECT_NE(error_of(common + "[sweep.set]\n\"resolution.dx\" = 0.01\n").find("sweep.dx"), std::string::npos);
  EXPECT_NE(error_of(common + "framez = 3\n").find("sweep.framez"), std::string::npos);
  EXPECT_NE(error_of("train_cases = 1\ntest_cases = 1\nseed = 1\nframe_interval = 0.01\ndx = 0.05\n").find("sweep.frames is required"),
            std::string::npos);
  EXPECT_NE(error_of(common + "[sweep.set]\n\"geometry.tank_height\" = { value = 2, times = \"geometry.nothing\" }\n").find("geometry.nothing"),
            std::string::npos);
}

TEST(Trajectory, RecordsConsistentFramesAndSurvivesItsFile) {
  const auto spec = isph::load_sweep_spec(write_spec(kSpec));
  const auto cases = isph::draw_sweep_cases(spec);
  const isph::CaseConfig config = isph::load_case(spec.base_case, cases[0].overrides);
  const isph::Trajectory t = isph::record_trajectory(config, spec.frames, spec.frame_interval);
  ASSERT_EQ(t.frames, 4u);
  for (std::size_t f = 0; f < t.frames; ++f) {
    double dynamic = 0.0, hydrostatic = 0.0;
    EXPECT_NEAR(t.time[f], (f + 1) * 0.01, config.time_step() + 1e-12);
    for (std::size_t i = 0; i < t.particles; ++i) {
      const std::size_t k = t.at(f, i);
      EXPECT_EQ(t.particle_type[i], i < t.n_fluid ? 0 : 1);
      if (i >= t.n_fluid) continue;
      // Fluid particles are inside the tank, at most the tank's swing away from their rest box.
      EXPECT_GT(t.wall_distance[k], 0.0f);
      EXPECT_LT(t.wall_distance[k], 0.5f);
      // p = 0 on the free surface: p - p_s = -p_s there.
      if (t.free_surface[k]) EXPECT_EQ(t.p_dynamic[k] + t.p_s[k], 0.0f);
      dynamic += t.p_dynamic[k], hydrostatic += t.p_s[k];
    }
    // The tank barely moves in 0.04 s: the water's weight rests on the bottom, so the pressure
    // summed over the particles is hydrostatic, within 5 % once the first solves' start-up
    // transient (15 % at t = 0.01 s, d/dx = 10) has passed.
    if (f > 0) EXPECT_LT(std::abs(dynamic), 0.05 * hydrostatic) << "frame " << f;
  }
  const fs::path file = kDir / "trajectory.h5";
  {
    auto f = isph::create_hdf5_file(file.string());
    isph::write_trajectory(f.create_group("00000"), t);
  }
  const isph::Trajectory r = isph::read_trajectory(isph::open_hdf5_file(file.string()).open_group("00000"));
  EXPECT_EQ(r.frames, t.frames);
  EXPECT_EQ(r.n_fluid, t.n_fluid);
  EXPECT_EQ(r.position, t.position);
  EXPECT_EQ(r.u_star, t.u_star);
  EXPECT_EQ(r.gamma, t.gamma);
  EXPECT_EQ(r.p_dynamic, t.p_dynamic);
  EXPECT_EQ(r.p_previous_dynamic, t.p_previous_dynamic);
  EXPECT_EQ(r.free_surface, t.free_surface);
  EXPECT_EQ(r.wall_distance, t.wall_distance);
  EXPECT_EQ(r.time, t.time);
  EXPECT_DOUBLE_EQ(r.dx, t.dx);
}

TEST(Hdf5File, MissingAndForeignFilesAreNamed) {
  const fs::path text = kDir / "not_hdf5.h5";
  fs::create_directories(kDir);
  std::ofstream(text) << "plain text\n";
  try {
    isph::open_hdf5_file(text.string());
    FAIL();
  } catch (const isph::Hdf5Error& e) {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos);
  }
  EXPECT_THROW(isph::open_hdf5_file((kDir / "missing.h5").string()), isph::Hdf5Error);
}

namespace {

// Count, mean and population standard deviation of a sample, as a dataset's metadata holds them.
isph::MomentSummary moments_of(const std::vector<double>& v) {
  double sum = 0.0, sum2 = 0.0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  for (double x : v) sum2 += (x - mean) * (x - mean);
  return {static_cast<double>(v.size()), mean, std::sqrt(sum2 / static_cast<double>(v.size()))};
}

isph::DatasetInfo info_of(const std::vector<double>& input, const std::vector<double>& output) {
  isph::DatasetInfo info;
  const isph::MomentSummary in = moments_of(input), out = moments_of(output);
  info.input_moments.fill(in);
  info.output_moments = out, info.increment_moments = out;
  return info;
}

}  // namespace

// Several datasets trained on together are standardised with the statistics of their union: two
// samples of different sizes, means and spreads (a sloshing-like 100 Pa and a dam-break-like
// 2 kPa), pooled from their summaries, give the mean and standard deviation of the two samples
// concatenated; one dataset keeps its own normalisation.
TEST(DatasetNormalisation, PooledOverDatasetsIsThatOfTheirUnion) {
  std::vector<double> a_in, a_out, b_in, b_out;
  for (int i = 0; i < 300; ++i) a_in.push_back(0.1 * std::sin(0.37 * i)), a_out.push_back(30.0 + 110.0 * std::cos(0.11 * i));
  for (int i = 0; i < 1100; ++i) b_in.push_back(1.5 + 0.8 * std::sin(0.23 * i)), b_out.push_back(900.0 + 2000.0 * std::sin(0.07 * i));
  const isph::DatasetInfo a = info_of(a_in, a_out), b = info_of(b_in, b_out);
  std::vector<double> in = a_in, out = a_out;
  in.insert(in.end(), b_in.begin(), b_in.end()), out.insert(out.end(), b_out.begin(), b_out.end());
  const isph::MomentSummary whole_in = moments_of(in), whole_out = moments_of(out);
  for (bool increment : {false, true}) {
    isph::GnnArchitecture arch;
    arch.predict_increment = increment;
    const isph::GnnNormalisation z = isph::training_normalisation(std::vector<isph::DatasetInfo>{a, b}, arch);
    for (int k = 0; k < isph::kGnnInputs; ++k) {
      EXPECT_NEAR(z.input_mean[k], whole_in.mean, 1e-6 * std::abs(whole_in.mean));
      EXPECT_NEAR(z.input_std[k], whole_in.std, 1e-6 * whole_in.std);
    }
    EXPECT_NEAR(z.output_mean, whole_out.mean, 1e-6 * std::abs(whole_out.mean));
    EXPECT_NEAR(z.output_std, whole_out.std, 1e-6 * whole_out.std);
    const isph::GnnNormalisation one = isph::training_normalisation(std::vector<isph::DatasetInfo>{a}, arch);
    const isph::GnnNormalisation own = isph::training_normalisation(a, arch);
    EXPECT_EQ(one.output_mean, own.output_mean);
    EXPECT_EQ(one.output_std, own.output_std);
    for (int k = 0; k < isph::kGnnInputs; ++k) EXPECT_EQ(one.input_std[k], own.input_std[k]);
  }
}
