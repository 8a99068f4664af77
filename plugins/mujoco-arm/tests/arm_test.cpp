// The arm engine against known answers: inverse kinematics, the press-test calibration and
// MuJoCo's errors turned into inklearn errors (never an exit()).
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "arm.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/test/matchers.hpp"

namespace {

using inklearn::test::MessageHas;
using namespace inklearn::mujoco_arm;
using Catch::Matchers::Contains;

std::string arm_xml() {
  std::ifstream in(INKLEARN_ARM_XML);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::shared_ptr<const Model> arm() {
  static const auto model = Model::from_xml(arm_xml(), "arm.xml");
  return model;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("the arm model has six limited joints, velocity limits and the brush spring") {
  const ArmDescription& a = arm()->arm();
  REQUIRE(a.joint_names.size() == 6);
  CHECK(a.joint_limits(2, 1) == Approx(3.1416));
  CHECK(a.velocity_limits.minCoeff() == Approx(3.1416));
  CHECK(a.timestep == Approx(0.002));
  CHECK(a.brush_stiffness == Approx(150));
  CHECK(a.brush_travel == Approx(0.010));
}

TEST_CASE("IK reaches targets over the paper within 0.1 mm, tool pointing down") {
  InverseKinematics ik(arm());
  Kinematics fk(arm());
  int solved = 0;
  for (double x = 0.30; x <= 0.601; x += 0.05)
    for (double y = -0.15; y <= 0.151; y += 0.05)
      for (double z : {-0.008, 0.0, 0.05}) {
        const Eigen::Vector3d target(x, y, z);
        const IkResult r = ik.solve_from_home(target);
        REQUIRE(r.reached);
        Eigen::Vector3d p;
        Eigen::Matrix3d rot;
        fk.evaluate(r.q, p, rot, nullptr);  // independent check of the answer
        CHECK((p - target).norm() < 1e-4);
        CHECK(rot.col(2).dot(Eigen::Vector3d(0, 0, -1)) > 0.9999);
        const auto& lim = arm()->arm().joint_limits;
        CHECK(((r.q - lim.col(0)).array() >= 0).all());
        CHECK(((lim.col(1) - r.q).array() >= 0).all());
        ++solved;
      }
  CHECK(solved == 147);
}

TEST_CASE("IK reports targets out of reach") {
  InverseKinematics ik(arm());
  const IkResult far = ik.solve_from_home(Eigen::Vector3d(1.3, 0.0, 0.0));  // reach is about 0.85 m
  CHECK_FALSE(far.reached);
  CHECK(far.position_error > 0.2);
  const IkResult below = ik.solve_from_home(Eigen::Vector3d(0.0, 0.0, -0.5));
  CHECK_FALSE(below.reached);
}

TEST_CASE("the press test's width calibration is monotone, physical and reproducible") {
  const BrushGeometry brush;
  const PressCalibration a = press_test(arm(), brush, Eigen::Vector2d(0.45, 0.0), 6);
  const PressCalibration b = press_test(arm(), brush, Eigen::Vector2d(0.45, 0.0), 6);
  REQUIRE(a.width.size() == 6);
  for (Eigen::Index i = 1; i < a.width.size(); ++i) {
    CHECK(a.width[i] > a.width[i - 1]);
    CHECK(a.force[i] > a.force[i - 1]);
  }
  for (Eigen::Index i = 0; i < a.width.size(); ++i) {
    CHECK(a.width[i] == b.width[i]);  // bit for bit
    CHECK(a.compression[i] == b.compression[i]);
    // The tip sinks slightly into the soft contact, so compression is a little below depth.
    CHECK(a.compression[i] < a.depth[i]);
    CHECK(a.compression[i] > a.depth[i] - 0.5e-3);
    // Spring 150 N/m plus the bristles' weight (0.01 kg): the force follows from the compression.
    CHECK(a.force[i] == Approx(150 * a.compression[i] + 0.0981).margin(0.02));
    CHECK(a.width[i] == Approx(2 * brush.radius(a.compression[i])));
  }
  CHECK(a.depth_for(a.compression[2]) == Approx(a.depth[2]));
}

TEST_CASE("a corrupt or incomplete MJCF is a DataError naming the problem") {
  CHECK_THROWS_MATCHES(Model::from_xml("<mujoco><worldbody><body></mujoco>", "broken.xml"), inklearn::DataError,
                       MessageHas({"broken.xml", "MuJoCo cannot load"}));
  CHECK_THROWS_MATCHES(Model::from_xml(replaced(arm_xml(), "name=\"velocity_limits\"", "name=\"speeds\""), "no.xml"),
                       inklearn::DataError, MessageHas({"velocity_limits"}));
  CHECK_THROWS_MATCHES(Model::from_xml(replaced(arm_xml(), "site name=\"tip\"", "site name=\"point\""), "no.xml"),
                       inklearn::DataError, MessageHas({"site named 'tip'"}));
}

TEST_CASE("a MuJoCo error inside the physics becomes an AlgorithmError, not an exit") {
  // A 1600-byte stack (nstack 200) is enough to compile the model but not for a step with the
  // brush on the paper: MuJoCo calls mju_error ("Stack overflow"), whose default handler exits.
  const auto tiny = Model::from_xml(
      replaced(arm_xml(), "<size nconmax=\"8\" njmax=\"32\"/>", "<size nconmax=\"8\" njmax=\"32\" nstack=\"200\"/>"),
      "tiny-stack.xml");
  InverseKinematics ik(arm());
  const IkResult pressed = ik.solve_from_home(Eigen::Vector3d(0.45, 0.0, -0.002));
  REQUIRE(pressed.reached);
  CHECK_THROWS_MATCHES(Simulation(tiny, pressed.q), inklearn::AlgorithmError, MessageHas({"MuJoCo error", "Stack"}));
  // The process goes on and MuJoCo still works.
  Simulation fine(arm(), pressed.q);
  fine.step(pressed.q, JointVector::Zero(), JointVector::Zero());
  CHECK(fine.state().contact);
}

TEST_CASE("a raised MuJoCo warning counter stops the simulation with its meaning") {
  // A 1e9 N/m brush spring is far too stiff for the 2 ms step: the accelerations blow up.
  const auto stiff = Model::from_xml(replaced(arm_xml(), "stiffness=\"150\"", "stiffness=\"1e9\""), "stiff.xml");
  InverseKinematics ik(stiff);
  const IkResult above = ik.solve_from_home(Eigen::Vector3d(0.45, 0.0, 0.002));
  REQUIRE(above.reached);
  Simulation sim(stiff, above.q);
  auto run = [&] {
    for (int k = 0; k < 200; ++k) sim.step(above.q, JointVector::Zero(), JointVector::Zero());
  };
  CHECK_THROWS_MATCHES(run(), inklearn::AlgorithmError, MessageHas({"MuJoCo warning", "unstable"}));
}
