#include "join.hpp"

#include "corners.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <tuple>

namespace inklearn::skeleton {
namespace {

// One end of a branch: end 0 is its first pixel, end 1 its last.
struct End {
  int branch;
  int end;
  bool operator<(const End& o) const { return std::tie(branch, end) < std::tie(o.branch, o.end); }
  bool operator==(const End& o) const { return branch == o.branch && end == o.end; }
};

std::vector<cv::Point> oriented(const Branch& b, int end) {
  std::vector<cv::Point> p = b.pixels;
  if (end == 1) std::reverse(p.begin(), p.end());
  return p;
}

// Union-find over the nodes of a graph (with path halving).
class NodeSets {
 public:
  explicit NodeSets(std::size_t n) : root_(n) { std::iota(root_.begin(), root_.end(), 0); }

  int find(int n) {
    while (root_[static_cast<std::size_t>(n)] != n)
      n = root_[static_cast<std::size_t>(n)] = root_[static_cast<std::size_t>(root_[static_cast<std::size_t>(n)])];
    return n;
  }
  void unite(int a, int b) { root_[static_cast<std::size_t>(find(a))] = find(b); }

 private:
  std::vector<int> root_;
};

// Merge junctions joined by short branches; the merged branches are marked in `done`.
NodeSets merge_junctions(const Graph& graph, const JoinOptions& options, std::vector<char>& done) {
  NodeSets sets(graph.nodes.size());
  for (std::size_t i = 0; i < graph.branches.size(); ++i) {
    const Branch& b = graph.branches[i];
    if (b.from < 0 || b.from == b.to || static_cast<double>(b.pixels.size()) > options.merge_length) continue;
    if (!graph.nodes[static_cast<std::size_t>(b.from)].junction ||
        !graph.nodes[static_cast<std::size_t>(b.to)].junction)
      continue;
    sets.unite(b.from, b.to);
    done[i] = 1;
  }
  return sets;
}

// Branch ends at each (merged) node.
std::map<int, std::vector<End>> ends_at_nodes(const Graph& graph, NodeSets& sets, const std::vector<char>& done) {
  std::map<int, std::vector<End>> at_node;
  for (std::size_t i = 0; i < graph.branches.size(); ++i) {
    const Branch& b = graph.branches[i];
    if (b.from < 0 || done[i]) continue;
    at_node[sets.find(b.from)].push_back({static_cast<int>(i), 0});
    at_node[sets.find(b.to)].push_back({static_cast<int>(i), 1});
  }
  return at_node;
}

// Cosines of the largest turns JoinOptions allows through a junction.
struct TurnLimits {
  double cos_max, cos_short, cos_cross;
};

TurnLimits turn_limits(const JoinOptions& options) {
  return {std::cos(options.max_turn_deg * std::numbers::pi / 180.0),
          std::cos(options.short_turn_deg * std::numbers::pi / 180.0),
          std::cos(options.cross_turn_deg * std::numbers::pi / 180.0)};
}

// Short branches from a junction to an end point, per branch end there: heads and hooks.
std::vector<char> short_ends(const Graph& graph, const JoinOptions& options, const std::vector<End>& ends) {
  std::vector<char> is_short;
  for (const End& e : ends) {
    const Branch& br = graph.branches[static_cast<std::size_t>(e.branch)];
    const int far = e.end == 0 ? br.to : br.from;
    is_short.push_back(!graph.nodes[static_cast<std::size_t>(far)].junction &&
                       static_cast<double>(br.pixels.size()) <= options.short_branch);
  }
  return is_short;
}

// The pairs of branch ends at a junction that may be joined, with their scores, lowest (joined
// first) first: a straight pair -s, a short branch at a wider angle 2 - s, a hook 2 (s = cosine of
// the turn through the junction).
std::vector<std::tuple<double, std::size_t, std::size_t>> scored_pairs(const std::vector<End>& ends,
                                                                       const std::vector<cv::Point2d>& dir,
                                                                       const std::vector<char>& is_short,
                                                                       const TurnLimits& limits) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t a = 0; a < ends.size(); ++a)
    for (std::size_t b = a + 1; b < ends.size(); ++b) {
      if (ends[a].branch == ends[b].branch) continue;  // a loop back to the same junction
      const double straight = -dir[a].dot(dir[b]);     // 1 when b continues a straight on
      if (straight >= limits.cos_max) {
        pairs.emplace_back(-straight, a, b);
      } else if (is_short[a] || is_short[b]) {
        // Travelling in along the long branch and out along the short one (or both ways if both short).
        const bool hook = (is_short[b] && hook_turn(-dir[a], dir[b])) || (is_short[a] && hook_turn(-dir[b], dir[a]));
        if (straight >= limits.cos_short)
          pairs.emplace_back(2.0 - straight, a, b);
        else if (hook)
          pairs.emplace_back(2.0, a, b);
      }
    }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Pairs the branch ends at one junction into `partner`, straightest pair first.
void pair_at_junction(const Graph& graph, const JoinOptions& options, const TurnLimits& limits,
                      const std::vector<End>& ends, std::map<End, End>& partner) {
  std::vector<cv::Point2d> dir;
  dir.reserve(ends.size());
  for (const End& e : ends)
    dir.push_back(leaving_direction(oriented(graph.branches[static_cast<std::size_t>(e.branch)], e.end), options.skip,
                                    options.span));
  const std::vector<char> is_short = short_ends(graph, options, ends);
  std::vector<char> used(ends.size(), 0);
  auto join = [&](std::size_t a, std::size_t b) {
    used[a] = used[b] = 1;
    partner[ends[a]] = ends[b];
    partner[ends[b]] = ends[a];
  };
  for (const auto& [score, a, b] : scored_pairs(ends, dir, is_short, limits))
    if (!used[a] && !used[b]) join(a, b);
  // A crossing (four or more ends) whose other two ends are left: the second stroke through it.
  std::vector<std::size_t> left;
  for (std::size_t a = 0; a < ends.size(); ++a)
    if (!used[a]) left.push_back(a);
  if (ends.size() >= 4 && left.size() == 2 && ends[left[0]].branch != ends[left[1]].branch &&
      -dir[left[0]].dot(dir[left[1]]) >= limits.cos_cross)
    join(left[0], left[1]);
}

// Walks from `start` (entering its branch at that end) through partnered junctions, marking the
// branches walked in `done`.
Chain walk(const Graph& graph, const std::map<End, End>& partner, std::vector<char>& done, End start) {
  Chain chain;
  End e = start;
  while (!done[static_cast<std::size_t>(e.branch)]) {
    done[static_cast<std::size_t>(e.branch)] = 1;
    const std::vector<cv::Point> p = oriented(graph.branches[static_cast<std::size_t>(e.branch)], e.end);
    auto& px = chain.pixels;
    if (!px.empty()) chain.joins.push_back(px.size() - 1);
    px.insert(px.end(), px.empty() || px.back() != p.front() ? p.begin() : p.begin() + 1, p.end());
    const End out{e.branch, 1 - e.end};
    const auto it = partner.find(out);
    if (it == partner.end()) break;
    e = it->second;
  }
  return chain;
}

}  // namespace

cv::Point2d leaving_direction(const std::vector<cv::Point>& pixels, double skip, double span) {
  const int n = static_cast<int>(pixels.size());
  if (n < 2) return {0, 0};
  int i1 = std::min(n - 1, static_cast<int>(std::lround(skip + span)));
  int i0 = std::min(static_cast<int>(std::lround(skip)), std::max(0, i1 - 2));
  if (i1 <= i0) i0 = 0;
  const cv::Point2d d(pixels[static_cast<std::size_t>(i1)] - pixels[static_cast<std::size_t>(i0)]);
  const double len = std::hypot(d.x, d.y);
  return len > 0 ? d * (1.0 / len) : cv::Point2d(0, 0);
}

std::vector<Chain> join_branches(const Graph& graph, const JoinOptions& options) {
  std::vector<char> done(graph.branches.size(), 0);  // merged branches are never walked
  NodeSets sets = merge_junctions(graph, options, done);
  const std::map<int, std::vector<End>> at_node = ends_at_nodes(graph, sets, done);
  // Pair ends at junctions, straightest pair first.
  std::map<End, End> partner;
  const TurnLimits limits = turn_limits(options);
  for (const auto& [node, ends] : at_node)
    if (graph.nodes[static_cast<std::size_t>(node)].junction) pair_at_junction(graph, options, limits, ends, partner);

  std::vector<Chain> strokes;
  // Chains with a free end first, then what is left (closed cycles of joins and loops).
  for (std::size_t i = 0; i < graph.branches.size(); ++i)
    for (int end = 0; end < 2; ++end)
      if (!done[i] && (graph.branches[i].from < 0 || !partner.count({static_cast<int>(i), end})))
        strokes.push_back(walk(graph, partner, done, {static_cast<int>(i), end}));
  for (std::size_t i = 0; i < graph.branches.size(); ++i)
    if (!done[i]) strokes.push_back(walk(graph, partner, done, {static_cast<int>(i), 0}));
  const std::vector<int> deg = graph.degree();
  for (std::size_t n = 0; n < graph.nodes.size(); ++n)
    if (deg[n] == 0) strokes.push_back({{graph.nodes[n].pixels.front()}, {}});
  return strokes;
}

}  // namespace inklearn::skeleton
