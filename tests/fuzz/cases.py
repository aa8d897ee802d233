"""The hostile-input corpus: every case SSPQ must survive (issue 14).

A case is a name, a group (for the summary table), an operation and its input: a file (the
bytes and the extension) for the readers and the command line, or the arguments of a public
function. `all_cases()` builds the same list every time (seeded), so a worker process can
rebuild it and run case i; nothing here imports sspq_workbench.

Groups:
- file/<format>/valid, /truncated, /flipped, /counts, /tokens, /special: mesh files (OFF,
  OBJ, PLY ASCII, PLY binary little and big endian, STL ASCII and binary), whole or
  truncated, with bytes flipped, header counts near 2^31, 2^32, 2^64 or negative, NaN and
  non-numeric tokens, and hand-made oddities (no end_header, lists longer than the file).
- file/random: random bytes under each extension.
- array/<function>: bad vertex and face arrays for each public function.
- param/<function>: bad parameters (NaN, infinities, 0, negative, wrong types, 1e-300,
  1e300) for each public function on a good mesh.
- scale/<function>: a healthy dome scaled by 1e-84, 1e156, (1e6, 1, 1), with one vertex
  moved by 1e6.
- shape/<function>: badly shaped meshes that are valid: a 40 x 40 grid of 100:1 slivers, a
  fan of 10,000 triangles around one vertex.
"""

import struct
from dataclasses import dataclass, field

import numpy as np

FORMATS = ("off", "obj", "ply_ascii", "ply_le", "ply_be", "stl_ascii", "stl_bin")


@dataclass(frozen=True)
class Case:
    name: str
    group: str
    op: str                       # "read_mesh", "cli:curvature", "api:remesh", ...
    data: bytes = b""             # file cases: the file's bytes
    ext: str = ""                 # file cases: the extension
    args: dict = field(default_factory=dict)  # api cases: mutations, see worker.build_args
    heavy: bool = False           # runs the whole pipeline on a valid input (seconds)


def small_dome(n=5, radius=10000.0, rise=2500.0):
    """A cap over an n x n grid of the disc: V (k, 3) mm, F (m, 3), counter-clockwise seen
    from above."""
    s = np.linspace(-1.0, 1.0, n)
    x, y = np.meshgrid(s, s)
    x, y = x.ravel() * radius * 0.7, y.ravel() * radius * 0.7
    z = rise * (1.0 - (x ** 2 + y ** 2) / radius ** 2)
    V = np.column_stack([x, y, z])
    F = []
    for i in range(n - 1):
        for j in range(n - 1):
            a, b, c, d = i * n + j, i * n + j + 1, (i + 1) * n + j, (i + 1) * n + j + 1
            F += [(a, b, d), (a, d, c)]
    return V, np.array(F, dtype=np.int64)


def _number(x):
    return repr(float(x))


def encode(fmt, V, F, counts=None, tokens=None):
    """The bytes of (V, F) in format fmt. counts: optional (vertex count, face count) text
    written to the header instead of the real ones. tokens: optional {(vertex, axis): text}
    replacing coordinates, and {("face", face, corner): text} replacing indices."""
    tokens = tokens or {}
    nv, nf = (str(len(V)), str(len(F))) if counts is None else counts

    def coordinate(v, c):
        return tokens.get((v, c), _number(V[v, c]))

    def index(f, c, base=0):
        return tokens.get(("face", f, c), str(int(F[f, c]) + base))

    if fmt == "off":
        lines = ["OFF", f"{nv} {nf} 0"]
        lines += [" ".join(coordinate(v, c) for c in range(3)) for v in range(len(V))]
        lines += ["3 " + " ".join(index(f, c) for c in range(3)) for f in range(len(F))]
        return ("\n".join(lines) + "\n").encode()
    if fmt == "obj":
        lines = [f"# {nv} vertices {nf} faces"]
        lines += ["v " + " ".join(coordinate(v, c) for c in range(3)) for v in range(len(V))]
        lines += ["f " + " ".join(index(f, c, 1) for c in range(3)) for f in range(len(F))]
        return ("\n".join(lines) + "\n").encode()
    if fmt.startswith("ply"):
        encoding = {"ply_ascii": "ascii", "ply_le": "binary_little_endian",
                    "ply_be": "binary_big_endian"}[fmt]
        header = (f"ply\nformat {encoding} 1.0\ncomment SSPQ fuzz\nelement vertex {nv}\n"
                  "property double x\nproperty double y\nproperty double z\n"
                  f"element face {nf}\nproperty list uchar int vertex_indices\nend_header\n")
        if fmt == "ply_ascii":
            body = [" ".join(coordinate(v, c) for c in range(3)) for v in range(len(V))]
            body += ["3 " + " ".join(index(f, c) for c in range(3)) for f in range(len(F))]
            return (header + "\n".join(body) + "\n").encode()
        order = "<" if fmt == "ply_le" else ">"
        body = b"".join(struct.pack(order + "3d", *V[v]) for v in range(len(V)))
        body += b"".join(struct.pack(order + "B3i", 3, *(int(i) for i in F[f]))
                         for f in range(len(F)))
        return header.encode() + body
    if fmt == "stl_ascii":
        lines = ["solid fuzz"]
        for f in range(len(F)):
            lines += ["facet normal 0 0 1", "outer loop"]
            lines += ["vertex " + " ".join(coordinate(int(F[f, c]), a) for a in range(3))
                      for c in range(3)]
            lines += ["endloop", "endfacet"]
        lines.append("endsolid fuzz")
        return ("\n".join(lines) + "\n").encode()
    if fmt == "stl_bin":
        count = len(F) if counts is None else int(counts[1]) % 2 ** 32
        out = b"fuzz".ljust(80, b" ") + struct.pack("<I", count)
        for f in range(len(F)):
            out += struct.pack("<3f", 0, 0, 1)
            out += b"".join(struct.pack("<3f", *V[int(i)]) for i in F[f]) + b"\0\0"
        return out
    raise ValueError(fmt)


def extension(fmt):
    return fmt.split("_")[0]


# Header counts that must be refused before anything is allocated (or, where they are the
# real counts, read): near the int32 and int64 limits, 3 * n overflowing, negative, not a
# number.
COUNTS = ("0", "1", "3", "2000000000", "4000000000", str(2 ** 31 - 1), str(2 ** 31),
          str(2 ** 32), str(2 ** 32 + 3), str(2 ** 64 // 3), str(2 ** 63 - 1), str(2 ** 64 - 1),
          str(2 ** 64), "-1", "-3", "1e3", "x", "")
COORDINATE_TOKENS = ("nan", "NaN", "-nan", "inf", "-inf", "Infinity", "1e999", "-1e999",
                     "1e-400", "a", "0x1p3", "1,5", "--1", "+1", "1e", ".", "1.5.2", "\x00")
INDEX_TOKENS = ("-1", "-2", "0", "9", "2147483647", "2147483648", "4294967296",
                "9223372036854775808", "1.5", "x", "", "1e2")
RANDOM_LENGTHS = (0, 1, 3, 16, 80, 84, 134, 1000, 65536)
HOSTILE_NUMBERS = (float("nan"), float("inf"), -float("inf"), 0.0, -1.0, 1e-300, 1e300)
HOSTILE_OBJECTS = ("1", None, [1.0], True, object, 10 ** 40)


def file_cases():
    V, F = small_dome(4)
    cases = []
    ops = ("read_mesh", "read_polygon_mesh", "cli:curvature", "cli:check")

    def add(group, name, data, ext, k):
        cases.append(Case(name, group, ops[k % len(ops)], data, ext))

    rng = np.random.default_rng(14)
    for fmt in FORMATS:
        ext = extension(fmt)
        good = encode(fmt, V, F)
        for k, op in enumerate(ops + ("cli:field", "cli:remesh")):
            cases.append(Case(f"{fmt} valid via {op}", f"file/{fmt}/valid", op, good, ext,
                              heavy=op in ("cli:field", "cli:remesh")))
        for k, cut in enumerate(sorted({1, 16, 40, 84, 100, 200, len(good) // 2, len(good) - 40,
                                        len(good) - 10, len(good) - 1} | set(
                                            int(x) for x in rng.integers(1, len(good), 10)))):
            if 0 < cut < len(good):
                add(f"file/{fmt}/truncated", f"{fmt} truncated to {cut} bytes", good[:cut], ext, k)
        for k in range(30):
            data = bytearray(good)
            for at in rng.integers(0, len(data), int(rng.integers(1, 12))):
                data[at] = int(rng.integers(0, 256))
            add(f"file/{fmt}/flipped", f"{fmt} with bytes changed (seed {k})", bytes(data), ext, k)
        if fmt != "obj" and fmt != "stl_ascii":
            for k, count in enumerate(COUNTS):
                if fmt == "stl_bin":
                    if count.lstrip("-").isdigit():
                        data = encode(fmt, V, F, counts=("", count))
                        add(f"file/{fmt}/counts", f"{fmt} triangle count {count}", data, ext, k)
                    continue
                for which in (0, 1):
                    counts = [str(len(V)), str(len(F))]
                    counts[which] = count
                    data = encode(fmt, V, F, counts=tuple(counts))
                    what = "vertex" if which == 0 else "face"
                    add(f"file/{fmt}/counts", f"{fmt} {what} count '{count}'", data, ext,
                        2 * k + which)
        if fmt in ("off", "obj", "ply_ascii", "stl_ascii"):
            for k, token in enumerate(COORDINATE_TOKENS):
                data = encode(fmt, V, F, tokens={(2, k % 3): token})
                add(f"file/{fmt}/tokens", f"{fmt} coordinate '{token}'", data, ext, k)
            if fmt != "stl_ascii":
                for k, token in enumerate(INDEX_TOKENS):
                    data = encode(fmt, V, F, tokens={("face", 3, k % 3): token})
                    add(f"file/{fmt}/tokens", f"{fmt} face index '{token}'", data, ext, k)
    for ext in ("off", "obj", "ply", "stl"):
        for k, length in enumerate(RANDOM_LENGTHS):
            data = rng.integers(0, 256, length, dtype=np.uint8).tobytes()
            add("file/random", f"{length} random bytes as .{ext}", data, ext, k)
            add("file/random", f"{length} random bytes after a '{ext}' magic as .{ext}",
                {"off": b"OFF\n", "obj": b"v ", "ply": b"ply\n", "stl": b"solid "}[ext] + data,
                ext, k + 1)
    ply_head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n" \
               "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
    ply_good = ply_head + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
    special = {
        ("ply", "no end_header"): ply_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        ("ply", "16-byte truncated ASCII PLY"): ply_good[:16],
        ("ply", "end_header without a newline"): ply_head + "end_header",
        ("ply", "binary, no end_header"): ply_head.replace("ascii", "binary_little_endian"),
        ("ply", "element without properties, count 2^62"):
            "ply\nformat ascii 1.0\nelement junk 4611686018427387904\n" + ply_good[24:],
        ("ply", "unknown property type"): ply_good.replace("float x", "float128 x"),
        ("ply", "list count 255 with 3 entries"): ply_good.replace("\n3 0 1 2", "\n255 0 1 2"),
        ("ply", "list count uint 2^32 - 1"):
            ply_good.replace("list uchar int", "list uint int").replace("\n3 0 1 2",
                                                                       "\n4294967295 0 1 2"),
        ("ply", "face with two corners"): ply_good.replace("\n3 0 1 2", "\n2 0 1"),
        ("ply", "face before vertex element"):
            "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
            "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "end_header\n3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n",
        ("ply", "no vertex_indices"): ply_good.replace("vertex_indices", "colour"),
        ("ply", "unknown format"): ply_good.replace("ascii 1.0", "utf8 1.0"),
        ("ply", "float list of indices"): ply_good.replace("uchar int", "uchar float"),
        ("ply", "header only"): "ply\n",
        ("stl", "facet with four vertices"):
            "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
            "vertex 1 1 0\nendloop\nendfacet\nendsolid a\n",
        ("stl", "no endsolid"):
            "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
            "endloop\nendfacet\n",
        ("stl", "vertex nan 0 0"):
            "solid a\nfacet normal 0 0 1\nouter loop\nvertex nan 0 0\nvertex 1 0 0\n"
            "vertex 0 1 0\nendloop\nendfacet\nendsolid a\n",
        ("stl", "vertex a b c"):
            "solid a\nfacet normal 0 0 1\nouter loop\nvertex a b c\nvertex 1 0 0\nvertex 0 1 0\n"
            "endloop\nendfacet\nendsolid a\n",
        ("stl", "degenerate facet"):
            "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 0 0\nvertex 0 1 0\n"
            "endloop\nendfacet\nendsolid a\n",
        ("obj", "face only"): "f 1 2 3\n",
        ("obj", "index 2^63"): "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9223372036854775808\n",
        ("obj", "index 0"): "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
        ("obj", "vertex nan"): "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        ("obj", "a million corners"): "v 0 0 0\nv 1 0 0\nv 0 1 0\nf " + "1 " * 1000000 + "\n",
        ("off", "OFF only"): "OFF\n",
        ("off", "vertex count near 2^64 / 3"): f"OFF\n{2 ** 64 // 3 + 1} 1 0\n0 0 0\n",
        ("off", "a face of 10^9 corners"): "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n",
        ("off", "a face of 10^5 repeated corners"):
            "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n100000 " + "0 1 2 " * 33333 + "0\n",
        ("off", "one long line"): "OFF\n" + "1 " * 500000 + "\n",
        ("off", "empty"): "",
        ("off", "COFF"): "COFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
    }
    for k, ((ext, name), text) in enumerate(special.items()):
        data = text.encode("latin-1")
        for op in ("read_mesh", "cli:check"):
            cases.append(Case(f"{ext}: {name} via {op}", f"file/{ext}/special", op, data, ext))
    for name, path in (("a directory", "/"), ("a missing file", "/nonexistent/shell.obj"),
                       ("an unknown extension", "/etc/hostname"),
                       ("a device", "/dev/zero.off")):
        cases.append(Case(f"path: {name}", "file/path", "read_mesh", args={"path": path}))
    return cases


# Array mutations: name -> a description the worker turns into (V, F) (worker.mutate).
VERTEX_MUTATIONS = ("nan", "inf", "all 1e300", "all 1e-300", "empty", "shape (n, 2)",
                    "shape (n, 4)", "1-D", "3-D", "strings", "complex", "bool", "int dtype",
                    "nested lists", "None", "a string", "ragged lists", "object dtype")
FACE_MUTATIONS = ("index 2^32", "index 2^31", "index -1", "index n", "float integral",
                  "float 0.5", "float nan", "float 1e20", "uint64 max", "int8", "empty",
                  "shape (m, 4)", "shape (m, 2)", "1-D", "None", "ragged lists",
                  "duplicate face", "degenerate face", "flipped face", "bool",
                  "repeated vertex", "unused vertex", "non-manifold edge")
SCALE_MUTATIONS = ("scale 1e-84", "scale 1e156", "scale 1e100", "scale (1e6, 1, 1)",
                   "one vertex moved by 1e6", "scale 1e-6")
SHAPES = ("sliver grid 40 x 40", "fan of 10000 triangles")
FUNCTIONS = ("curvature", "conjugate_field", "check_self_supporting", "remesh", "planarize",
             "fabricate", "convert", "write_mesh", "polygon_mesh", "reference_tree",
             "reference_tree_points")
PARAMETERS = {
    "curvature": ("method",),
    "conjugate_field": ("eps", "mode", "alignment", "cancel_distance", "curvature_method",
                        "progress"),
    "check_self_supporting": ("supports", "thickness", "density", "tolerance",
                              "max_force_density", "length_unit", "material",
                              "panel_diagonals"),
    "remesh": ("panel_size", "field", "eps", "direction_weight", "alignment", "progress"),
    "planarize": ("tolerance", "max_iterations", "weights", "split_distance", "progress",
                  "reference_tree"),
    "fabricate": ("thickness", "gap", "tolerance", "split_distance", "units", "density",
                  "progress"),
    "convert": ("panel_size", "thickness", "gap", "tolerance", "split_distance", "units",
                "field", "progress", "source", "overlap"),
}
EXTRA_SUPPORTS = ("[]", "[2**40]", "[-1]", "[1.5]", "mask of wrong length", "all vertices",
                  "'top'", "[[0, 1]]")
# Whole-pipeline cases (seconds each): only a few of them in the fast subset.
HEAVY_FUNCTIONS = ("remesh", "planarize", "fabricate", "convert")


def api_cases():
    cases = []
    for function in FUNCTIONS:
        for mutation in VERTEX_MUTATIONS:
            cases.append(Case(f"{function}: vertices {mutation}", f"array/{function}",
                              f"api:{function}", args={"vertices": mutation}))
        for mutation in FACE_MUTATIONS:
            cases.append(Case(f"{function}: faces {mutation}", f"array/{function}",
                              f"api:{function}", args={"faces": mutation}))
    for function, parameters in PARAMETERS.items():
        for parameter in parameters:
            values = [repr(x) for x in HOSTILE_NUMBERS] + [repr(x) if x is not object else
                                                           "object()" for x in HOSTILE_OBJECTS]
            if parameter == "supports":
                values += list(EXTRA_SUPPORTS)
            for value in values:
                cases.append(Case(f"{function}: {parameter}={value}", f"param/{function}",
                                  f"api:{function}", args={"param": (parameter, value)},
                                  heavy=function in HEAVY_FUNCTIONS))
    for function in ("curvature", "conjugate_field", "check_self_supporting", "remesh",
                     "convert", "write_mesh"):
        for mutation in SCALE_MUTATIONS:
            cases.append(Case(f"{function}: {mutation}", f"scale/{function}", f"api:{function}",
                              args={"vertices": mutation},
                              heavy=function in HEAVY_FUNCTIONS))
    for function in ("curvature", "conjugate_field", "check_self_supporting", "remesh"):
        for shape in SHAPES:
            cases.append(Case(f"{function}: {shape}", f"shape/{function}", f"api:{function}",
                              args={"shape": shape}, heavy=function in HEAVY_FUNCTIONS))
    cli = [("cli:convert", "--split-distance 1e-9"), ("cli:convert", "--tolerance 1e-300"),
           ("cli:convert", "--panel-size nan"), ("cli:convert", "--panel-size 1e300"),
           ("cli:check", "--supports-file huge"), ("cli:check", "--supports-file empty"),
           ("cli:check", "--density nan"), ("cli:check", "--density 0"),
           ("cli:check", "--thickness -1"), ("cli:check", "--json report"),
           ("cli:remesh", "--panel-size 0"), ("cli:remesh", "--panel-size 1e-9"),
           ("cli:remesh", "--report report"), ("cli:field", "--eps nan"),
           ("cli:curvature", "--method best"), ("cli:sample", "dome --faces -5"),
           ("cli:sample", "dome --faces 0"), ("cli:sample", "nosuch"),
           ("cli:panels", "no quads file")]
    for op, option in cli:
        cases.append(Case(f"{op} {option}", f"cli/{op[4:]}", op, args={"option": option},
                          heavy=op in ("cli:convert", "cli:remesh")))
    return cases


def all_cases():
    return file_cases() + api_cases()


def fast_subset(cases):
    """Indices of the fast subset: every special and path case, one case in four of the
    other light ones, the scale and CLI cases on the light functions, and no case that runs
    the whole pipeline on a valid input except the issue's CLI reproducers."""
    chosen = []
    for i, case in enumerate(cases):
        if case.group.endswith("/special") or case.group == "file/path":
            chosen.append(i)
        elif case.op.startswith("cli:convert") and ("1e-9" in case.name or "1e-300" in case.name):
            chosen.append(i)
        elif case.heavy:
            continue
        elif case.group.startswith(("scale/", "shape/", "cli/")) or i % 4 == 0:
            chosen.append(i)
    return chosen
