"""Sample meshes: self-supporting shells (exact thrust networks, mm) and analytic surfaces
with exact curvature. Pure numpy/scipy; no compiled helper needed.

    from sspq_workbench import samples
    V, F = samples.sample("dome", faces=20000)             # any name of sample_names()
    net = samples.shell("lshape", faces=20000)             # ThrustNetwork: V, F, edges, w, loads
    V, F = samples.sample("torus", faces=14600, stretch=4)
    surface = samples.analytic_surface("torus")            # exact k1, k2, d1, d2
    k1, k2, d1, d2 = surface.principal_curvature(V[F].mean(axis=1))
    path = samples.bundled_sample_path("dome")             # resources/samples/dome.obj
    shell = samples.corpus_shell("cross_vault")            # realistic shell, m (corpus.py)
    shell.V, shell.F, shell.supported                      # for names see corpus_names()
"""

import inspect

from ..resource_dir import RESOURCE_DIR
from . import analytic, corpus, shells
from .analytic import Cylinder, Saddle, Sphere, Torus, triangle_anisotropy
from .corpus import CorpusShell
from .thrust_network import ThrustNetwork

DEFAULT_FACES = 5000
# Written by tools/make_bundled_samples.py.
BUNDLED_DIR = RESOURCE_DIR / "samples"

_SHELLS = {
    "dome": (shells.dome, "dome on a circular plan, diameter 10 m, rise 2.5 m"),
    "square": (shells.square, "vault on a square plan 10 m x 10 m, rise 2.5 m"),
    "rect": (shells.rect, "vault on a 2:1 rectangular plan 20 m x 10 m, rise 2.5 m"),
    "lshape": (shells.lshape, "vault on an L-shaped plan, 10 m x 10 m less a 5 m x 5 m quadrant, "
                              "rise 2.5 m"),
    "holes": (shells.holes, "vault on a square plan 10 m x 10 m with two 2.5 m round openings "
                            "(supported), rise 2.5 m"),
    "anisotropic": (shells.anisotropic, "barrel-like vault on a 10 m x 10 m plan under anisotropic "
                                        "stress (A/B = 3), rise 2.5 m"),
}
_ANALYTIC = {
    "sphere": (analytic.sphere, Sphere, "geodesic sphere, radius 1 (mm), outward normals"),
    "cylinder": (analytic.cylinder, Cylinder, "open cylinder, radius 1, length 4 (mm), axis z"),
    "saddle": (analytic.saddle, Saddle, "hyperbolic paraboloid z = (x^2 - y^2) / 2 over "
                                        "[-1, 1]^2 (mm), normals up"),
    "torus": (analytic.torus, Torus, "torus R = sqrt(10), r = 1 (mm) of the paper's Fig. 8; "
                                     "stretch, jitter, pattern set its anisotropy"),
}


def sample_names():
    """Names of all samples, shells first: list of str."""
    return list(_SHELLS) + list(_ANALYTIC)


def sample_descriptions():
    """One line per sample, with its size: dict name -> str (shells: 'exact thrust network'
    added)."""
    described = {name: f"{text} (exact thrust network)" for name, (_, text) in _SHELLS.items()}
    described.update({name: text for name, (_, _, text) in _ANALYTIC.items()})
    return described


def _check_params(name, function, params):
    """Raise ValueError unless every key of params is a parameter of function, listing the
    valid ones."""
    valid = list(inspect.signature(function).parameters)
    unknown = sorted(set(params) - set(valid))
    if unknown:
        raise ValueError(f"{name!r} has no parameter {', '.join(unknown)}; "
                         f"valid parameters: {', '.join(valid)}")


def shell(name, faces=DEFAULT_FACES, **params):
    """The self-supporting shell `name` (dome, square, rect, lshape, holes, anisotropic)
    as a ThrustNetwork with about `faces` triangles; params as in samples.shells.
    ValueError for an unknown name or parameter or a bad value."""
    if name not in _SHELLS:
        raise ValueError(f"unknown shell {name!r}; valid names: {', '.join(_SHELLS)}")
    builder = _SHELLS[name][0]
    _check_params(name, builder, params)
    return builder(faces=faces, **params)


def sample(name, faces=DEFAULT_FACES, **params):
    """Triangle mesh of the sample `name` (see sample_names) with about `faces` triangles:
    (V (n, 3) float64, F (m, 3) int32), normals up for the shells and the saddle, outward
    for the sphere, cylinder and torus. params as in samples.shells / samples.analytic;
    ValueError for an unknown name or parameter or a bad value."""
    if name in _SHELLS:
        network = shell(name, faces, **params)
        return network.V, network.F
    if name not in _ANALYTIC:
        raise ValueError(f"unknown sample {name!r}; valid names: {', '.join(sample_names())}")
    builder = _ANALYTIC[name][0]
    _check_params(name, builder, params)
    return builder(faces=faces, **params)


def analytic_surface(name, **params):
    """The exact surface behind the analytic sample `name` (sphere, cylinder, saddle,
    torus), constructed with its geometric params (radius, length, a, half_width, R, r):
    an AnalyticSurface with closest_point and principal_curvature."""
    if name not in _ANALYTIC:
        raise ValueError(f"{name!r} is not an analytic surface; "
                         f"valid names: {', '.join(_ANALYTIC)}")
    surface_class = _ANALYTIC[name][1]
    _check_params(name, surface_class, params)
    return surface_class(**params)


def corpus_names():
    """Names of the corpus of realistic shells (samples.corpus): list of str."""
    return list(corpus.BUILDERS)


def corpus_descriptions():
    """One line per corpus shell: dict name -> str (plan, rise, supports; all in metres)."""
    return {name: " ".join(builder.__doc__.split()) for name, builder in corpus.BUILDERS.items()}


def corpus_shell(name):
    """The corpus shell `name` (see corpus_names) as a samples.corpus.CorpusShell: an exact
    thrust network in metres with its supports; ValueError for an unknown name."""
    if name not in corpus.BUILDERS:
        raise ValueError(f"unknown corpus shell {name!r}; valid names: "
                         f"{', '.join(corpus.BUILDERS)}")
    return corpus.BUILDERS[name]()


def bundled_sample_path(name):
    """Path (str) of the bundled shell resources/samples/NAME.obj (mm, about 2000 faces);
    ValueError listing the bundled names if there is none of that name."""
    path = BUNDLED_DIR / f"{name}.obj"
    if not path.is_file():
        bundled = sorted(p.stem for p in BUNDLED_DIR.glob("*.obj"))
        raise ValueError(f"no bundled sample {name!r}; bundled: {', '.join(bundled)} "
                         f"(in {BUNDLED_DIR})")
    return str(path)


__all__ = [
    "BUNDLED_DIR", "CorpusShell", "Cylinder", "DEFAULT_FACES", "Saddle", "Sphere",
    "ThrustNetwork", "Torus",
    "analytic_surface", "bundled_sample_path", "corpus_descriptions", "corpus_names",
    "corpus_shell", "sample", "sample_descriptions", "sample_names",
    "shell", "triangle_anisotropy",
]
