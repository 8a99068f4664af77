#include <algorithm>

#include "inklearn/core/errors.hpp"
#include "pipelines/lasa/lasa.hpp"

namespace inklearn::host::lasa {

Options parse_options(const LoadedConfig& config) {
  const nlohmann::json& c = config.resolved;
  Options o;
  o.seed = c.at("seed").get<std::uint64_t>();
  const nlohmann::json& data = c.at("data");
  o.data_dir = resolve_lasa_dir(
      data.contains("lasa_dir") ? std::optional<std::string>(data["lasa_dir"].get<std::string>()) : std::nullopt,
      config.dir);
  const std::vector<std::string> available = list_lasa_shapes(o.data_dir);
  if (available.empty()) throw DataError(o.data_dir.string() + ": the LASA data folder holds no .mat files");
  if (data.at("shapes").is_string()) {  // "all"
    o.shapes = available;
  } else {
    for (const auto& s : data["shapes"]) {
      const std::string name = s.get<std::string>();
      if (std::find(available.begin(), available.end(), name) == available.end()) {
        std::string list;
        for (const auto& a : available) list += " " + a;
        throw DataError("/data/shapes: unknown shape '" + name + "' (no " + name + ".mat in " + o.data_dir.string() +
                        "); available shapes:" + list);
      }
      o.shapes.push_back(name);
    }
  }
  const nlohmann::json& lasa = c.at("lasa");
  o.normalise_time = lasa.at("time").get<std::string>() == "normalised";
  o.steps = lasa.at("steps").get<int>();
  const nlohmann::json& gen = lasa.at("generalise");
  if (gen.at("start_offset").is_array())
    o.start_offset = Eigen::Vector2d(gen["start_offset"][0].get<double>(), gen["start_offset"][1].get<double>());
  o.time_scale = gen.at("time_scale").get<double>();
  const nlohmann::json& outputs = c.at("outputs");
  o.figure = outputs.at("figure").get<bool>();
  o.figure_width = outputs.at("figure_size")[0].get<int>();
  o.figure_height = outputs.at("figure_size")[1].get<int>();
  return o;
}

}  // namespace inklearn::host::lasa
