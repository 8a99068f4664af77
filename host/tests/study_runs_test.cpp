// Comparison studies: JSON merge patch (RFC 7386 examples) and the runs.jsonl resume logic
// (complete rows kept, a cut-off last line dropped and cut away, a damaged middle line refused).
#include <catch2/catch.hpp>

#include <fstream>
#include <thread>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/study.hpp"
#include "inklearn/host/study_runs.hpp"
#include "scratch.hpp"

using namespace inklearn::host::study;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {
std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
json row(const std::string& item, const std::string& variant, int seed) {
  return {{"item", item}, {"variant", variant}, {"seed", seed}, {"status", "ok"}};
}
}  // namespace

TEST_CASE("study: merge patch follows RFC 7386") {
  // The RFC's appendix A test cases.
  CHECK(merge_patch(json{{"a", "b"}}, json{{"a", "c"}}) == json{{"a", "c"}});
  CHECK(merge_patch(json{{"a", "b"}}, json{{"b", "c"}}) == json({{"a", "b"}, {"b", "c"}}));
  CHECK(merge_patch(json{{"a", "b"}}, json{{"a", nullptr}}) == json::object());
  CHECK(merge_patch(json({{"a", "b"}, {"b", "c"}}), json{{"a", nullptr}}) == json{{"b", "c"}});
  CHECK(merge_patch(json{{"a", json::array({"b"})}}, json{{"a", "c"}}) == json{{"a", "c"}});
  CHECK(merge_patch(json{{"a", "c"}}, json{{"a", json::array({"b"})}}) == json{{"a", json::array({"b"})}});
  CHECK(merge_patch(json{{"a", {{"b", "c"}}}}, json{{"a", {{"b", "d"}, {"c", nullptr}}}}) == json{{"a", {{"b", "d"}}}});
  CHECK(merge_patch(json{{"a", json::array({{{"b", "c"}}})}}, json{{"a", json::array({1})}}) ==
        json{{"a", json::array({1})}});
  CHECK(merge_patch(json::array({"a", "b"}), json::array({"c", "d"})) == json::array({"c", "d"}));
  CHECK(merge_patch(json{{"a", "b"}}, json::array({"c"})) == json::array({"c"}));
  CHECK(merge_patch(json{{"a", "foo"}}, nullptr) == nullptr);
  CHECK(merge_patch(json{{"a", "foo"}}, "bar") == "bar");
  CHECK(merge_patch(json{{"e", nullptr}}, json{{"a", 1}}) == json({{"e", nullptr}, {"a", 1}}));
  CHECK(merge_patch(json::array({1, 2}), json({{"a", "b"}, {"c", nullptr}})) == json{{"a", "b"}});
  CHECK(merge_patch(json::object(), json{{"a", {{"bb", {{"ccc", nullptr}}}}}}) ==
        json{{"a", {{"bb", json::object()}}}});
  // A pipeline-config shaped example: swap a plugin and change one parameter, keep the rest.
  const json base = {{"mixture", {{"plugin", "gmm"}, {"params", {{"components", 6}, {"tol", 1e-6}}}}}, {"seed", 1}};
  const json patched = merge_patch(base, {{"mixture", {{"plugin", "fgmm"}, {"params", {{"components", 7}}}}}});
  CHECK(patched["mixture"]["plugin"] == "fgmm");
  CHECK(patched["mixture"]["params"] == json({{"components", 7}, {"tol", 1e-6}}));
  CHECK(patched["seed"] == 1);
}

TEST_CASE("study: runs.jsonl keeps complete rows and drops a cut-off last line") {
  const fs::path file = inklearn::test::scratch("runs-partial.jsonl");
  const std::string good = row("a", "GMM", 1).dump() + "\n" + row("b", "GMM", 1).dump() + "\n";
  std::ofstream(file, std::ios::binary) << good << R"({"item": "c", "variant": "GM)";
  const RunLogContents c = read_run_log(file);
  REQUIRE(c.rows.size() == 2);
  CHECK(c.partial_tail);
  CHECK(c.valid_bytes == good.size());
  const std::set<RunKey> done = completed_runs(c);
  CHECK(done.count(RunKey{"a", "GMM", 1}) == 1);
  CHECK(done.count(RunKey{"c", "GMM", 1}) == 0);
  {  // resuming cuts the partial line away before appending
    RunLog log(file);
    CHECK(log.dropped_torn_tail());
    log.append(row("c", "GMM", 1));
  }
  CHECK(read_text(file) == good + row("c", "GMM", 1).dump() + "\n");
  const RunLogContents again = read_run_log(file);
  CHECK(again.rows.size() == 3);
  CHECK_FALSE(again.partial_tail);
}

TEST_CASE("study: a complete last line without its newline is still a partial write") {
  const fs::path file = inklearn::test::scratch("runs-nonewline.jsonl");
  std::ofstream(file, std::ios::binary) << row("a", "X", 2).dump() << "\n" << row("b", "X", 2).dump();
  const RunLogContents c = read_run_log(file);
  CHECK(c.rows.size() == 1);
  CHECK(c.partial_tail);
}

TEST_CASE("study: a whole last line that is not a run record is damage, not a cut-off write") {
  const fs::path file = inklearn::test::scratch("runs-bad-last.jsonl");
  std::ofstream(file, std::ios::binary) << row("a", "X", 1).dump() << "\n"
                                        << R"({"item": null, "variant": "X", "seed": "x"})"
                                        << "\n";
  CHECK_THROWS_WITH(read_run_log(file), Catch::Matchers::Contains("runs-bad-last.jsonl:2: not a run record"));
}

TEST_CASE("study: an absent runs.jsonl is an empty study; a damaged middle line is refused") {
  const RunLogContents none = read_run_log(inklearn::test::scratch("no-such-runs.jsonl"));
  CHECK(none.rows.empty());
  CHECK(none.valid_bytes == 0);
  const fs::path file = inklearn::test::scratch("runs-damaged.jsonl");
  std::ofstream(file, std::ios::binary) << row("a", "X", 1).dump() << "\n{not json\n"
                                        << row("b", "X", 1).dump() << "\n";
  CHECK_THROWS_WITH(read_run_log(file), Catch::Matchers::Contains("runs-damaged.jsonl:2: not a run record"));
  const fs::path blank = inklearn::test::scratch("runs-blank.jsonl");
  std::ofstream(blank, std::ios::binary) << row("a", "X", 1).dump() << "\n\n" << row("b", "X", 1).dump() << "\n";
  CHECK(read_run_log(blank).rows.size() == 2);
}

TEST_CASE("study: run log appends from several threads give whole lines") {
  const fs::path file = inklearn::test::scratch("runs-threads.jsonl");
  {
    RunLog log(file);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] {
        for (int i = 0; i < 50; ++i) log.append(row("item" + std::to_string(i), "v" + std::to_string(t), 1));
      });
    for (auto& th : threads) th.join();
  }
  const RunLogContents c = read_run_log(file);
  CHECK(c.rows.size() == 200);
  CHECK_FALSE(c.partial_tail);
  CHECK(completed_runs(c).size() == 200);
}
