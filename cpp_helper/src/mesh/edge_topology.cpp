#include "edge_topology.h"

#include <algorithm>
#include <sstream>
#include <vector>

#include "mesh_error.h"

namespace sspq {
namespace {

struct HalfEdge {
  int from, to, face, corner;
};

std::string edge_name(int a, int b) {
  std::ostringstream s;
  s << "edge (" << a << ", " << b << ")";
  return s.str();
}

int third_vertex(const Faces& F, int f, int corner) { return F(f, (corner + 2) % 3); }

}  // namespace

EdgeTopology edge_topology(const Faces& F, int vertex_count, const FaceIds& ids) {
  const int m = static_cast<int>(F.rows());
  // Bucket the 3m half-edges by min(from, to): counting sort into CSR arrays.
  std::vector<int> start(static_cast<size_t>(vertex_count) + 1, 0);
  for (int f = 0; f < m; ++f)
    for (int c = 0; c < 3; ++c) ++start[std::min(F(f, c), F(f, (c + 1) % 3)) + 1];
  for (int v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<HalfEdge> bucket(static_cast<size_t>(3) * m);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < m; ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      bucket[fill[std::min(a, b)]++] = {a, b, f, c};
    }

  EdgeTopology topo;
  topo.face_across = Faces::Constant(m, 3, -1);
  std::vector<int> same;  // half-edges of one undirected edge
  for (int v = 0; v < vertex_count; ++v) {
    // Buckets are small (the valence), so pairing by the other endpoint is quadratic in it.
    for (int i = start[v]; i < start[v + 1]; ++i) {
      const HalfEdge& h = bucket[i];
      const int other = std::max(h.from, h.to);
      if (other < 0) continue;  // already paired
      same.clear();
      for (int j = i; j < start[v + 1]; ++j)
        if (std::max(bucket[j].from, bucket[j].to) == other) same.push_back(j);
      if (same.size() == 1) {
        ++topo.boundary_edge_count;
      } else {
        // Duplicates first: they also look like a non-manifold or misoriented edge.
        for (size_t p = 0; p < same.size(); ++p)
          for (size_t q = p + 1; q < same.size(); ++q) {
            const HalfEdge &a = bucket[same[p]], &b = bucket[same[q]];
            if (third_vertex(F, a.face, a.corner) == third_vertex(F, b.face, b.corner)) {
              std::ostringstream s;
              s << "faces " << face_id(ids, a.face) << " and " << face_id(ids, b.face)
                << " are duplicates (both use vertices " << a.from << ", " << a.to << ", "
                << third_vertex(F, a.face, a.corner) << ")";
              throw InvalidMeshError(s.str());
            }
          }
        if (same.size() > 2) {
          std::ostringstream s;
          s << "non-manifold " << edge_name(h.from, h.to) << ": shared by " << same.size()
            << " faces (";
          std::vector<int> faces;
          for (int j : same) faces.push_back(face_id(ids, bucket[j].face));
          std::sort(faces.begin(), faces.end());
          faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
          for (size_t p = 0; p < faces.size(); ++p) s << (p ? ", " : "") << faces[p];
          s << "); every edge may belong to at most two faces";
          throw InvalidMeshError(s.str());
        }
        const HalfEdge &a = bucket[same[0]], &b = bucket[same[1]];
        if (a.from == b.from) {
          std::ostringstream s;
          s << "inconsistent orientation: faces " << face_id(ids, a.face) << " and "
            << face_id(ids, b.face)
            << " both traverse " << edge_name(a.from, a.to)
            << " in the same direction: one of them is flipped; orient all faces consistently";
          throw InvalidMeshError(s.str());
        }
        topo.face_across(a.face, a.corner) = b.face;
        topo.face_across(b.face, b.corner) = a.face;
        ++topo.interior_edge_count;
      }
      for (int j : same) bucket[j].from = bucket[j].to = -1;
    }
  }
  return topo;
}

}  // namespace sspq
