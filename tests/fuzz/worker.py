"""Runs fuzz cases (indices into cases.all_cases()) one after another in this process and
prints, for each, `START i` and then `END i <outcome> <detail as JSON>`; run_fuzz.py starts
it with time and memory limits and reads those lines. A crash or a hang shows as a START
without its END.

Outcomes: success, clean error (an SSPQError, ValueError, TypeError or OSError with a
message; from the command line, exit status 2 and one `error: ...` line), traceback (any
other exception, or one with an empty message) and non-finite (a result or a written file
with NaN or infinity where the API promises numbers, or JSON that a strict parser refuses).
"""

import contextlib
import dataclasses
import io
import json
import math
import os
import sys
import tempfile
import traceback
import warnings

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases as corpus  # noqa: E402

# Results that are NaN by definition where a measure is undefined (documented in their
# dataclasses): not counted as non-finite output.
MAY_BE_NAN = {"height_correction", "face_differential_stress", "sigma_D", "theta",
              "deviation_before_mm",
              "gamma_interior",   # remesh measures: NaN without an interior quad
              "phi",              # and without a regular (valence-4) interior vertex
              # infinite when given so: split_distance=inf means "never split"
              "split_distance", "split_distance_mm"}


class NonFinite(Exception):
    pass


def strict_json(text, what):
    def refuse(constant):
        raise NonFinite(f"{what}: JSON constant {constant}")
    return json.loads(text, parse_constant=refuse)


def check_finite(value, where="result", depth=0):
    """NonFinite naming the first NaN or infinity in value (arrays, numbers, dataclasses,
    dicts, sequences), except in the fields of MAY_BE_NAN."""
    if depth > 6:
        return
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            if f.name not in MAY_BE_NAN:
                check_finite(getattr(value, f.name), f"{where}.{f.name}", depth + 1)
    elif isinstance(value, tuple) and hasattr(value, "_asdict"):  # a NamedTuple
        check_finite(value._asdict(), where, depth)
    elif isinstance(value, dict):
        for key, item in value.items():
            if key not in MAY_BE_NAN:
                check_finite(item, f"{where}[{key!r}]", depth + 1)
    elif isinstance(value, (list, tuple)):
        for k, item in enumerate(value[:10000]):
            check_finite(item, f"{where}[{k}]", depth + 1)
    elif isinstance(value, np.ndarray) and value.dtype.kind in "fc":
        if not np.all(np.isfinite(value)):
            raise NonFinite(f"{where} has NaN or infinite entries")
    elif isinstance(value, (float, np.floating)) and not math.isfinite(value):
        raise NonFinite(f"{where} is {value}")


def check_outputs(folder):
    """Every JSON file under folder must parse strictly; every .npz must be finite."""
    for root, _dirs, files in os.walk(folder):
        for name in files:
            path = os.path.join(root, name)
            if name.endswith(".json"):
                with open(path) as stream:
                    strict_json(stream.read(), name)
            elif name.endswith(".npz"):
                with np.load(path) as data:
                    for key in data.files:
                        if data[key].dtype.kind == "f":
                            check_finite(data[key], f"{name}:{key}")
                        elif data[key].dtype.kind == "U" and key in ("measures", "timings"):
                            strict_json(str(data[key]), f"{name}:{key}")


# --- building the inputs of API cases ---

def base_mesh():
    return corpus.small_dome(5)


def quads_of(V):
    """The n x n grid's quads over small_dome(5)'s vertices, as a PolygonMesh."""
    import sspq_workbench as sspq
    n = 5
    faces = [(i * n + j, i * n + j + 1, (i + 1) * n + j + 1, (i + 1) * n + j)
             for i in range(n - 1) for j in range(n - 1)]
    return sspq.PolygonMesh.from_faces(V, np.array(faces))


def mutate_vertices(V, mutation):
    W = V.copy()
    if mutation == "nan":
        W[3, 1] = np.nan
    elif mutation == "inf":
        W[4, 2] = np.inf
    elif mutation == "all 1e300":
        W = W * 1e296
    elif mutation == "all 1e-300":
        W = W * 1e-304
    elif mutation == "empty":
        W = np.zeros((0, 3))
    elif mutation == "shape (n, 2)":
        W = W[:, :2]
    elif mutation == "shape (n, 4)":
        W = np.column_stack([W, W[:, 0]])
    elif mutation == "1-D":
        W = W.ravel()
    elif mutation == "3-D":
        W = W[None]
    elif mutation == "strings":
        W = W.astype(str)
    elif mutation == "complex":
        W = W + 1j
    elif mutation == "bool":
        W = W > 0
    elif mutation == "int dtype":
        W = W.astype(np.int64)
    elif mutation == "nested lists":
        W = W.tolist()
    elif mutation == "None":
        W = None
    elif mutation == "a string":
        W = "vertices"
    elif mutation == "ragged lists":
        W = [list(p) for p in W]
        W[2] = W[2][:2]
    elif mutation == "object dtype":
        W = W.astype(object)
        W[1, 1] = "x"
    elif mutation.startswith("scale (1e6"):
        W = W * [1e6, 1, 1]
    elif mutation.startswith("scale"):
        W = W * float(mutation.split()[1])
    elif mutation == "one vertex moved by 1e6":
        W[12, 2] += 1e6
    else:
        raise KeyError(mutation)
    return W


def shaped_mesh(shape):
    """(V, F) of one of cases.SHAPES."""
    if shape == "sliver grid 40 x 40":
        n = 40
        x, y = np.meshgrid(np.linspace(0, 10000.0, n + 1), np.linspace(0, 100.0, n + 1))
        V = np.column_stack([x.ravel(), y.ravel(), 100.0 * np.sin(x.ravel() / 3000.0)])
        a = (np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]).ravel()
        F = np.concatenate([np.column_stack([a, a + 1, a + n + 2]),
                            np.column_stack([a, a + n + 2, a + n + 1])])
        return V, F
    if shape == "fan of 10000 triangles":
        k = 10000
        t = 2 * np.pi * np.arange(k) / k
        V = np.vstack([[0.0, 0.0, 1000.0],
                       np.column_stack([5000 * np.cos(t), 5000 * np.sin(t), np.zeros(k)])])
        i = np.arange(k)
        return V, np.column_stack([np.zeros(k, dtype=np.int64), 1 + i, 1 + (i + 1) % k])
    raise KeyError(shape)


def mutate_faces(F, V, mutation):
    G = F.copy()
    n = len(V)
    if mutation == "index 2^32":
        G[5, 1] = 2 ** 32
    elif mutation == "index 2^31":
        G[5, 1] = 2 ** 31
    elif mutation == "index -1":
        G[5, 1] = -1
    elif mutation == "index n":
        G[5, 1] = n
    elif mutation == "float integral":
        G = G.astype(float)
    elif mutation == "float 0.5":
        G = G.astype(float)
        G[0, 0] = 0.5
    elif mutation == "float nan":
        G = G.astype(float)
        G[0, 0] = np.nan
    elif mutation == "float 1e20":
        G = G.astype(float)
        G[0, 0] = 1e20
    elif mutation == "uint64 max":
        G = G.astype(np.uint64)
        G[1, 2] = np.iinfo(np.uint64).max
    elif mutation == "int8":
        G = G.astype(np.int8)
    elif mutation == "empty":
        G = np.zeros((0, 3), dtype=np.int64)
    elif mutation == "shape (m, 4)":
        G = np.column_stack([G, G[:, 0]])
    elif mutation == "shape (m, 2)":
        G = G[:, :2]
    elif mutation == "1-D":
        G = G.ravel()
    elif mutation == "None":
        G = None
    elif mutation == "ragged lists":
        G = G.tolist()
        G[1] = G[1][:2]
    elif mutation == "duplicate face":
        G = np.vstack([G, G[:1]])
    elif mutation == "degenerate face":
        G[2] = [G[2, 0], G[2, 0], G[2, 1]]
    elif mutation == "flipped face":
        G[3] = G[3, ::-1]
    elif mutation == "bool":
        G = G > 3
    elif mutation == "repeated vertex":
        G[4, 2] = G[4, 0]
    elif mutation == "unused vertex":
        G = G[:-2]
    elif mutation == "non-manifold edge":
        G = np.vstack([G, [[G[0, 0], G[0, 1], G[6, 2]]]])
    else:
        raise KeyError(mutation)
    return G


def parameter_value(parameter, text, V):
    if text == "object()":
        return object()
    if text == "mask of wrong length":
        return np.zeros(len(V) - 1, dtype=bool)
    if text == "all vertices":
        return np.ones(len(V), dtype=bool)
    if parameter == "progress" and text == "None":
        return None
    if parameter == "weights" and text == "None":
        return None
    return eval(text, {"nan": float("nan"), "inf": float("inf"), "object": object})  # noqa: S307


def run_api(function, args, tmp):
    import sspq_workbench as sspq

    V, F = shaped_mesh(args["shape"]) if "shape" in args else base_mesh()
    if "vertices" in args:
        V = mutate_vertices(V, args["vertices"])
    if "faces" in args:
        F = mutate_faces(F, base_mesh()[0], args["faces"])
    kwargs = {}
    if "param" in args:
        name, text = args["param"]
        kwargs[name] = parameter_value(name, text, base_mesh()[0])
    if function == "curvature":
        return sspq.curvature(V, F, **kwargs)
    if function == "conjugate_field":
        return sspq.conjugate_field(V, F, **kwargs)
    if function == "check_self_supporting":
        result = sspq.check_self_supporting(V, F, **kwargs)
        strict_json(json.dumps(result.to_dict()), "to_dict")
        return result
    if function == "remesh":
        kwargs.setdefault("panel_size", 2000.0)
        return sspq.remesh(V, F, **kwargs)
    if function == "planarize":
        quads = quads_of(base_mesh()[0])
        return sspq.planarize(quads, V, F, **kwargs)
    if function == "fabricate":
        quads = quads_of(base_mesh()[0])
        result = sspq.fabricate(quads, V, F, out_dir=tmp, step=False, **kwargs)
        check_outputs(tmp)
        return result.summary
    if function == "convert":
        source = kwargs.pop("source", (V, F))
        kwargs.setdefault("panel_size", 2000.0)
        result = sspq.convert(source, tmp, step=False, **kwargs)
        check_outputs(tmp)
        return result.summary
    if function == "write_mesh":
        path = os.path.join(tmp, "out.obj")
        sspq.write_mesh(path, V, F)
        return sspq.read_mesh(path)
    if function == "polygon_mesh":
        return sspq.PolygonMesh.from_faces(V, F).areas()
    if function in ("reference_tree", "reference_tree_points"):
        # The helper's reference surface kept across calls (fabricate's planariser and
        # measures): bad meshes into the tree, or bad query points into a good tree.
        from sspq_workbench._native import helper
        good_V, good_F = base_mesh()
        if function == "reference_tree":
            return helper.ReferenceTree(V, F).distances(good_V)
        return helper.ReferenceTree(good_V, good_F).distances(V)
    raise KeyError(function)


def cli_argv(case, tmp):
    """The argv of a cli:* case; the input file is the case's bytes, or a healthy dome."""
    command = case.op[4:]
    if case.data or case.ext:
        path = os.path.join(tmp, "input." + case.ext)
        with open(path, "wb") as out:
            out.write(case.data)
    else:
        import sspq_workbench as sspq
        V, F = base_mesh()
        path = os.path.join(tmp, "input.obj")
        sspq.write_mesh(path, V, F)
    option = case.args.get("option", "")
    if command == "curvature":
        argv = ["curvature", path, "-o", os.path.join(tmp, "k.npz")] + option.split()
    elif command == "check":
        if option.startswith("--supports-file"):
            supports = os.path.join(tmp, "supports.txt")
            with open(supports, "w") as out:
                out.write("0 1 2 99999999999999999999999\n" if "huge" in option else "")
            argv = ["check", path, "--supports-file", supports]
        elif option.startswith("--json"):
            argv = ["check", path, "--json", os.path.join(tmp, "check.json")]
        else:
            argv = ["check", path, "--json", os.path.join(tmp, "check.json")] + option.split()
    elif command == "field":
        argv = ["field", path, "-o", os.path.join(tmp, "field.npz")] + option.split()
    elif command == "remesh":
        argv = ["remesh", path, "-o", os.path.join(tmp, "quads.obj"), "--report",
                os.path.join(tmp, "remesh.json")]
        argv += option.split() if "--panel-size" in option else ["--panel-size", "2000"]
    elif command == "convert":
        argv = ["convert", path, "-o", os.path.join(tmp, "out"), "--panel-size", "2000"]
        argv += option.split()
    elif command == "sample":
        argv = ["sample"] + option.split() + ["-o", os.path.join(tmp, "s.obj")]
    elif command == "panels":
        argv = ["panels", "/nonexistent/quads.obj", "--reference", path, "-o",
                os.path.join(tmp, "panels"), "--no-step"]
    else:
        raise KeyError(command)
    return argv


def run_cli(case, tmp):
    """(outcome, detail) of the command line on the case."""
    from sspq_workbench.cli import main

    argv = cli_argv(case, tmp)
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            status = main(argv)
        except SystemExit as exc:  # argparse: a usage error
            status = exc.code
    message = err.getvalue().strip()
    if status == 0:
        check_outputs(tmp)
        return "success", ""
    if status == 2 and message and message.splitlines()[-1].strip() not in ("error:",):
        return "clean error", message.splitlines()[-1][:300]
    return "traceback", f"exit {status}: {message[-300:]}"


def run_case(case, tmp):
    from sspq_workbench.errors import SSPQError

    try:
        if case.op.startswith("cli:"):
            return run_cli(case, tmp)
        if case.op in ("read_mesh", "read_polygon_mesh"):
            import sspq_workbench as sspq
            path = case.args.get("path")
            if path is None:
                path = os.path.join(tmp, "input." + case.ext)
                with open(path, "wb") as out:
                    out.write(case.data)
            result = getattr(sspq, case.op)(path)
        else:
            result = run_api(case.op[4:], case.args, tmp)
        check_finite(result)
        return "success", ""
    except NonFinite as exc:
        return "non-finite", str(exc)
    except (SSPQError, ValueError, TypeError, OSError) as exc:
        if not str(exc).strip():
            return "traceback", f"{type(exc).__name__} with an empty message"
        return "clean error", f"{type(exc).__name__}: {str(exc)[:300]}"
    except Exception as exc:  # noqa: BLE001 - what the corpus is here to find
        return "traceback", "".join(traceback.format_exception_only(type(exc), exc))[-300:] + \
            traceback.format_exc(limit=-3)[-600:]


def main(indices):
    warnings.simplefilter("ignore")
    cases = corpus.all_cases()
    for i in indices:
        print(f"START {i}", flush=True)
        with tempfile.TemporaryDirectory(prefix="sspq_fuzz_") as tmp:
            outcome, detail = run_case(cases[i], tmp)
        print(f"END {i} {outcome.replace(' ', '_')} {json.dumps(detail)}", flush=True)


if __name__ == "__main__":
    main([int(i) for i in sys.argv[1:]])
