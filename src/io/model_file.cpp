#include "io/model_file.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <utility>

#include "io/hdf5_file.hpp"

namespace isph {
namespace {

constexpr const char* kFormat = "isph-gnn-pressure-model";

std::string input_names() {
  std::string s;
  for (const char* n : kGnnInputNames) {
    if (!s.empty()) s += ',';
    s += n;
  }
  return s;
}

void add_dense(std::vector<ModelParameter>& out, const std::string& name, DenseLayer& d) {
  out.push_back({name + ".weight", &d.weight, {static_cast<std::size_t>(d.out), static_cast<std::size_t>(d.in)}});
  if (!d.bias.empty()) out.push_back({name + ".bias", &d.bias, {d.bias.size()}});
}

}  // namespace

std::vector<ModelParameter> model_parameters(GnnModel& m) {
  std::vector<ModelParameter> out;
  add_dense(out, "encoder.0", m.encoder1);
  add_dense(out, "encoder.2", m.encoder2);
  for (std::size_t l = 0; l < m.layers.size(); ++l) {
    auto& mp = m.layers[l];
    const std::string p = "layers." + std::to_string(l);
    out.push_back({p + ".norm.weight", &mp.norm.gamma, {mp.norm.gamma.size()}});
    out.push_back({p + ".norm.bias", &mp.norm.beta, {mp.norm.beta.size()}});
    add_dense(out, p + ".self", mp.self);
    add_dense(out, p + ".neighbour", mp.neighbour);
    add_dense(out, p + ".out", mp.out);
  }
  add_dense(out, "decoder.0", m.decoder1);
  add_dense(out, "decoder.2", m.decoder2);
  return out;
}

void write_model_file(const std::string& path, const ModelRecord& r) {
  check_gnn_model(r.model);
  const std::string tmp = path + ".tmp";
  try {
    Hdf5Location f = create_hdf5_file(tmp);
    f.set_attribute("format", std::string(kFormat));
    f.set_attribute("format_version", static_cast<std::int64_t>(kModelFormatVersion));
    f.set_attribute("program_version", std::string(ISPH_VERSION));
    f.set_attribute("inputs", input_names());
    f.set_attribute("output", std::string(kGnnOutputName));
    f.set_attribute("activation", std::string("gelu_tanh"));
    {
      const auto a = f.create_group("architecture");
      const auto& arch = r.model.arch;
      a.set_attribute("width", static_cast<std::int64_t>(arch.width));
      a.set_attribute("layers", static_cast<std::int64_t>(arch.layers));
      a.set_attribute("decoder_width", static_cast<std::int64_t>(arch.decoder_width));
      a.set_attribute("r0_over_dx", arch.r0_over_dx);
      a.set_attribute("normalised_aggregation", static_cast<std::int64_t>(arch.normalised_aggregation));
      a.set_attribute("target", std::string(arch.predict_increment ? "increment" : "pressure"));
      a.set_attribute("pressure_scale", std::string(arch.frame_pressure_scale ? "frame" : "none"));
      a.set_attribute("dx", r.dx);
    }
    {
      const auto n = f.create_group("normalisation");
      const auto& z = r.model.normalisation;
      n.write("input_mean", std::vector<float>(z.input_mean.begin(), z.input_mean.end()));
      n.write("input_std", std::vector<float>(z.input_std.begin(), z.input_std.end()));
      n.write("output_mean", std::vector<float>{z.output_mean});
      n.write("output_std", std::vector<float>{z.output_std});
    }
    {
      const auto w = f.create_group("weights");
      GnnModel copy = r.model;
      for (const auto& param : model_parameters(copy))
        w.write(param.name, std::vector<hsize_t>(param.shape.begin(), param.shape.end()), param.values->data());
    }
    {
      const auto t = f.create_group("training");
      t.set_attribute("data", r.training_data);
      t.set_attribute("metrics", r.metrics);
      t.set_attribute("command", r.command);
    }
  } catch (...) {
    std::filesystem::remove(tmp);
    throw;
  }
  std::filesystem::rename(tmp, path);
}

ModelRecord read_model_file(const std::string& path) {
  try {
    const Hdf5Location f = open_hdf5_file(path);
    if (!f.has_attribute("format") || f.string_attribute("format") != kFormat)
      throw ModelFileError(path + ": not a GNN pressure-model file (no format = \"" + kFormat + "\" attribute)");
    const auto version = static_cast<int>(f.number_attribute("format_version"));
    if (version != kModelFormatVersion)
      throw ModelFileError(path + ": model format version " + std::to_string(version) + ", this program reads version " +
                           std::to_string(kModelFormatVersion));
    if (f.string_attribute("inputs") != input_names())
      throw ModelFileError(path + ": the model's inputs are (" + f.string_attribute("inputs") + "), the solver provides (" +
                           input_names() + ")");
    if (f.string_attribute("output") != kGnnOutputName)
      throw ModelFileError(path + ": the model predicts " + f.string_attribute("output") + ", the solver needs " + kGnnOutputName);
    if (f.string_attribute("activation") != "gelu_tanh")
      throw ModelFileError(path + ": activation " + f.string_attribute("activation") + " is not supported (gelu_tanh)");
    ModelRecord r;
    r.program_version = f.string_attribute("program_version");
    const auto a = f.open_group("architecture");
    GnnArchitecture arch;
    arch.width = static_cast<int>(a.number_attribute("width"));
    arch.layers = static_cast<int>(a.number_attribute("layers"));
    arch.decoder_width = static_cast<int>(a.number_attribute("decoder_width"));
    arch.r0_over_dx = a.number_attribute("r0_over_dx");
    arch.normalised_aggregation = a.number_attribute("normalised_aggregation") != 0.0;
    const std::string target = a.string_attribute("target");
    if (target != "pressure" && target != "increment")
      throw ModelFileError(path + ": architecture target '" + target + "' is not supported (pressure, increment)");
    arch.predict_increment = target == "increment";
    // Absent in the files written before the option: no scale.
    const std::string scale = a.has_attribute("pressure_scale") ? a.string_attribute("pressure_scale") : "none";
    if (scale != "none" && scale != "frame")
      throw ModelFileError(path + ": architecture pressure_scale '" + scale + "' is not supported (none, frame)");
    arch.frame_pressure_scale = scale == "frame";
    r.dx = a.number_attribute("dx");
    r.model = make_gnn_model_shapes(arch);
    const auto n = f.open_group("normalisation");
    const auto mean = n.read<float>("input_mean"), sd = n.read<float>("input_std");
    if (mean.size() != kGnnInputs || sd.size() != kGnnInputs) throw ModelFileError(path + ": normalisation has the wrong size");
    for (int k = 0; k < kGnnInputs; ++k) r.model.normalisation.input_mean[k] = mean[k], r.model.normalisation.input_std[k] = sd[k];
    r.model.normalisation.output_mean = n.read<float>("output_mean").at(0);
    r.model.normalisation.output_std = n.read<float>("output_std").at(0);
    const auto w = f.open_group("weights");
    for (const auto& param : model_parameters(r.model)) {
      const std::size_t expected = param.values->size();
      *param.values = w.read<float>(param.name);
      if (param.values->size() != expected)
        throw ModelFileError(path + ": weights/" + param.name + " has " + std::to_string(param.values->size()) +
                             " values, the architecture needs " + std::to_string(expected));
    }
    check_gnn_model(r.model);
    const auto t = f.open_group("training");
    r.training_data = t.string_attribute("data");
    r.metrics = t.string_attribute("metrics");
    r.command = t.string_attribute("command");
    return r;
  } catch (const ModelFileError&) {
    throw;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw ModelFileError(what.rfind(path, 0) == 0 ? what : path + ": " + what);
  }
}

std::vector<double> training_spacings(const ModelRecord& record) {
  if (record.dx > 0.0) return {record.dx};
  std::vector<double> out;
  const auto data = nlohmann::json::parse(record.training_data, nullptr, false);
  if (data.is_object() && data.contains("datasets") && data["datasets"].is_array())
    for (const auto& d : data["datasets"])
      if (d.is_object() && d.contains("dx") && d["dx"].is_number()) out.push_back(d["dx"].get<double>());
  return out;
}

}  // namespace isph
