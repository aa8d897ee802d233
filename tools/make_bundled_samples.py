"""Write the bundled sample shells to resources/samples/NAME.obj.

Run from the checkout: /usr/bin/python3 tools/make_bundled_samples.py

The shells are exact thrust networks in millimetres (sspq_workbench.samples.shell) at
BUNDLED_FACES triangles. sspq_workbench.write_mesh writes OBJ coordinates as the shortest
decimals that read back exactly, so the files reproduce the generated float64 coordinates
bit for bit and stay exact equilibria. The generator is deterministic: rerunning it rewrites
the same meshes, and tests/unit/test_samples.py checks that the files match.
"""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sspq_workbench import write_mesh  # noqa: E402  (checkout on sys.path)
from sspq_workbench.samples import shell  # noqa: E402

BUNDLED = ("dome", "square", "lshape", "holes", "anisotropic")
BUNDLED_FACES = 2000
OUT = ROOT / "resources" / "samples"


def main():
    """Write every bundled shell and print its path, face count and size."""
    OUT.mkdir(parents=True, exist_ok=True)
    for name in BUNDLED:
        network = shell(name, faces=BUNDLED_FACES)
        path = OUT / f"{name}.obj"
        write_mesh(path, network.V, network.F)
        size_kb = path.stat().st_size / 1024
        print(f"{path.relative_to(ROOT)}: {len(network.F)} faces, {size_kb:.0f} kB")


if __name__ == "__main__":
    main()
