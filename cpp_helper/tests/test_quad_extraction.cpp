// Quad extraction on a flat square whose map is position / h: the iso-lines are the exact
// grid, whatever the triangulation and whatever chart each face has; bad inputs throw.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "edge_topology.h"
#include "mesh_error.h"
#include "quad_extraction.h"
#include "test_meshes.h"

using namespace sspq;

namespace {

constexpr double kSide = 10.0;

struct MapInput {
  test::Mesh mesh;
  Faces across, twin, matching;
  CornerParameters uv;
};

// R^p (s, t) with R (s, t) = (t, -s).
std::pair<double, double> rotated(int p, double s, double t) {
  for (int k = 0; k < p; ++k) std::tie(s, t) = std::make_pair(t, -s);
  return {s, t};
}

// The square [0, kSide]^2 as `cells` x `cells` squares split into triangles, and the map
// (x, y) / h, in face f's chart turned by R^turn(f) and shifted by the integer shift(f): the
// same seamless map with other transitions across the edges.
MapInput flat_square_map(int cells, double h, int (*turn)(int), int (*shift)(int)) {
  MapInput in;
  in.mesh = test::grid_surface(cells, cells, [](double s, double t) {
    return Eigen::Vector3d(kSide * s, kSide * t, 0.0);
  });
  const Faces& F = in.mesh.F;
  const int m = static_cast<int>(F.rows());
  in.across = edge_topology(F, static_cast<int>(in.mesh.V.rows())).face_across;
  in.twin = Faces::Constant(m, 3, -1);
  in.matching = Faces::Constant(m, 3, -1);
  in.uv.resize(m, 6);
  for (int f = 0; f < m; ++f) {
    for (int c = 0; c < 3; ++c) {
      const auto [s, t] = rotated(turn(f), in.mesh.V(F(f, c), 0) / h, in.mesh.V(F(f, c), 1) / h);
      in.uv(f, 2 * c) = s + shift(f);
      in.uv(f, 2 * c + 1) = t - shift(f);
    }
    for (int i = 0; i < 3; ++i) {
      const int g = in.across(f, i);
      if (g < 0) continue;
      for (int j = 0; j < 3; ++j)
        if (in.across(g, j) == f) in.twin(f, i) = j;
      in.matching(f, i) = ((turn(g) - turn(f)) % 4 + 4) % 4;
    }
  }
  return in;
}

int no_turn(int) { return 0; }
int no_shift(int) { return 0; }
int turn_by_face(int f) { return (f * 7) % 4; }
int shift_by_face(int f) { return (f * 5) % 3 - 1; }

ExtractedQuads extract(const MapInput& in) {
  return extract_quads(in.mesh.V, in.mesh.F, in.across, in.twin, in.matching, in.uv, 15.0);
}

// The output is the n x n grid of quads of edge h: exact corners, counter-clockwise about
// +z like the input, every vertex the barycentric point it says it is.
void expect_grid(const ExtractedQuads& out, const Vertices& V, const Faces& F, double h) {
  const int n = static_cast<int>(std::lround(kSide / h));
  ASSERT_EQ(out.mesh.face_count(), n * n);
  ASSERT_EQ(out.mesh.V.rows(), (n + 1) * (n + 1));
  EXPECT_EQ(out.dropped_faces, 0);
  std::set<std::pair<long, long>> points;
  for (Eigen::Index v = 0; v < out.mesh.V.rows(); ++v) {
    const double i = out.mesh.V(v, 0) / h, j = out.mesh.V(v, 1) / h;
    EXPECT_NEAR(i, std::round(i), 1e-12);
    EXPECT_NEAR(j, std::round(j), 1e-12);
    EXPECT_EQ(out.mesh.V(v, 2), 0.0);
    points.emplace(std::lround(i), std::lround(j));
    const bool boundary = std::lround(i) % n == 0 || std::lround(j) % n == 0;
    EXPECT_EQ(out.on_boundary[v] != 0, boundary) << "vertex " << v;
    Eigen::RowVector3d p = Eigen::RowVector3d::Zero();
    for (int c = 0; c < 3; ++c) p += out.barycentric(v, c) * V.row(F(out.face(v), c));
    EXPECT_LT((p - out.mesh.V.row(v)).norm(), 1e-12);
  }
  EXPECT_EQ(static_cast<int>(points.size()), (n + 1) * (n + 1));
  std::set<std::pair<long, long>> cells;
  for (int f = 0; f < out.mesh.face_count(); ++f) {
    ASSERT_EQ(out.mesh.corner_count(f), 4);
    double twice_area = 0.0, lowest_x = kSide, lowest_y = kSide;
    for (int c = 0; c < 4; ++c) {
      const auto a = out.mesh.V.row(out.mesh.index[out.mesh.start[f] + c]);
      const auto b = out.mesh.V.row(out.mesh.index[out.mesh.start[f] + (c + 1) % 4]);
      EXPECT_NEAR((b - a).norm(), h, 1e-12);
      twice_area += a(0) * b(1) - a(1) * b(0);
      lowest_x = std::min(lowest_x, a(0));
      lowest_y = std::min(lowest_y, a(1));
    }
    EXPECT_NEAR(twice_area, 2.0 * h * h, 1e-9);  // positive: counter-clockwise
    cells.emplace(std::lround(lowest_x / h), std::lround(lowest_y / h));
  }
  EXPECT_EQ(static_cast<int>(cells.size()), n * n);
}

}  // namespace

TEST(QuadExtraction, LinesAlongMeshEdgesGiveTheExactGrid) {
  const MapInput in = flat_square_map(8, 2.5, no_turn, no_shift);  // lines on every 2nd edge
  expect_grid(extract(in), in.mesh.V, in.mesh.F, 2.5);
}

TEST(QuadExtraction, LinesAcrossTrianglesGiveTheExactGrid) {
  const MapInput in = flat_square_map(7, 2.5, no_turn, no_shift);  // lines cross the edges
  expect_grid(extract(in), in.mesh.V, in.mesh.F, 2.5);
}

TEST(QuadExtraction, ChartsTurnedAndShiftedPerFaceGiveTheSameGrid) {
  const MapInput in = flat_square_map(7, 2.5, turn_by_face, shift_by_face);
  expect_grid(extract(in), in.mesh.V, in.mesh.F, 2.5);
}

TEST(QuadExtraction, StraightBoundaryVerticesLeaveTheFacesAndCornersStay) {
  // Panels of 4 over a square of 10: the last column and row are trimmed to 2 wide. The
  // boundary's mesh vertices between the grid's crossings are on straight lines (dropped);
  // the square's corners turn by 90 degrees (kept).
  const MapInput in = flat_square_map(7, 4.0, no_turn, no_shift);
  const ExtractedQuads out = extract(in);
  ASSERT_EQ(out.mesh.face_count(), 9);
  EXPECT_EQ(out.mesh.V.rows(), 16);
  for (int f = 0; f < out.mesh.face_count(); ++f) EXPECT_EQ(out.mesh.corner_count(f), 4);
  int at_far_corner = 0;
  for (Eigen::Index v = 0; v < out.mesh.V.rows(); ++v)
    at_far_corner += out.mesh.V(v, 0) == kSide && out.mesh.V(v, 1) == kSide;
  EXPECT_EQ(at_far_corner, 1);
}

TEST(QuadExtraction, BadInputsThrow) {
  const MapInput good = flat_square_map(4, 2.5, no_turn, no_shift);
  auto run = [](const MapInput& in, double corner_deg = 15.0) {
    return extract_quads(in.mesh.V, in.mesh.F, in.across, in.twin, in.matching, in.uv,
                         corner_deg);
  };
  EXPECT_NO_THROW(run(good));
  MapInput bad = good;
  bad.uv(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(run(bad), InvalidMeshError);
  bad = good;
  bad.uv(0, 0) = 1e12;
  EXPECT_THROW(run(bad), InvalidMeshError);
  bad = good;
  for (int i = 0; i < 3; ++i)
    if (bad.across(0, i) >= 0) bad.twin(0, i) = (bad.twin(0, i) + 1) % 3;
  EXPECT_THROW(run(bad), InvalidMeshError);
  bad = good;
  bad.across(1, 0) = static_cast<int>(bad.mesh.F.rows());
  EXPECT_THROW(run(bad), InvalidMeshError);
  bad = good;
  for (int i = 0; i < 3; ++i)
    if (bad.across(0, i) >= 0) bad.matching(0, i) = 4;
  EXPECT_THROW(run(bad), InvalidMeshError);
  bad = good;
  bad.mesh.F(2, 1) = -3;
  EXPECT_THROW(run(bad), InvalidMeshError);
  bad = good;
  bad.uv.conservativeResize(bad.uv.rows() - 1, 6);
  EXPECT_THROW(run(bad), InvalidMeshError);
  EXPECT_THROW(run(good, 200.0), std::invalid_argument);
  EXPECT_THROW(run(good, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}
