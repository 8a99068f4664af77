// The MuJoCo adapter: the only translation unit that includes <mujoco/mujoco.h> (written against
// MuJoCo 2.2.2, the Debian 12 package; see docs/robot.md for what later versions change).
#include "mujoco_adapter.hpp"

#include <algorithm>
#include <cstring>
#include <mutex>

#include <mujoco/mujoco.h>
#include <Eigen/Dense>

#include "inklearn/core/errors.hpp"

namespace inklearn::mujoco_arm {
namespace {

// MuJoCo's default error handler prints and calls exit(). Ours throws: libmujoco has unwind
// tables (.eh_frame), so the exception passes through its C frames to the caller, who turns it
// into an inklearn error. Warnings return normally; their counters are checked after each step.
void on_mujoco_error(const char* message) { throw AlgorithmError(std::string("MuJoCo error: ") + message); }

thread_local std::string last_warning;
void on_mujoco_warning(const char* message) { last_warning = message; }

void install_handlers() {
  mju_user_error = &on_mujoco_error;
  mju_user_warning = &on_mujoco_warning;
}

std::mutex& load_mutex() {
  static std::mutex m;
  return m;
}

const char* warning_name(int i) {
  switch (i) {
    case mjWARN_INERTIA:
      return "a body's inertia is not positive definite";
    case mjWARN_CONTACTFULL:
      return "the contact buffer is full";
    case mjWARN_CNSTRFULL:
      return "the constraint buffer is full";
    case mjWARN_VGEOMFULL:
      return "the visual geom buffer is full";
    case mjWARN_BADQPOS:
      return "bad joint positions (NaN or huge): the simulation became unstable";
    case mjWARN_BADQVEL:
      return "bad joint velocities (NaN or huge): the simulation became unstable";
    case mjWARN_BADQACC:
      return "bad joint accelerations (NaN or huge): the simulation became unstable";
    case mjWARN_BADCTRL:
      return "bad control values";
    default:
      return "unknown warning";
  }
}

int require_id(const mjModel* m, mjtObj type, const char* name, const std::string& source, const char* what) {
  const int id = mj_name2id(m, type, name);
  if (id < 0)
    throw DataError(source + ": the arm model has no " + what + " named '" + name +
                    "' (see plugins/mujoco-arm/model/arm.xml for the names the plugin needs)");
  return id;
}

}  // namespace

// Outside the anonymous namespace: the Impl/Data structs below hold them as members.
struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

struct Model::Impl {
  std::unique_ptr<mjModel, ModelDeleter> m;
  int arm_qpos[kArmJoints] = {}, arm_dof[kArmJoints] = {}, motor[kArmJoints] = {};
  int brush_qpos = 0, brush_dof = 0, base_site = 0, tip_site = 0, tip_geom = 0, paper_geom = 0;
};

struct Kinematics::Data {
  std::unique_ptr<mjData, DataDeleter> d;
  std::vector<mjtNum> jacp, jacr;
};

struct Simulation::Data {
  std::unique_ptr<mjData, DataDeleter> d;
  std::vector<mjtNum> mass;  // nv x nv
  int warnings[mjNWARNING] = {};
};

Model::Model(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Model::~Model() = default;

std::shared_ptr<const Model> Model::from_xml(const std::string& xml, const std::string& source) {
  auto impl = std::make_unique<Impl>();
  {
    const std::lock_guard<std::mutex> lock(load_mutex());
    install_handlers();
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "inklearn-arm.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
      mj_deleteVFS(vfs.get());
      throw DataError(source + ": the model text does not fit MuJoCo's virtual file system");
    }
    const int file = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[file], xml.data(), xml.size());
    char error[1000] = "";
    mjModel* m = nullptr;
    try {
      m = mj_loadXML(name, vfs.get(), error, sizeof error);
    } catch (const Error& e) {
      mj_deleteVFS(vfs.get());
      throw DataError(source + ": " + e.what());
    }
    mj_deleteVFS(vfs.get());
    if (m == nullptr) throw DataError(source + ": MuJoCo cannot load the arm model: " + error);
    impl->m.reset(m);
  }
  const mjModel* m = impl->m.get();
  ArmDescription arm;
  for (int i = 0; i < kArmJoints; ++i) {
    const std::string j = "j" + std::to_string(i + 1), motor = "m" + std::to_string(i + 1);
    const int id = require_id(m, mjOBJ_JOINT, j.c_str(), source, "joint");
    if (m->jnt_type[id] != mjJNT_HINGE || !m->jnt_limited[id])
      throw DataError(source + ": joint '" + j + "' must be a hinge with a range (joint limits)");
    impl->arm_qpos[i] = m->jnt_qposadr[id];
    impl->arm_dof[i] = m->jnt_dofadr[id];
    impl->motor[i] = require_id(m, mjOBJ_ACTUATOR, motor.c_str(), source, "motor");
    if (m->actuator_trnid[2 * impl->motor[i]] != id || !m->actuator_ctrllimited[impl->motor[i]])
      throw DataError(source + ": motor '" + motor + "' must drive joint '" + j + "' and have a ctrlrange");
    arm.joint_names.push_back(j);
    arm.joint_limits(i, 0) = m->jnt_range[2 * id];
    arm.joint_limits(i, 1) = m->jnt_range[2 * id + 1];
    arm.torque_limits[i] =
        std::min(-m->actuator_ctrlrange[2 * impl->motor[i]], m->actuator_ctrlrange[2 * impl->motor[i] + 1]);
  }
  const int brush = require_id(m, mjOBJ_JOINT, "brush", source, "joint");
  if (m->jnt_type[brush] != mjJNT_SLIDE || !m->jnt_limited[brush] || !(m->jnt_stiffness[brush] > 0))
    throw DataError(source + ": joint 'brush' must be a slide joint with a range and a stiffness (the spring)");
  impl->brush_qpos = m->jnt_qposadr[brush];
  impl->brush_dof = m->jnt_dofadr[brush];
  impl->base_site = require_id(m, mjOBJ_SITE, "brush_base", source, "site");
  impl->tip_site = require_id(m, mjOBJ_SITE, "tip", source, "site");
  impl->tip_geom = require_id(m, mjOBJ_GEOM, "brush_tip", source, "geom");
  impl->paper_geom = require_id(m, mjOBJ_GEOM, "paper", source, "geom");
  const int limits = require_id(m, mjOBJ_NUMERIC, "velocity_limits", source, "custom numeric");
  if (m->numeric_size[limits] != kArmJoints)
    throw DataError(source + ": the custom numeric 'velocity_limits' needs six values (rad/s)");
  for (int i = 0; i < kArmJoints; ++i) {
    arm.velocity_limits[i] = m->numeric_data[m->numeric_adr[limits] + i];
    if (!(arm.velocity_limits[i] > 0)) throw DataError(source + ": velocity_limits must be positive");
  }
  arm.timestep = m->opt.timestep;
  arm.brush_stiffness = m->jnt_stiffness[brush];
  arm.brush_travel = -m->jnt_range[2 * brush];
  arm.tip_radius = m->geom_size[3 * impl->tip_geom];
  if (!(arm.brush_travel > 0)) throw DataError(source + ": the 'brush' joint's range must allow compression (< 0)");
  auto model = std::shared_ptr<Model>(new Model(std::move(impl)));
  model->arm_ = std::move(arm);
  return model;
}

Kinematics::Kinematics(std::shared_ptr<const Model> model) : model_(std::move(model)), data_(std::make_unique<Data>()) {
  const mjModel* m = model_->impl().m.get();
  install_handlers();
  data_->d.reset(mj_makeData(m));
  if (!data_->d) throw AlgorithmError("MuJoCo could not allocate the kinematics data");
  data_->jacp.resize(3 * static_cast<std::size_t>(m->nv));
  data_->jacr.resize(3 * static_cast<std::size_t>(m->nv));
}
Kinematics::~Kinematics() = default;

void Kinematics::evaluate(const JointVector& q, Eigen::Vector3d& position, Eigen::Matrix3d& rotation,
                          Jacobian* jacobian) {
  const Model::Impl& im = model_->impl();
  const mjModel* m = im.m.get();
  mjData* d = data_->d.get();
  for (int i = 0; i < kArmJoints; ++i) d->qpos[im.arm_qpos[i]] = q[i];
  mj_kinematics(m, d);
  const mjtNum* x = d->site_xpos + 3 * im.base_site;
  const mjtNum* r = d->site_xmat + 9 * im.base_site;
  position = Eigen::Vector3d(x[0], x[1], x[2]);
  rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r);
  if (jacobian == nullptr) return;
  mj_comPos(m, d);  // mj_jacSite needs the com-based frames
  mj_jacSite(m, d, data_->jacp.data(), data_->jacr.data(), im.base_site);
  for (int i = 0; i < kArmJoints; ++i)
    for (int k = 0; k < 3; ++k) {
      (*jacobian)(k, i) = data_->jacp[static_cast<std::size_t>(k * m->nv + im.arm_dof[i])];
      (*jacobian)(3 + k, i) = data_->jacr[static_cast<std::size_t>(k * m->nv + im.arm_dof[i])];
    }
}

Simulation::Simulation(std::shared_ptr<const Model> model, const JointVector& q0)
    : model_(std::move(model)), data_(std::make_unique<Data>()) {
  const Model::Impl& im = model_->impl();
  const mjModel* m = im.m.get();
  install_handlers();
  data_->d.reset(mj_makeData(m));
  if (!data_->d) throw AlgorithmError("MuJoCo could not allocate the simulation data");
  data_->mass.resize(static_cast<std::size_t>(m->nv) * static_cast<std::size_t>(m->nv));
  mjData* d = data_->d.get();
  for (int i = 0; i < kArmJoints; ++i) d->qpos[im.arm_qpos[i]] = q0[i];
  mj_forward(m, d);
  for (int i = 0; i < mjNWARNING; ++i) data_->warnings[i] = d->warning[i].number;
  set_gains(15.0);
  sense();
}
Simulation::~Simulation() = default;

void Simulation::set_gains(double bandwidth_hz) {
  const double w = 2.0 * 3.14159265358979323846 * bandwidth_hz;
  kp_ = w * w;
  kd_ = 2.0 * w;
}

void Simulation::step(const JointVector& q_target, const JointVector& qd_target, const JointVector& qdd_target) {
  const Model::Impl& im = model_->impl();
  const mjModel* m = im.m.get();
  mjData* d = data_->d.get();
  mj_step1(m, d);
  mj_fullM(m, data_->mass.data(), d->qM);
  JointVector acc;
  for (int i = 0; i < kArmJoints; ++i) {
    const double e = q_target[i] - d->qpos[im.arm_qpos[i]], ed = qd_target[i] - d->qvel[im.arm_dof[i]];
    acc[i] = qdd_target[i] + kp_ * e + kd_ * ed;
  }
  bool clipped = false;
  for (int i = 0; i < kArmJoints; ++i) {
    double tau = d->qfrc_bias[im.arm_dof[i]];
    for (int k = 0; k < kArmJoints; ++k)
      tau += data_->mass[static_cast<std::size_t>(im.arm_dof[i] * m->nv + im.arm_dof[k])] * acc[k];
    const double lo = m->actuator_ctrlrange[2 * im.motor[i]], hi = m->actuator_ctrlrange[2 * im.motor[i] + 1];
    clipped |= tau < lo || tau > hi;
    d->ctrl[im.motor[i]] = std::clamp(tau, lo, hi);
  }
  saturated_ += clipped ? 1 : 0;
  // The state the step's contacts and forces belong to (mj_step2 integrates qpos and qvel).
  for (int i = 0; i < kArmJoints; ++i) {
    state_.q[i] = d->qpos[im.arm_qpos[i]];
    state_.qd[i] = d->qvel[im.arm_dof[i]];
  }
  state_.compression = std::max(0.0, -d->qpos[im.brush_qpos]);
  state_.time = d->time;
  mj_step2(m, d);
  for (int i = 0; i < mjNWARNING; ++i)
    if (d->warning[i].number != data_->warnings[i])
      throw AlgorithmError("MuJoCo warning at t = " + std::to_string(state_.time) + " s: " + warning_name(i) +
                           (last_warning.empty() ? std::string() : " (" + last_warning + ")"));
  sense();
}

void Simulation::sense() {
  const Model::Impl& im = model_->impl();
  const mjModel* m = im.m.get();
  const mjData* d = data_->d.get();
  const mjtNum* x = d->site_xpos + 3 * im.tip_site;
  state_.tip = Eigen::Vector3d(x[0], x[1], x[2]);
  mjtNum quat[4];
  mju_mat2Quat(quat, d->site_xmat + 9 * im.tip_site);
  state_.tip_quat = Eigen::Vector4d(quat[0], quat[1], quat[2], quat[3]);
  state_.contact = false;
  state_.normal_force = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool ours =
        (c.geom1 == im.tip_geom && c.geom2 == im.paper_geom) || (c.geom2 == im.tip_geom && c.geom1 == im.paper_geom);
    if (!ours || c.dist > 0) continue;
    mjtNum force[6];
    mj_contactForce(m, d, i, force);
    state_.contact = true;
    state_.normal_force += force[0];
  }
}

std::string mujoco_version() {
  const int v = mj_version();  // 222 for 2.2.2
  return std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
}

}  // namespace inklearn::mujoco_arm
