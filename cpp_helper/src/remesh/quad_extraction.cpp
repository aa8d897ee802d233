#include "quad_extraction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "mesh_error.h"

namespace sspq {

namespace {

// An integer label of a node, per coordinate: the iso-line number, or kNone where the node
// is not on an integer line of that coordinate. kNone sorts before every line number.
constexpr long long kNone = std::numeric_limits<long long>::min();
using Label = std::array<long long, 2>;

// A point where an integer iso-line crosses a mesh edge, in the chart of one of its faces:
// its position lambda along the edge (from corner i to corner i + 1), its labels there and
// its node.
struct Crossing {
  double lambda;
  Label label;
  int node;
};

using Vector3 = std::array<double, 3>;

// Sums left to right, the order of numpy's einsum and norm: the angles that order the edges
// around a node, and so the faces, are bit for bit those of the numpy implementation this
// replaced (compared on the sample shells).
double dot3(const Vector3& a, const Vector3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm3(const Vector3& a) { return std::sqrt(dot3(a, a)); }
Vector3 cross3(const Vector3& a, const Vector3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vector3 normalized3(const Vector3& a) {
  const double length = norm3(a);
  return {a[0] / length, a[1] / length, a[2] / length};
}

// (s, t) of a point in the next chart: R^p (s, t) + T with R (s, t) = (t, -s); kNone stays.
Label map_label(const Label& label, int p, const std::array<long long, 2>& T) {
  auto negated = [](long long x) { return x == kNone ? kNone : -x; };
  const long long s = label[0], t = label[1];
  const Label rotated = p == 0   ? Label{s, t}
                        : p == 1 ? Label{t, negated(s)}
                        : p == 2 ? Label{negated(s), negated(t)}
                                 : Label{negated(t), s};
  return {rotated[0] == kNone ? kNone : rotated[0] + T[0],
          rotated[1] == kNone ? kNone : rotated[1] + T[1]};
}

// R^p x, exact (the entries of R^p are 0 and +-1).
std::array<double, 2> rotate(int p, double s, double t) {
  switch (p) {
    case 0: return {s, t};
    case 1: return {t, -s};
    case 2: return {-s, -t};
    default: return {-t, s};
  }
}

// Barycentric coordinates of the 2D point in the parameter triangle X.
Vector3 parameter_barycentric(const std::array<std::array<double, 2>, 3>& X, double ps,
                              double pt) {
  const double d1s = X[1][0] - X[0][0], d1t = X[1][1] - X[0][1];
  const double d2s = X[2][0] - X[0][0], d2t = X[2][1] - X[0][1];
  const double dps = ps - X[0][0], dpt = pt - X[0][1];
  const double det = d1s * d2t - d1t * d2s;
  const double b1 = (dps * d2t - dpt * d2s) / det;
  const double b2 = (d1s * dpt - d1t * dps) / det;
  return {1.0 - b1 - b2, b1, b2};
}

[[noreturn]] void fail(const std::ostringstream& s) { throw InvalidMeshError(s.str()); }

// Most tests of a line through a face against the crossings of its edges: a second or so.
constexpr double kMaxLineLookups = 1e9;

[[noreturn]] void too_many_nodes() {
  std::ostringstream s;
  s << "quad extraction: the map has more than " << kMaxNodes << " iso-line crossings and "
    << "grid points (panels far smaller than the triangles, or a map that is not seamless)";
  fail(s);
}

// Integers k with lo < k < hi (strictly: the crossings of an edge), and with lo <= k <= hi
// (the lines meeting a face).
double strictly_between(double lo, double hi) {
  return std::max(0.0, std::ceil(hi) - std::floor(lo) - 1.0);
}
double between(double lo, double hi) {
  return std::max(0.0, std::floor(hi) - std::ceil(lo) + 1.0);
}

void check_inputs(const Vertices& V, const Faces& F, const Faces& across, const Faces& twin,
                  const Faces& matching, const CornerParameters& uv,
                  double boundary_corner_deg) {
  if (!std::isfinite(boundary_corner_deg) || boundary_corner_deg < 0.0 ||
      boundary_corner_deg > 180.0)
    throw std::invalid_argument("boundary_corner_deg must be an angle in [0, 180] degrees, got " +
                                std::to_string(boundary_corner_deg));
  const Eigen::Index n = V.rows(), m = F.rows();
  std::ostringstream s;
  if (across.rows() != m || twin.rows() != m || matching.rows() != m || uv.rows() != m) {
    s << "quad extraction: F has " << m << " faces but across, twin, matching and uv have "
      << across.rows() << ", " << twin.rows() << ", " << matching.rows() << " and "
      << uv.rows() << " rows";
    fail(s);
  }
  for (Eigen::Index v = 0; v < n; ++v)
    if (!V.row(v).allFinite()) {
      s << "vertex " << v << " has a NaN or infinite coordinate";
      fail(s);
    }
  for (Eigen::Index f = 0; f < m; ++f) {
    for (int i = 0; i < 3; ++i)
      if (F(f, i) < 0 || F(f, i) >= n) {
        s << "face " << f << " refers to vertex " << F(f, i) << ", which is out of range";
        fail(s);
      }
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 2) == F(f, 0)) {
      s << "face " << f << " uses a vertex twice";
      fail(s);
    }
    for (int c = 0; c < 6; ++c)
      if (!std::isfinite(uv(f, c)) || std::abs(uv(f, c)) > kMaxParameter) {
        s << "uv of face " << f << " corner " << c / 2 << " is " << uv(f, c)
          << ": parameters must be finite and at most " << kMaxParameter << " panels";
        fail(s);
      }
    for (int i = 0; i < 3; ++i) {
      const int g = across(f, i);
      if (g < 0) {
        if (g != -1) {
          s << "across(" << f << ", " << i << ") = " << g << ": -1 or a face index expected";
          fail(s);
        }
        continue;
      }
      const int j = twin(f, i);
      if (g >= m || g == f || j < 0 || j > 2) {
        s << "edge " << i << " of face " << f << " has face " << g << " and twin index " << j
          << " across it, which is out of range";
        fail(s);
      }
      if (across(g, j) != f || twin(g, j) != i || F(g, j) != F(f, (i + 1) % 3) ||
          F(g, (j + 1) % 3) != F(f, i)) {
        s << "the adjacency is inconsistent: edge " << i << " of face " << f << " and edge "
          << j << " of face " << g << " are given as one edge but are not";
        fail(s);
      }
      if (matching(f, i) < 0 || matching(f, i) > 3) {
        s << "matching(" << f << ", " << i << ") = " << matching(f, i)
          << ": an interior edge's matching must be 0..3";
        fail(s);
      }
    }
  }
  // The loops are bounded before they run: over the crossings of the edges (found in the
  // chart of the edge's canonical face), and over the lines through each face times the
  // crossings of its edges that each line looks through. The grid points along the lines
  // are counted as they are made.
  auto edge_crossings = [&](Eigen::Index f, int i) {
    const int g = across(f, i);
    if (g >= 0 && g < f) {
      i = twin(f, i);
      f = g;
    }
    double count = 0.0;
    for (int c = 0; c < 2; ++c)
      count += strictly_between(std::min(uv(f, 2 * i + c), uv(f, 2 * ((i + 1) % 3) + c)),
                                std::max(uv(f, 2 * i + c), uv(f, 2 * ((i + 1) % 3) + c)));
    return count;
  };
  double crossings = 0.0, line_lookups = 0.0;
  for (Eigen::Index f = 0; f < m; ++f) {
    double lines = 0.0, on_edges = 0.0;
    for (int c = 0; c < 2; ++c)
      lines += between(std::min({uv(f, c), uv(f, 2 + c), uv(f, 4 + c)}),
                       std::max({uv(f, c), uv(f, 2 + c), uv(f, 4 + c)}));
    for (int i = 0; i < 3; ++i) {
      const double count = edge_crossings(f, i);
      on_edges += count;
      if (across(f, i) < 0 || f < across(f, i)) crossings += count;
    }
    line_lookups += lines * on_edges;
  }
  if (crossings > kMaxNodes || line_lookups > kMaxLineLookups) too_many_nodes();
}

// The graph of the iso-lines and the boundary while it is built: nodes (each a barycentric
// point of one face), undirected edges and the boundary's directed edges.
class IsoLineGraph {
 public:
  IsoLineGraph(int vertex_count, const Faces& F, const Faces& across, const Faces& twin,
               const Faces& matching, const CornerParameters& uv)
      : F_(F), across_(across), twin_(twin), matching_(matching), uv_(uv),
        vertex_node_(static_cast<size_t>(vertex_count), -1) {}

  void add_edge_crossings();
  void add_triangle_lines();
  void add_boundary();

  std::vector<int> node_face;
  std::vector<Vector3> node_barycentric;
  std::vector<int> node_vertex;                  // the mesh vertex of a node, or -1
  std::vector<int> crossing_start;               // CSR over half-edges 3 f + i
  std::vector<Crossing> crossings;               // crossing k is node k
  std::vector<int> crossing_edge;                // its edge i in its (canonical) face
  std::vector<std::pair<int, int>> edges;        // (smaller, larger) node, with repeats
  std::vector<std::pair<int, int>> boundary;     // directed: the surface on its left

 private:
  int add_node(int f, const Vector3& barycentric, int vertex) {
    if (node_face.size() >= static_cast<size_t>(kMaxNodes)) too_many_nodes();
    node_face.push_back(f);
    node_barycentric.push_back(barycentric);
    node_vertex.push_back(vertex);
    return static_cast<int>(node_face.size()) - 1;
  }
  int vertex_node(int f, int corner) {
    int& node = vertex_node_[F_(f, corner)];
    if (node < 0) {
      Vector3 barycentric{0.0, 0.0, 0.0};
      barycentric[corner] = 1.0;
      node = add_node(f, barycentric, F_(f, corner));
    }
    return node;
  }
  // The crossings of edge i of face f, in f's chart, from corner i to corner i + 1.
  void crossings_in_chart(int f, int i, std::vector<Crossing>& out) const;
  // The nodes of edge i of face f from corner i to corner i + 1, both corners included.
  void edge_chain(int f, int i, const std::vector<Crossing>& on_edge, std::vector<int>& pts) {
    pts.clear();
    pts.push_back(vertex_node(f, i));
    for (const Crossing& x : on_edge) pts.push_back(x.node);
    pts.push_back(vertex_node(f, (i + 1) % 3));
  }
  void chain(const std::vector<int>& pts) {
    for (size_t k = 0; k + 1 < pts.size(); ++k)
      if (pts[k] != pts[k + 1]) edges.emplace_back(std::minmax(pts[k], pts[k + 1]));
  }
  double param(int f, int corner, int c) const { return uv_(f, 2 * corner + c); }

  const Faces& F_;
  const Faces& across_;
  const Faces& twin_;
  const Faces& matching_;
  const CornerParameters& uv_;
  std::vector<int> vertex_node_;
};

// Step 1: per canonical edge (boundary, or its face has the lower index), where the integer
// iso-lines cross it strictly between its ends.
void IsoLineGraph::add_edge_crossings() {
  const int m = static_cast<int>(F_.rows());
  crossing_start.assign(3 * static_cast<size_t>(m) + 1, 0);
  std::vector<std::pair<Label, double>> found;  // first lambda per label, in finding order
  std::vector<std::pair<double, Label>> sorted;
  auto label_s_less = [](const std::pair<Label, double>& x, long long s) { return x.first[0] < s; };
  for (int f = 0; f < m; ++f)
    for (int i = 0; i < 3; ++i) {
      crossing_start[3 * f + i] = static_cast<int>(crossings.size());
      const int g = across_(f, i);
      if (g >= 0 && g < f) continue;
      const int i1 = (i + 1) % 3;
      found.clear();
      size_t s_lines = 0;  // found[0, s_lines): the s-lines' crossings, by increasing s
      for (int c = 0; c < 2; ++c) {
        const double a = param(f, i, c), b = param(f, i1, c);
        const double ao = param(f, i, 1 - c), bo = param(f, i1, 1 - c);
        const long long end = static_cast<long long>(std::ceil(std::max(a, b)));
        for (long long k = static_cast<long long>(std::floor(std::min(a, b))) + 1; k < end;
             ++k) {
          const double lambda = (static_cast<double>(k) - a) / (b - a);
          const double o = ao + lambda * (bo - ao);
          Label label;
          label[c] = k;
          const double nearest = std::nearbyint(o);
          label[1 - c] = std::abs(o - nearest) < kGridTolerance
                             ? static_cast<long long>(nearest) : kNone;
          // A grid point is found by both coordinates' lines: it is one node, placed where
          // the s-line (found first) puts it.
          bool known = false;
          if (c == 1 && label[0] != kNone) {
            const auto it = std::lower_bound(found.begin(), found.begin() + s_lines, label[0],
                                             label_s_less);
            known = it != found.begin() + s_lines && it->first == label;
          }
          if (!known) found.emplace_back(label, lambda);
        }
        if (c == 0) s_lines = found.size();
      }
      sorted.clear();
      for (const auto& [label, lambda] : found) sorted.emplace_back(lambda, label);
      std::sort(sorted.begin(), sorted.end());
      for (const auto& [lambda, label] : sorted) {
        Vector3 barycentric{0.0, 0.0, 0.0};
        barycentric[i] = 1.0 - lambda;
        barycentric[i1] = lambda;
        crossings.push_back({lambda, label, add_node(f, barycentric, -1)});
        crossing_edge.push_back(i);
      }
    }
  crossing_start[3 * static_cast<size_t>(m)] = static_cast<int>(crossings.size());
}

void IsoLineGraph::crossings_in_chart(int f, int i, std::vector<Crossing>& out) const {
  out.clear();
  const int g = across_(f, i);
  if (g < 0 || f < g) {
    out.assign(crossings.begin() + crossing_start[3 * f + i],
               crossings.begin() + crossing_start[3 * f + i + 1]);
    return;
  }
  const int j = twin_(f, i);
  const int first = crossing_start[3 * g + j], last = crossing_start[3 * g + j + 1];
  if (first == last) return;
  // The transition from g's chart to f's maps corner j of g (corner i + 1 of f) onto itself.
  const int p = matching_(g, j);
  const auto rotated = rotate(p, param(g, j, 0), param(g, j, 1));
  const std::array<long long, 2> T{
      static_cast<long long>(std::nearbyint(param(f, (i + 1) % 3, 0) - rotated[0])),
      static_cast<long long>(std::nearbyint(param(f, (i + 1) % 3, 1) - rotated[1]))};
  for (int k = last - 1; k >= first; --k)
    out.push_back({1.0 - crossings[k].lambda, map_label(crossings[k].label, p, T),
                   crossings[k].node});
}

// Step 2: per triangle, the segments of the integer iso-lines through it.
void IsoLineGraph::add_triangle_lines() {
  const int m = static_cast<int>(F_.rows());
  std::array<std::vector<Crossing>, 3> on_edge;
  std::map<std::pair<long long, long long>, int> grid_node;  // (s, t) -> node, this face
  std::vector<int> pts;
  struct End {
    int node;
    double other;  // the other coordinate there
  };
  std::vector<End> ends;
  for (int f = 0; f < m; ++f) {
    std::array<std::array<double, 2>, 3> X;
    for (int q = 0; q < 3; ++q) X[q] = {param(f, q, 0), param(f, q, 1)};
    bool have_edges = false;
    grid_node.clear();
    for (int c = 0; c < 2; ++c) {
      const double w[3] = {X[0][c], X[1][c], X[2][c]};
      const long long last = static_cast<long long>(std::floor(std::max({w[0], w[1], w[2]})));
      for (long long k = static_cast<long long>(std::ceil(std::min({w[0], w[1], w[2]})));
           k <= last; ++k) {
        const double line = static_cast<double>(k);
        int at[3], count = 0;
        for (int q = 0; q < 3; ++q)
          if (w[q] == line) at[count++] = q;
        if (count == 3) continue;  // a triangle collapsed onto the line has no segment
        if (!have_edges) {
          for (int i = 0; i < 3; ++i) crossings_in_chart(f, i, on_edge[i]);
          have_edges = true;
        }
        if (count == 2) {  // the line runs along an edge, through its crossings
          const int i = (at[0] + 1) % 3 == at[1] ? at[0] : at[1];
          edge_chain(f, i, on_edge[i], pts);
          chain(pts);
          continue;
        }
        ends.clear();
        for (int e = 0; e < count; ++e) ends.push_back({vertex_node(f, at[e]), X[at[e]][1 - c]});
        for (int i = 0; i < 3; ++i) {
          const int i1 = (i + 1) % 3;
          if (!(std::min(w[i], w[i1]) < line && line < std::max(w[i], w[i1]))) continue;
          for (const Crossing& x : on_edge[i])
            if (x.label[c] == k) {
              const double other =
                  x.label[1 - c] != kNone
                      ? static_cast<double>(x.label[1 - c])
                      : X[i][1 - c] + x.lambda * (X[i1][1 - c] - X[i][1 - c]);
              ends.push_back({x.node, other});
              break;
            }
        }
        // Fewer ends: the line's crossing was not found on the other side's reading of an
        // edge (a fold of the map); no segment is made rather than a wrong one.
        if (ends.size() != 2) continue;
        const double o0 = ends[0].other, o1 = ends[1].other;
        const long long step = o1 >= o0 ? 1 : -1;
        long long kk = step > 0 ? static_cast<long long>(std::floor(o0)) + 1
                                : static_cast<long long>(std::ceil(o0)) - 1;
        pts.assign(1, ends[0].node);
        for (; step > 0 ? static_cast<double>(kk) < o1 : static_cast<double>(kk) > o1;
             kk += step) {
          const long long s = c == 0 ? k : kk, t = c == 0 ? kk : k;
          const auto [it, inserted] = grid_node.try_emplace({s, t}, -1);
          if (inserted)
            it->second = add_node(f, parameter_barycentric(X, static_cast<double>(s),
                                                           static_cast<double>(t)), -1);
          pts.push_back(it->second);
        }
        pts.push_back(ends[1].node);
        chain(pts);
      }
    }
  }
}

// Step 3: the boundary edges, split at their crossings.
void IsoLineGraph::add_boundary() {
  const int m = static_cast<int>(F_.rows());
  std::vector<Crossing> on_edge;
  std::vector<int> pts;
  for (int f = 0; f < m; ++f)
    for (int i = 0; i < 3; ++i) {
      if (across_(f, i) >= 0) continue;
      crossings_in_chart(f, i, on_edge);
      edge_chain(f, i, on_edge, pts);
      chain(pts);
      for (size_t k = 0; k + 1 < pts.size(); ++k) boundary.emplace_back(pts[k], pts[k + 1]);
    }
}

// numpy's sort order: NaN after every number.
bool angle_less(double a, double b) {
  if (std::isnan(a)) return false;
  return std::isnan(b) || a < b;
}

}  // namespace

ExtractedQuads extract_quads(const Vertices& V, const Faces& F, const Faces& across,
                             const Faces& twin, const Faces& matching,
                             const CornerParameters& uv, double boundary_corner_deg) {
  check_inputs(V, F, across, twin, matching, uv, boundary_corner_deg);
  ExtractedQuads out;
  const int m = static_cast<int>(F.rows());
  if (m == 0) {
    out.mesh.V.resize(0, 3);
    out.barycentric.resize(0, 3);
    return out;
  }
  IsoLineGraph graph(static_cast<int>(V.rows()), F, across, twin, matching, uv);
  graph.add_edge_crossings();
  graph.add_triangle_lines();
  graph.add_boundary();
  const int k = static_cast<int>(graph.node_face.size());

  // Node positions and normals (vertex: the sum of its faces' cross products, i.e. area-
  // weighted; edge node: the sum of its faces' unit normals; grid node: its face's).
  std::vector<Vector3> P(k), normal(k);
  for (int x = 0; x < k; ++x) {
    const Vector3& b = graph.node_barycentric[x];
    const int f = graph.node_face[x];
    for (int c = 0; c < 3; ++c)
      P[x][c] = b[0] * V(F(f, 0), c) + b[1] * V(F(f, 1), c) + b[2] * V(F(f, 2), c);
  }
  std::vector<Vector3> face_normal(m), unit_normal(m);
  for (int f = 0; f < m; ++f) {
    Vector3 e1, e2;
    for (int c = 0; c < 3; ++c) {
      e1[c] = V(F(f, 1), c) - V(F(f, 0), c);
      e2[c] = V(F(f, 2), c) - V(F(f, 0), c);
    }
    face_normal[f] = cross3(e1, e2);
    unit_normal[f] = normalized3(face_normal[f]);
  }
  std::vector<Vector3> vertex_normal(static_cast<size_t>(V.rows()), Vector3{0.0, 0.0, 0.0});
  for (int c = 0; c < 3; ++c)  // summed corner by corner, as the numpy version did
    for (int f = 0; f < m; ++f)
      for (int d = 0; d < 3; ++d) vertex_normal[F(f, c)][d] += face_normal[f][d];
  for (int x = 0; x < k; ++x) {
    Vector3 n = unit_normal[graph.node_face[x]];
    if (graph.node_vertex[x] >= 0) {
      n = vertex_normal[graph.node_vertex[x]];
    } else if (x < static_cast<int>(graph.crossings.size())) {
      const int g = across(graph.node_face[x], graph.crossing_edge[x]);
      // + 0.0 on the boundary too, as the numpy version did: it turns -0 into +0, which
      // decides atan2(+-0, negative) = +-pi for edges along an axis of a flat mesh.
      for (int d = 0; d < 3; ++d) n[d] += g >= 0 ? unit_normal[g][d] : 0.0;
    }
    normal[x] = normalized3(n);
  }

  // Step 4: rotation systems. Half-edge h < E runs from pair h's smaller node to its larger,
  // h + E back; around each node sorted counter-clockwise by angle in its tangent plane.
  auto& edges = graph.edges;
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  const int E = static_cast<int>(edges.size());
  auto tail = [&](int h) { return h < E ? edges[h].first : edges[h - E].second; };
  auto head = [&](int h) { return h < E ? edges[h].second : edges[h - E].first; };
  std::vector<Vector3> t1(k), t2(k);
  for (int x = 0; x < k; ++x) {
    const Vector3& n = normal[x];
    const Vector3 reference = std::abs(n[0]) < 0.9 ? Vector3{1.0, 0.0, 0.0}
                                                   : Vector3{0.0, 1.0, 0.0};
    const double along = dot3(reference, n);
    t1[x] = normalized3({reference[0] - n[0] * along, reference[1] - n[1] * along,
                         reference[2] - n[2] * along});
    t2[x] = cross3(n, t1[x]);
  }
  std::vector<double> angle(2 * static_cast<size_t>(E));
  std::vector<int> ring_start(k + 1, 0);
  for (int h = 0; h < 2 * E; ++h) {
    const int a = tail(h), b = head(h);
    const Vector3 d{P[b][0] - P[a][0], P[b][1] - P[a][1], P[b][2] - P[a][2]};
    angle[h] = std::atan2(dot3(d, t2[a]), dot3(d, t1[a]));
    ++ring_start[a + 1];
  }
  for (int x = 0; x < k; ++x) ring_start[x + 1] += ring_start[x];
  std::vector<int> ring_half(2 * static_cast<size_t>(E));  // ring position -> half-edge
  {
    std::vector<int> fill(ring_start.begin(), ring_start.end() - 1);
    for (int h = 0; h < 2 * E; ++h) ring_half[fill[tail(h)]++] = h;
  }
  for (int x = 0; x < k; ++x)
    std::sort(ring_half.begin() + ring_start[x], ring_half.begin() + ring_start[x + 1],
              [&](int a, int b) {
                if (angle_less(angle[a], angle[b])) return true;
                if (angle_less(angle[b], angle[a])) return false;
                return a < b;
              });
  std::vector<int> position(2 * static_cast<size_t>(E));  // half-edge -> ring position
  for (int r = 0; r < 2 * E; ++r) position[ring_half[r]] = r;
  auto reverse = [&](int h) { return h < E ? h + E : h - E; };
  auto half_edge = [&](int a, int b) {
    const auto it =
        std::lower_bound(edges.begin(), edges.end(), std::pair<int, int>(std::minmax(a, b)));
    const int e = static_cast<int>(it - edges.begin());
    return a < b ? e : e + E;
  };
  std::vector<char> boundary_half(2 * static_cast<size_t>(E), 0), boundary_node(k, 0);
  for (const auto& [a, b] : graph.boundary) {
    boundary_half[half_edge(a, b)] = 1;
    boundary_node[a] = boundary_node[b] = 1;
  }

  // Faces: the successor of a -> b is the edge at b just clockwise of b -> a. A face with a
  // boundary edge run backwards is the outside.
  std::vector<std::vector<int>> loops;
  {
    std::vector<char> visited(2 * static_cast<size_t>(E), 0);
    std::vector<int> loop;
    for (int r0 = 0; r0 < 2 * E; ++r0) {
      if (visited[r0]) continue;
      loop.clear();
      bool outside = false;
      for (int r = r0; !visited[r];) {  // the successor map is a permutation: loops close
        visited[r] = 1;
        const int h = ring_half[r], b = head(h);
        loop.push_back(tail(h));
        outside |= boundary_half[reverse(h)] != 0;
        const int back = position[reverse(h)] - ring_start[b];
        const int degree = ring_start[b + 1] - ring_start[b];
        r = ring_start[b] + (back + degree - 1) % degree;
      }
      if (!outside) loops.push_back(loop);
    }
  }

  // Interior nodes with two edges leave the faces; boundary ones stay where the boundary
  // turns by more than boundary_corner_deg.
  std::vector<char> keep(k);
  const double straight = -std::cos(boundary_corner_deg * (M_PI / 180.0));
  for (int x = 0; x < k; ++x) {
    const int degree = ring_start[x + 1] - ring_start[x];
    keep[x] = degree != 2;
    if (degree == 2 && boundary_node[x]) {
      const Vector3 &a = P[head(ring_half[ring_start[x]])],
                    &b = P[head(ring_half[ring_start[x] + 1])];
      const Vector3 d0{a[0] - P[x][0], a[1] - P[x][1], a[2] - P[x][2]};
      const Vector3 d1{b[0] - P[x][0], b[1] - P[x][1], b[2] - P[x][2]};
      keep[x] = dot3(d0, d1) / (norm3(d0) * norm3(d1)) > straight;
    }
  }
  std::vector<int> seen_in(k, -1);
  std::vector<int> corners;
  std::vector<int> kept_index;
  std::vector<int>& start = out.mesh.start;
  for (size_t l = 0; l < loops.size(); ++l) {
    corners.clear();
    bool repeated = false;
    for (int x : loops[l])
      if (keep[x]) {
        repeated |= seen_in[x] == static_cast<int>(l);
        seen_in[x] = static_cast<int>(l);
        corners.push_back(x);
      }
    if (corners.size() < 3 || repeated) {
      ++out.dropped_faces;
      continue;
    }
    kept_index.insert(kept_index.end(), corners.begin(), corners.end());
    start.push_back(static_cast<int>(kept_index.size()));
  }
  // Output vertices: the nodes some kept face uses, in node order.
  std::vector<char> in_face(k, 0);
  for (int x : kept_index) in_face[x] = 1;
  std::vector<int> new_index(k, -1);
  int used = 0;
  for (int x = 0; x < k; ++x)
    if (in_face[x]) new_index[x] = used++;
  out.mesh.index.reserve(kept_index.size());
  for (int x : kept_index) out.mesh.index.push_back(new_index[x]);
  out.mesh.V.resize(used, 3);
  out.face.resize(used);
  out.barycentric.resize(used, 3);
  out.on_boundary.resize(used);
  for (int x = 0; x < k; ++x) {
    const int y = new_index[x];
    if (y < 0) continue;
    for (int c = 0; c < 3; ++c) {
      out.mesh.V(y, c) = P[x][c];
      out.barycentric(y, c) = graph.node_barycentric[x][c];
    }
    out.face(y) = graph.node_face[x];
    out.on_boundary[y] = boundary_node[x];
  }
  return out;
}

}  // namespace sspq
