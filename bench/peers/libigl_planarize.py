"""libigl's planarize_quad_mesh as a peer for bench/fabrication.py.

Runs INSIDE bench/.venv (made by bench/setup_venv.sh), never in the project's Python:

    bench/.venv/bin/python bench/peers/libigl_planarize.py IN.npz OUT.npz

IN.npz:  V (n, 3) float64, Q (m, 4) integer quads (libigl takes quads only), max_iter (int),
         threshold (float: libigl's stop, the largest distance between a quad's diagonals
         divided by their mean length), repeats (int, default 2).
OUT.npz: V (n, 3) the planarised vertices, time_s (median over `repeats` calls of
         igl.planarize_quad_mesh alone), times_s, libigl_version.

libigl 2.6.3 (Python): igl.planarize_quad_mesh(V, F, maxIter, threshold) is Shape-Up: each
iteration projects every quad's corners onto its best-fit plane and solves one prefactored
sparse system; it has no closeness or boundary term.
"""

import sys

import numpy as np

from libigl_peer import input_and_output_paths, libigl_version, timed_calls


def main(argv):
    paths = input_and_output_paths(argv, __doc__)
    if paths is None:
        return 2
    import igl

    data = np.load(paths[0])
    V = np.ascontiguousarray(data["V"], dtype=np.float64)
    Q = np.ascontiguousarray(data["Q"], dtype=np.int64)
    max_iter = int(data["max_iter"])
    threshold = float(data["threshold"])
    repeats = int(data["repeats"]) if "repeats" in data else 2
    out, times = timed_calls(lambda: igl.planarize_quad_mesh(V, Q, max_iter, threshold), repeats)
    np.savez(paths[1], V=np.asarray(out), time_s=float(np.median(times)),
             times_s=np.asarray(times), libigl_version=libigl_version())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
