#include "graph.hpp"

#include <algorithm>
#include <map>

namespace inklearn::skeleton {
namespace {

constexpr int kDx[8] = {1, 0, -1, 0, 1, -1, -1, 1};  // 4 orthogonal, then 4 diagonal offsets
constexpr int kDy[8] = {0, 1, 0, -1, 1, 1, -1, -1};

class Pixels {
 public:
  explicit Pixels(const cv::Mat& m) : m_(m) {}
  bool on(int x, int y) const { return x >= 0 && y >= 0 && x < m_.cols && y < m_.rows && m_.at<uchar>(y, x) != 0; }
  bool on(cv::Point p) const { return on(p.x, p.y); }

  /// The m-adjacent skeleton neighbours of p.
  std::vector<cv::Point> neighbours(cv::Point p) const {
    std::vector<cv::Point> out;
    for (int k = 0; k < 8; ++k) {
      const cv::Point q(p.x + kDx[k], p.y + kDy[k]);
      if (!on(q)) continue;
      // A diagonal neighbour is reached through a shared 4-neighbour when there is one.
      if (k >= 4 && (on(p.x + kDx[k], p.y) || on(p.x, p.y + kDy[k]))) continue;
      out.push_back(q);
    }
    return out;
  }

 private:
  const cv::Mat& m_;
};

// build_graph in its steps, on the per-pixel state they share: which pixels are interior to a
// branch (two neighbours), the node each other pixel belongs to, and which interior pixels a
// traced branch has passed.
class GraphBuilder {
 public:
  explicit GraphBuilder(const cv::Mat& skeleton)
      : px_(skeleton),
        w_(skeleton.cols),
        h_(skeleton.rows),
        node_of_(static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_), -1),
        interior_(node_of_.size(), 0),
        visited_(node_of_.size(), 0) {}

  Graph build() {
    mark_interior();
    group_nodes();
    trace_branches();
    trace_loops();
    return std::move(g_);
  }

 private:
  int index(cv::Point p) const { return p.y * w_ + p.x; }

  // Classify pixels: those with two neighbours are interior to a branch.
  void mark_interior() {
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        if (!px_.on(x, y)) continue;
        const std::size_t deg = px_.neighbours({x, y}).size();
        if (deg == 2) interior_[static_cast<std::size_t>(index({x, y}))] = 1;
      }
  }

  // Every other pixel is a node: an end point alone, junction pixels that touch (8-connected)
  // grouped into one.
  void group_nodes() {
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        const cv::Point p(x, y);
        if (!px_.on(p) || interior_[static_cast<std::size_t>(index(p))] ||
            node_of_[static_cast<std::size_t>(index(p))] >= 0)
          continue;
        add_node(p);
      }
  }

  // The node of pixel p, with the junction pixels it touches when it is a junction.
  void add_node(cv::Point p) {
    Node n;
    n.junction = px_.neighbours(p).size() >= 3;
    std::vector<cv::Point> stack{p};
    node_of_[static_cast<std::size_t>(index(p))] = static_cast<int>(g_.nodes.size());
    while (!stack.empty()) {
      const cv::Point q = stack.back();
      stack.pop_back();
      n.pixels.push_back(q);
      if (!n.junction) continue;
      for (int k = 0; k < 8; ++k) {
        const cv::Point r(q.x + kDx[k], q.y + kDy[k]);
        if (!px_.on(r) || interior_[static_cast<std::size_t>(index(r))] ||
            node_of_[static_cast<std::size_t>(index(r))] >= 0)
          continue;
        if (px_.neighbours(r).size() < 3) continue;
        node_of_[static_cast<std::size_t>(index(r))] = static_cast<int>(g_.nodes.size());
        stack.push_back(r);
      }
    }
    cv::Point2d c(0, 0);
    for (const cv::Point& q : n.pixels) c += cv::Point2d(q);
    n.centre = c * (1.0 / static_cast<double>(n.pixels.size()));
    g_.nodes.push_back(std::move(n));
  }

  // Trace a chain from node pixel `start` through its neighbour `first`.
  Branch trace(cv::Point start, cv::Point first) {
    Branch b;
    b.from = node_of_[static_cast<std::size_t>(index(start))];
    b.pixels = {start, first};
    cv::Point prev = start, cur = first;
    while (interior_[static_cast<std::size_t>(index(cur))]) {
      visited_[static_cast<std::size_t>(index(cur))] = 1;
      cv::Point next = cur;
      for (const cv::Point& q : px_.neighbours(cur))
        if (q != prev) next = q;
      if (next == cur ||
          (visited_[static_cast<std::size_t>(index(next))] && interior_[static_cast<std::size_t>(index(next))]))
        break;  // cannot happen on a consistent skeleton; guards against endless walks
      prev = cur;
      cur = next;
      b.pixels.push_back(cur);
    }
    b.to = node_of_[static_cast<std::size_t>(index(cur))];
    return b;
  }

  // The branches leaving each node: traced chains, and two-pixel branches between adjacent nodes.
  void trace_branches() {
    for (std::size_t n = 0; n < g_.nodes.size(); ++n) {
      for (const cv::Point& p : g_.nodes[n].pixels) {
        for (const cv::Point& q : px_.neighbours(p)) {
          const int qi = index(q);
          if (interior_[static_cast<std::size_t>(qi)]) {
            if (!visited_[static_cast<std::size_t>(qi)]) g_.branches.push_back(trace(p, q));
          } else if (node_of_[static_cast<std::size_t>(qi)] != static_cast<int>(n) && index(p) < qi) {
            g_.branches.push_back({{p, q}, static_cast<int>(n), node_of_[static_cast<std::size_t>(qi)]});
          }
        }
      }
    }
  }

  // What is left unvisited are closed loops of interior pixels.
  void trace_loops() {
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        const cv::Point p(x, y);
        if (!interior_[static_cast<std::size_t>(index(p))] || visited_[static_cast<std::size_t>(index(p))]) continue;
        Branch b;
        cv::Point prev = p, cur = p;
        do {
          visited_[static_cast<std::size_t>(index(cur))] = 1;
          b.pixels.push_back(cur);
          cv::Point next = cur;
          for (const cv::Point& q : px_.neighbours(cur))
            if (q != prev && !visited_[static_cast<std::size_t>(index(q))]) next = q;
          prev = cur;
          cur = next;
        } while (cur != prev);
        b.pixels.push_back(p);  // closed
        g_.branches.push_back(std::move(b));
      }
  }

  const Pixels px_;
  const int w_, h_;
  std::vector<int> node_of_;
  std::vector<char> interior_, visited_;
  Graph g_;
};

}  // namespace

std::vector<int> Graph::degree() const {
  std::vector<int> d(nodes.size(), 0);
  for (const Branch& b : branches) {
    if (b.from >= 0) ++d[static_cast<std::size_t>(b.from)];
    if (b.to >= 0) ++d[static_cast<std::size_t>(b.to)];
  }
  return d;
}

Graph build_graph(const cv::Mat& skeleton) { return GraphBuilder(skeleton).build(); }

Graph prune_spurs(cv::Mat& skeleton, double min_length) {
  for (int pass = 0; pass < 50; ++pass) {
    Graph g = build_graph(skeleton);
    const std::vector<int> deg = g.degree();
    // Spurs per junction, shortest first.
    std::map<int, std::vector<std::size_t>> spurs;
    for (std::size_t i = 0; i < g.branches.size(); ++i) {
      const Branch& b = g.branches[i];
      if (b.from < 0 || static_cast<double>(b.pixels.size()) >= min_length) continue;
      const bool from_end = !g.nodes[static_cast<std::size_t>(b.from)].junction;
      const bool to_end = !g.nodes[static_cast<std::size_t>(b.to)].junction;
      if (from_end == to_end) continue;
      spurs[from_end ? b.to : b.from].push_back(i);
    }
    bool changed = false;
    for (auto& [junction, list] : spurs) {
      std::sort(list.begin(), list.end(), [&](std::size_t a, std::size_t b) {
        return g.branches[a].pixels.size() < g.branches[b].pixels.size();
      });
      const int removable = deg[static_cast<std::size_t>(junction)] - 2;
      for (int k = 0; k < removable && k < static_cast<int>(list.size()); ++k) {
        for (const cv::Point& p : g.branches[list[static_cast<std::size_t>(k)]].pixels) {
          bool in_junction = false;
          for (const cv::Point& q : g.nodes[static_cast<std::size_t>(junction)].pixels) in_junction |= p == q;
          if (!in_junction) skeleton.at<uchar>(p) = 0;
        }
        changed = true;
      }
    }
    if (!changed) return g;
  }
  return build_graph(skeleton);
}

}  // namespace inklearn::skeleton
