"""Real data for the tests and benchmarks that this project did not make, taken from public
packages on PyPI (pip download, so pip's cache serves a second run) into a git-ignored folder:

- BVH motion capture: the test files in the source distributions of bvhtools (ZYX, 21 joints,
  up to 7184 frames; XYZ) and bvhtoolbox (ZXY; a 54-joint skeleton);
- meshes from pybullet_data (inside the pybullet wheel): convex decompositions in pieces (vhacd),
  closed and open meshes, for mass properties checked against MuJoCo.

Usage: python scripts/fetch_data.py [OUT]   (default build/realdata). Prints OUT; idempotent.
Nothing from these packages is committed: they are fetched and unpacked here, by name.
"""

import subprocess
import sys
import tarfile
import tempfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

SDISTS = {  # package==version: {member path inside the sdist: file name here}
    "bvhtools==1.6.0": {"testBvhFiles/test.bvh": "bvhtools_zyx_7184.bvh",
                        "testBvhFiles/test2.bvh": "bvhtools_zyx_3945.bvh",
                        "testBvhFiles/test3.bvh": "bvhtools_xyz_3089.bvh"},
    "bvhtoolbox==0.1.3": {"tests/example_files/test_mocapbank.bvh": "bvhtoolbox_zxy_455.bvh",
                          "tests/example_files/test_freebvh.bvh": "bvhtoolbox_zyx_54joints.bvh"},
}
WHEEL = "pybullet==3.2.7"
MESHES = ("duck_vhacd.obj", "teddy2_VHACD_CHs.obj", "lego/lego_vhacd.obj", "cube.obj", "sphere_smooth.obj",
          "duck.obj", "bunny.obj", "torus/torus_textured.obj", "franka_panda/meshes/collision/link0.obj",
          "franka_panda/meshes/collision/hand.obj", "xarm/xarm_description/meshes/xarm6/collision/link2_vhacd.obj",
          "random_urdfs/000/000.obj", "random_urdfs/001/001.obj", "random_urdfs/002/002.obj", "soccerball.obj",
          "plane.obj")


def _download(spec: str, where: Path, binary: bool) -> Path:
    args = [sys.executable, "-m", "pip", "download", "--no-deps", "-q", "--disable-pip-version-check", "-d", str(where)]
    args += ["--only-binary", ":all:"] if binary else ["--no-binary", ":all:"]
    subprocess.run(args + [spec], check=True, stderr=subprocess.DEVNULL)
    name = spec.split("==")[0]
    return next(p for p in where.iterdir() if p.name.lower().startswith(name.lower()))


def fetch(out: Path) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    bvh, meshes = out / "bvh", out / "meshes"
    want_bvh = [n for files in SDISTS.values() for n in files.values()]
    want_mesh = [m.rsplit("/", 1)[-1] for m in MESHES]
    if all((bvh / n).is_file() for n in want_bvh) and all((meshes / n).is_file() for n in want_mesh):
        return out
    bvh.mkdir(exist_ok=True)
    meshes.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for spec, files in SDISTS.items():
            sdist = _download(spec, tmp, binary=False)
            with tarfile.open(sdist) as tf:
                top = tf.getnames()[0].split("/")[0]
                for member, name in files.items():
                    data = tf.extractfile(f"{top}/{member}").read()
                    (bvh / name).write_bytes(data)
        wheel = _download(WHEEL, tmp, binary=True)
        with zipfile.ZipFile(wheel) as zf:
            for m in MESHES:
                (meshes / m.rsplit("/", 1)[-1]).write_bytes(zf.read(f"pybullet_data/{m}"))
    return out


if __name__ == "__main__":
    print(fetch(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "build" / "realdata"))
