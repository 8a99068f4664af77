#include "writer.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <functional>
#include <sstream>

#include "ink.hpp"
#include "inklearn/core/errors.hpp"

namespace inklearn::mujoco_arm {
namespace {

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string mm(double metres) {
  std::ostringstream o;
  o.precision(3);
  o << metres * 1e3 << " mm";
  return o.str();
}

// One commanded point: the "brush_base" site position and the canvas point it writes.
struct Target {
  Eigen::Vector3d site;
  Eigen::Vector2d uv;
};

// A piece of the plan: `at(s)` for s in [0, 1] over `seconds` (at time scale 1).
struct Segment {
  double seconds = 0.0;
  int stroke = -1;
  std::function<Target(double)> at;
};

// The targets of one stroke: canvas positions (cubic Hermite in time) and the press depth of the
// brush width the renderer would draw (ellipse k Sigma: half-width across the stroke
// sqrt(k n^T Sigma n)).
class StrokeTargets {
 public:
  StrokeTargets(const Trajectory& t, double k, const PaperFrame& frame, const BrushGeometry& brush,
                const PressCalibration& cal, const WriterOptions& o, double travel, std::string& note)
      : t_(t), frame_(frame) {
    const Eigen::Index n = t.steps();
    depth_.resize(n);
    int thin = 0, thick = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const Eigen::Index a = std::max<Eigen::Index>(0, j - 1), b = std::min<Eigen::Index>(n - 1, j + 1);
      Eigen::Vector2d d = (t.position.row(b) - t.position.row(a)).transpose();
      if (d.norm() < 1e-12) d = Eigen::Vector2d(1, 0);
      const Eigen::Vector2d normal = Eigen::Vector2d(-d.y(), d.x()).normalized();
      const double half = std::sqrt(std::max(0.0, k * normal.dot(t.covariance[static_cast<std::size_t>(j)] * normal)));
      double c = brush.compression_for(half * frame.metres_per_px());
      if (c < o.min_compression) c = o.min_compression, ++thin;
      if (c > 0.9 * travel) c = 0.9 * travel, ++thick;
      depth_[j] = cal.depth_for(c);
    }
    if (thin > 0) note += std::to_string(thin) + " steps thinner than the lightest press were written with it; ";
    if (thick > 0) note += std::to_string(thick) + " steps wider than the brush's widest press were clipped to it; ";
  }
  double duration() const { return t_.time[t_.time.size() - 1] - t_.time[0]; }
  Target at(double s) const {
    const double time = t_.time[0] + s * duration();
    const Eigen::Index n = t_.steps();
    Eigen::Index i = std::upper_bound(t_.time.data(), t_.time.data() + n, time) - t_.time.data() - 1;
    i = std::clamp<Eigen::Index>(i, 0, n - 2);
    const double h = t_.time[i + 1] - t_.time[i], w = std::clamp((time - t_.time[i]) / h, 0.0, 1.0);
    const auto tangent = [&](Eigen::Index j) -> Eigen::Vector2d {
      const Eigen::Index a = std::max<Eigen::Index>(0, j - 1), b = std::min<Eigen::Index>(n - 1, j + 1);
      return (t_.position.row(b) - t_.position.row(a)).transpose() / (t_.time[b] - t_.time[a]);
    };
    const Eigen::Vector2d p0 = t_.position.row(i).transpose(), p1 = t_.position.row(i + 1).transpose();
    const double w2 = w * w, w3 = w2 * w;
    const Eigen::Vector2d uv = (2 * w3 - 3 * w2 + 1) * p0 + (w3 - 2 * w2 + w) * h * tangent(i) +
                               (-2 * w3 + 3 * w2) * p1 + (w3 - w2) * h * tangent(i + 1);
    const double depth = (1 - w) * depth_[i] + w * depth_[i + 1];
    const Eigen::Vector2d xy = frame_.world(uv);
    return {Eigen::Vector3d(xy.x(), xy.y(), -depth), uv};
  }
  Target start() const { return at(0.0); }
  Target end() const { return at(1.0); }

 private:
  const Trajectory& t_;
  const PaperFrame& frame_;
  Eigen::VectorXd depth_;
};

// Straight-line motion between two site positions (min-jerk), canvas point from the site's xy.
Segment move(const Target& from, const Eigen::Vector3d& to, double seconds, const PaperFrame& frame) {
  return {seconds, -1, [from, to, &frame](double s) {
            const Eigen::Vector3d p = from.site + min_jerk(s) * (to - from.site);
            return Target{p, frame.canvas(p.head<2>())};
          }};
}

// Builds the joint plan segment by segment; a segment the joints cannot follow within their
// velocity (and, inside strokes, acceleration) limits is slowed down uniformly.
class Planner {
 public:
  Planner(InverseKinematics& ik, const ArmDescription& arm, const WriterOptions& o, JointVector q0)
      : ik_(ik), arm_(arm), o_(o), last_(q0) {}

  /// Appends the segment; returns its time scale (>= 1).
  double append(const Segment& seg, JointPlan& plan, std::vector<Eigen::Vector2d>& uv) {
    double scale = 1.0;
    for (int attempt = 0; attempt < 6; ++attempt) {
      JointPlan piece;
      std::vector<Eigen::Vector2d> piece_uv;
      const int n = std::max(2, static_cast<int>(std::ceil(seg.seconds * scale / arm_.timestep)));
      piece.q.push_back(last_);
      JointVector q = last_;
      for (int k = 1; k <= n; ++k) {
        const Target t = seg.at(static_cast<double>(k) / n);
        const IkResult r = ik_.solve(t.site, writing_rotation(), q);
        if (!r.reached)
          throw DataError("the arm cannot reach the point (" + mm(t.site.x()) + ", " + mm(t.site.y()) + ", " +
                          mm(t.site.z()) + ") of " +
                          (seg.stroke >= 0 ? "stroke " + std::to_string(seg.stroke + 1) : std::string("a transition")) +
                          " (IK error " + mm(r.position_error) + "); move the paper closer to the arm");
        q = r.q;
        piece.q.push_back(q);
        piece.site.push_back(t.site);
        piece_uv.push_back(t.uv);
      }
      differentiate(piece, arm_.timestep);
      double ratio = 0.0;
      for (std::size_t k = 0; k < piece.q.size(); ++k) {
        ratio = std::max(ratio,
                         (piece.qd[k].cwiseAbs().cwiseQuotient(o_.velocity_margin * arm_.velocity_limits)).maxCoeff());
        if (seg.stroke >= 0 && k >= 2 && k + 2 < piece.q.size())
          ratio = std::max(ratio, std::sqrt(piece.qdd[k].cwiseAbs().maxCoeff() / o_.acceleration_limit));
      }
      if (ratio <= 1.0) {
        for (int k = 1; k <= n; ++k) {
          plan.q.push_back(piece.q[static_cast<std::size_t>(k)]);
          plan.site.push_back(piece.site[static_cast<std::size_t>(k - 1)]);
          plan.stroke.push_back(seg.stroke);
          uv.push_back(piece_uv[static_cast<std::size_t>(k - 1)]);
        }
        last_ = piece.q.back();
        return scale;
      }
      scale *= ratio * 1.02;
    }
    throw AlgorithmError("the joints cannot follow " +
                         (seg.stroke >= 0 ? "stroke " + std::to_string(seg.stroke + 1) : std::string("a transition")) +
                         " even 6 times slowed down (a path through a singularity?)");
  }

 private:
  InverseKinematics& ik_;
  const ArmDescription& arm_;
  const WriterOptions& o_;
  JointVector last_;
};

// Every corner of the canvas must be reachable pressed and hovering: else the placement is bad.
void check_placement(InverseKinematics& ik, const PaperFrame& frame, int width, int height, double travel) {
  for (const Eigen::Vector2d& corner :
       {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(width - 0.5, -0.5), Eigen::Vector2d(-0.5, height - 0.5),
        Eigen::Vector2d(width - 0.5, height - 0.5)}) {
    const Eigen::Vector2d xy = frame.world(corner);
    for (double z : {-travel, 0.03}) {
      const IkResult r = ik.solve_from_home(Eigen::Vector3d(xy.x(), xy.y(), z));
      if (!r.reached)
        throw DataError("the arm cannot reach the paper's corner at (" + mm(xy.x()) + ", " + mm(xy.y()) +
                        ") (IK error " + mm(r.position_error) +
                        "); place the paper within reach (its centre 0.3 to 0.6 m in front of the arm)");
    }
  }
}

}  // namespace

PaperFrame::PaperFrame(const PaperPlacement& paper, int width, int height)
    : centre_(paper.centre),
      a_(std::cos(paper.yaw), std::sin(paper.yaw)),
      b_(std::sin(paper.yaw), -std::cos(paper.yaw)),
      mid_(0.5 * (width - 1), 0.5 * (height - 1)),
      s_(paper.width / width) {}

Eigen::Vector2d PaperFrame::world(const Eigen::Vector2d& uv) const {
  return centre_ + s_ * (uv.x() - mid_.x()) * a_ + s_ * (uv.y() - mid_.y()) * b_;
}

Eigen::Vector2d PaperFrame::canvas(const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d d = xy - centre_;
  return mid_ + Eigen::Vector2d(d.dot(a_), d.dot(b_)) / s_;
}

namespace {

// The plan of the whole writing: start hovering over the first stroke, then per stroke descend,
// settle, write, lift off and travel to the next; lift off and settle at the end.
struct WritingPlan {
  JointPlan joints;
  std::vector<Eigen::Vector2d> uv;  // commanded canvas point per step
  std::vector<double> scales;       // per stroke
  JointVector home = JointVector::Zero();
};

WritingPlan plan_writing(InverseKinematics& ik, const ArmDescription& arm, const WriterOptions& o,
                         const std::vector<StrokeTargets>& targets, double seconds_per_unit, const PaperFrame& frame) {
  const Eigen::Vector3d up(0, 0, o.hover);
  const auto above = [&](const Eigen::Vector3d& p) { return Eigen::Vector3d(p.x(), p.y(), o.hover); };
  WritingPlan w;
  const Target first = targets[0].start();
  const IkResult home = ik.solve_from_home(above(first.site));
  if (!home.reached) throw DataError("the arm cannot reach the first stroke's start");
  w.home = home.q;
  Planner planner(ik, arm, o, home.q);
  Target here{above(first.site), first.uv};
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Target start = targets[i].start();
    if (i > 0) {
      planner.append(move(here, above(here.site), o.lift_time, frame), w.joints, w.uv);
      here.site = above(here.site);
      const double distance = (start.site - here.site).head<2>().norm();
      planner.append(move(here, above(start.site), std::max(0.25, 1.875 * distance / o.travel_speed), frame), w.joints,
                     w.uv);
      here.site = above(start.site);
    }
    planner.append(move(here, start.site, o.lift_time, frame), w.joints, w.uv);
    planner.append(move(start, start.site, o.settle_time, frame), w.joints, w.uv);
    const StrokeTargets& st = targets[i];
    const Segment stroke{st.duration() * seconds_per_unit, static_cast<int>(i), [&st](double s) { return st.at(s); }};
    w.scales.push_back(planner.append(stroke, w.joints, w.uv));
    here = st.end();
  }
  planner.append(move(here, above(here.site), o.lift_time, frame), w.joints, w.uv);
  here.site = above(here.site);
  planner.append(move(here, here.site, o.settle_time, frame), w.joints, w.uv);
  differentiate(w.joints, arm.timestep);
  return w;
}

// Runs the plan in the simulation and records every step and the ink.
void simulate(const std::shared_ptr<const Model>& model, const BrushGeometry& brush, const WriterOptions& o,
              const WritingPlan& w, const PaperFrame& frame, int width, int height, ExecutionResult& r,
              long& saturated) {
  const JointPlan& plan = w.joints;
  const Eigen::Index n = static_cast<Eigen::Index>(plan.q.size());
  r.time.resize(n);
  r.tip.resize(n, 7);
  r.tip_canvas.resize(n, 2);
  r.target_canvas.resize(n, 2);
  r.pressure.resize(n);
  r.width.resize(n);
  r.contact.resize(n);
  r.stroke.resize(n);
  r.joint_position.resize(n, kArmJoints);
  r.joint_velocity.resize(n, kArmJoints);
  Simulation sim(model, w.home);
  sim.set_gains(o.bandwidth_hz);
  Ink ink(width, height, 4);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    sim.step(plan.q[ks], plan.qd[ks], plan.qdd[ks]);
    const SimState& s = sim.state();
    r.time[k] = s.time;
    r.tip.row(k) << s.tip.transpose(), s.tip_quat.transpose();
    r.tip_canvas.row(k) = frame.canvas(s.tip.head<2>()).transpose();
    r.target_canvas.row(k) = w.uv[ks].transpose();
    r.pressure[k] = s.normal_force;
    r.contact[k] = s.contact ? 1 : 0;
    r.width[k] = s.contact ? 2.0 * brush.radius(s.compression) / frame.metres_per_px() : 0.0;
    r.stroke[k] = plan.stroke[ks];
    r.joint_position.row(k) = s.q.transpose();
    r.joint_velocity.row(k) = s.qd.transpose();
    ink.press(r.tip_canvas.row(k).transpose(), 0.5 * r.width[k], s.contact);
  }
  r.written = ink.image();
  saturated = sim.saturated_steps();
}

// Per stroke: its steps, tracking error against the commanded site, contact, duration, notes.
ExecutedStroke summarise(const ExecutionResult& r, const WritingPlan& w, int stroke, std::string note) {
  ExecutedStroke e;
  const Eigen::Index n = r.steps();
  e.first = n;
  for (Eigen::Index k = 0; k < n; ++k)
    if (r.stroke[k] == stroke) e.first = std::min(e.first, k), e.last = k;
  double sum = 0.0;
  int touching = 0;
  for (Eigen::Index k = e.first; k <= e.last; ++k) {
    const Eigen::Vector2d target = w.joints.site[static_cast<std::size_t>(k)].head<2>();
    const double err = (r.tip.row(k).head<2>().transpose() - target).norm();
    sum += err * err;
    e.tracking_max = std::max(e.tracking_max, err);
    touching += r.contact[k];
  }
  const double steps = static_cast<double>(e.last - e.first + 1);
  e.tracking_rmse = std::sqrt(sum / steps);
  e.contact_fraction = touching / steps;
  e.seconds = steps * r.dt;
  e.time_scale = w.scales[static_cast<std::size_t>(stroke)];
  if (e.time_scale > 1.0)
    note += "slowed down " + std::to_string(e.time_scale) +
            " times: at the learnt speed a joint would exceed its velocity or acceleration limit; ";
  if (!note.empty()) note.resize(note.size() - 2);
  e.note = note;
  return e;
}

}  // namespace

ExecutionResult write(const std::shared_ptr<const Model>& model, const BrushGeometry& brush, const WriterOptions& o,
                      const ExecutionRequest& q) {
  const double cpu0 = cpu_now();
  const ArmDescription& arm = model->arm();
  const PaperFrame frame(q.paper, q.width, q.height);
  IkOptions fine;
  fine.tolerance = 1e-7;  // smooth finite-difference velocities
  InverseKinematics ik(model, fine);
  check_placement(ik, frame, q.width, q.height, arm.brush_travel);
  const PressCalibration cal = press_test(model, brush, q.paper.centre, o.calibration_points);

  std::vector<StrokeTargets> targets;
  std::vector<std::string> notes(q.strokes.size());
  targets.reserve(q.strokes.size());
  for (std::size_t i = 0; i < q.strokes.size(); ++i)
    targets.emplace_back(q.strokes[i], q.brush_scale, frame, brush, cal, o, arm.brush_travel, notes[i]);
  const WritingPlan w = plan_writing(ik, arm, o, targets, q.seconds_per_unit, frame);

  ExecutionResult r;
  r.dt = arm.timestep;
  long saturated = 0;
  simulate(model, brush, o, w, frame, q.width, q.height, r, saturated);
  for (std::size_t i = 0; i < targets.size(); ++i) r.strokes.push_back(summarise(r, w, static_cast<int>(i), notes[i]));
  if (saturated > 0) r.notes.push_back(std::to_string(saturated) + " steps had a joint torque at its motor's limit");
  r.joint_names = arm.joint_names;
  r.joint_limits = arm.joint_limits;
  r.velocity_limits = arm.velocity_limits;
  r.calibration.resize(cal.depth.size(), 4);
  r.calibration.col(0) = cal.depth;
  r.calibration.col(1) = cal.compression;
  r.calibration.col(2) = cal.force;
  r.calibration.col(3) = cal.width / frame.metres_per_px();
  r.cpu_seconds = cpu_now() - cpu0;
  return r;
}

}  // namespace inklearn::mujoco_arm
