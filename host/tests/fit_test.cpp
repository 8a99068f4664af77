#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/core/rng.hpp"
#include "inklearn/host/fit.hpp"
#include "inklearn/host/pipeline.hpp"
#include "inklearn/host/progress.hpp"
#include "inklearn/host/schemas.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace inklearn::host;

namespace {
// Two well-separated 2-D clusters of 200 points each, with a header line.
fs::path two_clusters() {
  const fs::path p = inklearn::test::scratch("points.csv");
  std::ofstream out(p);
  out << "x,y\n";
  inklearn::Rng rng(3);
  for (int i = 0; i < 400; ++i) {
    const double cx = i % 2 == 0 ? -5.0 : 5.0;
    out << cx + 0.5 * rng.normal() << "," << 0.5 * rng.normal() << "\n";
  }
  return p;
}
// gmm with two components on two_clusters(), into the fresh scratch folder `out`.
FitOptions two_cluster_fit(const std::string& out) {
  FitOptions o;
  o.plugin_id = "gmm";
  o.data = two_clusters();
  o.params = {{"components", 2}};
  o.out = inklearn::test::scratch(out);
  o.force = true;
  return o;
}
}  // namespace

TEST_CASE("fit: mixture.json holds the fitted mixture and validates against its schema") {
  const auto registry = make_registry({});
  if (!registry->contains("gmm")) {
    WARN("SKIPPED: the gmm plugin is not built");
    return;
  }
  FitOptions o = two_cluster_fit("fit_out");
  o.seed = 5;
  std::ostringstream log;
  StreamProgress progress(log);
  const nlohmann::json doc = run_fit(o, *registry, progress).document;
  const nlohmann::json written = nlohmann::json::parse(std::ifstream(o.out / "mixture.json"));
  CHECK(written == doc);
  CHECK(inklearn::validate_against_schema(schema("fit-result"), written).empty());
  CHECK(written["plugin"]["id"] == "gmm");
  CHECK(written["seed"] == 5);
  CHECK(written["data"]["samples"] == 400);
  CHECK(written["params"]["components"] == 2);
  REQUIRE(written["mixture"]["components"].size() == 2);
  const auto& m0 = written["mixture"]["components"][0]["mean"];
  CHECK(std::abs(std::abs(m0[0].get<double>()) - 5.0) < 0.2);  // one cluster centre recovered
  CHECK(written["log_likelihood_trace"].size() == static_cast<std::size_t>(written["iterations"].get<int>()));
  CHECK_THAT(log.str(), Contains("[fit]"));
  const inklearn::Mixture back = inklearn::Mixture::from_json(written["mixture"]);
  CHECK(back.size() == 2);
}

TEST_CASE("fit --figures: components.png for 2-D points, em_trace.png always, a note for other dimensions") {
  const auto registry = make_registry({});
  if (!registry->contains("gmm")) {
    WARN("SKIPPED: the gmm plugin is not built");
    return;
  }
  std::ostringstream log;
  StreamProgress progress(log, true);
  FitOptions o = two_cluster_fit("fit_no_figures");
  const FitRun plain = run_fit(o, *registry, progress);
  CHECK(plain.figures.empty());
  CHECK_FALSE(fs::exists(o.out / "em_trace.png"));

  o.figures = true;
  o.out = inklearn::test::scratch("fit_figures");
  const FitRun two_d = run_fit(o, *registry, progress);
  CHECK(two_d.figures == std::vector<std::string>{"components.png", "em_trace.png"});
  CHECK(two_d.notes.empty());
  CHECK(fs::file_size(o.out / "components.png") > 1000);
  CHECK(fs::file_size(o.out / "em_trace.png") > 1000);

  const fs::path three = inklearn::test::scratch("points3.csv");
  {
    std::ofstream out(three);
    inklearn::Rng rng(4);
    for (int i = 0; i < 100; ++i) out << rng.normal() << "," << rng.normal() << "," << rng.normal() << "\n";
  }
  o.data = three;
  o.out = inklearn::test::scratch("fit_figures_3d");
  const FitRun three_d = run_fit(o, *registry, progress);
  CHECK(three_d.figures == std::vector<std::string>{"em_trace.png"});
  REQUIRE(three_d.notes.size() == 1);
  CHECK_THAT(three_d.notes[0], Contains("3-D") && Contains("2-D"));
  CHECK_FALSE(fs::exists(o.out / "components.png"));
  CHECK(fs::exists(o.out / "em_trace.png"));
}

TEST_CASE("fit: unknown plugins, bad params and bad data fail before anything is written") {
  const auto registry = make_registry({});
  std::ostringstream log;
  StreamProgress progress(log, true);
  FitOptions o;
  o.plugin_id = "gmx";
  o.data = two_clusters();
  o.out = inklearn::test::scratch("fit_never");
  CHECK_THROWS_WITH(run_fit(o, *registry, progress), Contains("--plugin: unknown plugin 'gmx'"));
  CHECK_FALSE(fs::exists(o.out));
  o.plugin_id = "gmm";
  o.data = "/nonexistent/points.csv";
  CHECK_THROWS_WITH(run_fit(o, *registry, progress), Contains("/nonexistent/points.csv"));
  CHECK_FALSE(fs::exists(o.out));
  if (!registry->contains("gmm")) return;
  o.data = two_clusters();
  o.params = {{"tolx", 1}};
  CHECK_THROWS_WITH(run_fit(o, *registry, progress), Contains("--param/tolx: unknown parameter"));
  CHECK_FALSE(fs::exists(o.out));
}
