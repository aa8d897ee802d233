// OpenMesh's modified butterfly subdivision (Zorin et al. 1996, interpolating) as a
// benchmark peer of the interpolating Loop reference surface (bench/reference_surface.py).
// Usage: openmesh_butterfly IN.txt LEVELS OUT.txt, IN/OUT: "n m", n rows "x y z", m rows "a b c".
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/ModifiedButterFlyT.hh>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s IN.txt LEVELS OUT.txt\n", argv[0]);
    return 2;
  }
  std::ifstream in(argv[1]);
  std::size_t n = 0, m = 0;
  in >> n >> m;
  Mesh mesh;
  std::vector<Mesh::VertexHandle> vertex(n);
  for (auto& v : vertex) {
    double x, y, z;
    in >> x >> y >> z;
    v = mesh.add_vertex(Mesh::Point(x, y, z));
  }
  for (std::size_t f = 0; f < m; ++f) {
    int a, b, c;
    in >> a >> b >> c;
    mesh.add_face(vertex[a], vertex[b], vertex[c]);
  }
  OpenMesh::Subdivider::Uniform::ModifiedButterflyT<Mesh> butterfly;
  butterfly.attach(mesh);
  butterfly(static_cast<std::size_t>(std::atoi(argv[2])));
  butterfly.detach();
  std::ofstream out(argv[3]);
  out.precision(17);
  out << mesh.n_vertices() << ' ' << mesh.n_faces() << '\n';
  for (const auto& v : mesh.vertices()) {
    const auto p = mesh.point(v);
    out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  }
  for (const auto& f : mesh.faces()) {
    for (const auto& v : f.vertices()) out << v.idx() << ' ';
    out << '\n';
  }
  return 0;
}
