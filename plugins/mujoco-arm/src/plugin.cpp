// Plugin "mujoco-arm" (kind executor): a simulated 6-DoF arm with UR5e-like dimensions writes the
// learnt strokes with a compliant brush on paper (MuJoCo physics, docs/robot.md).
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/executor.hpp"
#include "inklearn/core/params.hpp"
#include "inklearn/core/plugin.hpp"
#include "writer.hpp"

namespace inklearn::mujoco_arm {
extern const char* const kBuiltinArm;  // model/arm.xml, embedded at build time (arm_model.cpp)
}

namespace {

using inklearn::ParamSpec;
using inklearn::ParamType;

constexpr ParamSpec kParams[] = {
    {"model", ParamType::kString, "\"\"", 0, 0, nullptr, false,
     "MJCF file of the arm (with the names of plugins/mujoco-arm/model/arm.xml); empty: the built-in arm."},
    {"tip_radius_mm", ParamType::kNumber, "0.25", 0.01, 5, nullptr, false,
     "Radius of the brush footprint when it only touches the paper, mm."},
    {"spread_deg", ParamType::kNumber, "40", 5, 80, nullptr, false,
     "Half-angle of the bristle cone: pressed by c, the footprint radius grows by c tan(spread)."},
    {"hover_mm", ParamType::kNumber, "10", 2, 100, nullptr, false,
     "Height of the brush tip above the paper between strokes, mm."},
    {"travel_speed", ParamType::kNumber, "0.2", 0.01, 2, nullptr, false,
     "Mean speed of the travel between strokes, m/s."},
    {"acceleration_limit", ParamType::kNumber, "40", 1, 1000, nullptr, false,
     "Largest joint acceleration inside a stroke, rad/s^2; a faster stroke is slowed down."},
    {"velocity_margin", ParamType::kNumber, "0.8", 0.1, 1, nullptr, false,
     "Share of each joint's velocity limit a plan may use; a faster stroke is slowed down."},
    {"bandwidth_hz", ParamType::kNumber, "15", 1, 60, nullptr, false,
     "Bandwidth of the computed-torque joint controller, Hz."},
    {"calibration_points", ParamType::kInteger, "8", 3, 50, nullptr, false,
     "Press depths of the press test that calibrates width against compression."},
};

std::string read_model(const std::string& file) {
  if (file.empty()) return inklearn::mujoco_arm::kBuiltinArm;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw inklearn::ConfigError("/params/model: cannot open the arm model '" + file + "'");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class MujocoArm final : public inklearn::Executor {
 public:
  explicit MujocoArm(const inklearn::Params& p) {
    const std::string file = p.string("model");
    try {
      model_ = inklearn::mujoco_arm::Model::from_xml(read_model(file), file.empty() ? "built-in arm" : file);
    } catch (const inklearn::DataError& e) {
      throw inklearn::ConfigError(std::string("model: ") + e.what());
    }
    brush_.tip_radius = 1e-3 * p.number("tip_radius_mm");
    brush_.spread = p.number("spread_deg") * 3.14159265358979323846 / 180.0;
    options_.hover = 1e-3 * p.number("hover_mm");
    options_.travel_speed = p.number("travel_speed");
    options_.acceleration_limit = p.number("acceleration_limit");
    options_.velocity_margin = p.number("velocity_margin");
    options_.bandwidth_hz = p.number("bandwidth_hz");
    options_.calibration_points = static_cast<int>(p.integer("calibration_points"));
  }

 protected:
  inklearn::ExecutionResult do_execute(const inklearn::ExecutionRequest& request,
                                       const inklearn::RunContext& ctx) const override {
    ctx.report("execute", 0.0,
               "MuJoCo " + inklearn::mujoco_arm::mujoco_version() + ": the arm writes " +
                   std::to_string(request.strokes.size()) + " strokes");
    inklearn::ExecutionResult r = inklearn::mujoco_arm::write(model_, brush_, options_, request);
    r.notes.insert(r.notes.begin(), "MuJoCo " + inklearn::mujoco_arm::mujoco_version());
    return r;
  }

 private:
  std::shared_ptr<const inklearn::mujoco_arm::Model> model_;
  inklearn::mujoco_arm::BrushGeometry brush_;
  inklearn::mujoco_arm::WriterOptions options_;
};

inklearn::Plugin* create(const inklearn::Params& params) { return new MujocoArm(params); }

const inklearn::PluginDescriptor kDescriptor{
    inklearn::kAbiVersion,
    inklearn::PluginKind::kExecutor,
    "mujoco-arm",
    "1.0.0",
    "A simulated 6-DoF arm (UR5e-like, MuJoCo) writes the strokes with a compliant brush: IK, time scaling, ink from "
    "the contacts",
    INKLEARN_BUILD_ID,
    kParams,
    std::size(kParams),
    &create,
};

}  // namespace

INKLEARN_PLUGIN(kDescriptor)
