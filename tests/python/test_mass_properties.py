"""rotkit.mass_properties against independent truth: analytic solids, trimesh,
SciPy's qhull, and a quadrature rule written here (never rotkit's own output)."""

import numpy as np
import pytest
import trimesh
from scipy.spatial import ConvexHull
from scipy.spatial.transform import Rotation

import rotkit


def _closed_meshes(rng):
    """trimesh's own closed primitives and hulls of random point clouds."""
    yield "box", trimesh.creation.box(extents=[3.0, 1.0, 0.4])
    yield "icosphere", trimesh.creation.icosphere(subdivisions=3, radius=1.3)
    yield "uv_sphere", trimesh.creation.uv_sphere(radius=0.8, count=[24, 24])
    yield "capsule", trimesh.creation.capsule(height=2.0, radius=0.5)
    yield "cylinder", trimesh.creation.cylinder(radius=0.5, height=3.0, sections=40)
    yield "cone", trimesh.creation.cone(radius=1.0, height=2.0, sections=40)
    yield "annulus", trimesh.creation.annulus(r_min=0.5, r_max=1.0, height=0.7)
    yield "torus", trimesh.creation.torus(major_radius=2.0, minor_radius=0.4)
    for i in range(6):
        pts = rng.normal(size=(40 + 100 * i, 3)) * rng.uniform(0.2, 3.0, size=3)
        yield f"hull{i}", trimesh.convex.convex_hull(pts)


def _random_pose(rng, scale=10.0):
    return Rotation.random(random_state=rng).as_matrix(), rng.uniform(-scale, scale, size=3)


def test_matches_trimesh_on_closed_meshes(rng):
    for name, mesh in _closed_meshes(rng):
        assert mesh.is_watertight and mesh.is_winding_consistent, name
        R, t = _random_pose(rng)
        V = np.asarray(mesh.vertices) @ R.T + t
        F = np.asarray(mesh.faces)
        truth = trimesh.triangles.mass_properties(V[F], density=2.5)
        r = rotkit.mass_properties(V, F, density=2.5)
        assert r.diagnostics.closed and not r.diagnostics.inverted, name
        assert r.volume == pytest.approx(truth.volume, rel=1e-11), name
        assert r.mass == pytest.approx(truth.mass, rel=1e-11), name
        assert np.allclose(r.center_of_mass, truth.center_mass, rtol=0, atol=1e-10), name
        scale = np.abs(truth.inertia).max()
        assert np.allclose(r.inertia, truth.inertia, rtol=0, atol=1e-9 * scale), name
        assert r.area == pytest.approx(mesh.area, rel=1e-11), name


def test_principal_frame_reconstructs_the_tensor(rng):
    mesh = trimesh.creation.box(extents=[3.0, 2.0, 1.0])
    R, t = _random_pose(rng)
    r = rotkit.mass_properties(np.asarray(mesh.vertices) @ R.T + t, mesh.faces)
    P = Rotation.from_quat(np.roll(r.principal_orientation, -1)).as_matrix()  # [w,x,y,z] -> scipy [x,y,z,w]
    assert np.allclose(P @ np.diag(r.principal_moments) @ P.T, r.inertia, atol=1e-12)
    assert np.all(np.diff(r.principal_moments) <= 0)
    # The equivalent box of a box is that box: sides 1, 2, 3 along the principal axes
    # (largest moment first), the axes are the box's (up to sign), box_center the centroid.
    assert np.allclose(r.box_size, [1.0, 2.0, 3.0], atol=1e-12)
    assert np.allclose(np.abs(P.T @ R), np.eye(3)[[2, 1, 0]], atol=1e-9)
    assert np.allclose(r.box_center, t, atol=1e-12) and not r.box_clamped


def test_rotated_translated_copy_transforms_as_R_I_Rt_plus_parallel_axis(rng):
    mesh = trimesh.creation.torus(major_radius=1.5, minor_radius=0.3)
    V, F = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    base = rotkit.mass_properties(V, F)
    for _ in range(10):
        R, t = _random_pose(rng, 100.0)
        r = rotkit.mass_properties(V @ R.T + t, F)
        assert np.allclose(r.center_of_mass, R @ base.center_of_mass + t, atol=1e-11)
        assert np.allclose(r.inertia, R @ base.inertia @ R.T, atol=1e-11)
        # About the world origin the tensor gains the parallel-axis term m (|c|^2 E - c c^T);
        # trimesh integrates about the origin directly (an independent route).
        c = r.center_of_mass
        about_origin = r.inertia + r.mass * (c @ c * np.eye(3) - np.outer(c, c))
        truth = trimesh.triangles.mass_properties((V @ R.T + t)[F], center_mass=np.zeros(3)).inertia
        assert np.allclose(about_origin, truth, rtol=0, atol=1e-9 * np.abs(truth).max())


def test_far_from_origin_keeps_precision():
    # Unit-density 1 x 2 x 3 box, rotated, 1e6 away: truth independent of the offset.
    box = trimesh.creation.box(extents=[1.0, 2.0, 3.0])
    R = Rotation.from_euler("xyz", [0.3, -0.2, 0.9]).as_matrix()
    t = np.array([1e6, -1e6, 2e6])
    r = rotkit.mass_properties(np.asarray(box.vertices) @ R.T + t, box.faces)
    truth = R @ np.diag([13.0, 10.0, 5.0]) * 6.0 / 12.0 @ R.T
    assert r.volume == pytest.approx(6.0, rel=1e-9)
    assert np.allclose(r.center_of_mass, t, rtol=0, atol=1e-8)
    assert np.allclose(r.inertia, truth, rtol=0, atol=1e-7)


@pytest.mark.parametrize("levels", [(3, 4, 5)])
def test_icosphere_converges_at_second_order(levels):
    # Inscribed polyhedra: the volume and inertia errors fall 4x per halving of the edge length.
    radius = 1.0
    V_true = 4.0 / 3.0 * np.pi * radius**3
    errs = []
    for level in levels:
        m = trimesh.creation.icosphere(subdivisions=level, radius=radius)
        r = rotkit.mass_properties(m.vertices, m.faces)
        errs.append(
            max(abs(r.volume - V_true) / V_true, abs(r.principal_moments[0] - 0.4 * V_true) / (0.4 * V_true))
        )
    assert 3.7 < errs[0] / errs[1] < 4.3 and 3.7 < errs[1] / errs[2] < 4.3, errs


def _shell_by_quadrature(V, F, density):
    """Edge-midpoint rule (exact for quadratics over a triangle): area, first and second moments."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    mids = np.stack([(a + b) / 2, (b + c) / 2, (c + a) / 2])  # (3, T, 3)
    w = density * area / 3.0
    mass = 3 * w.sum()
    com = np.einsum("t,ktj->j", w, mids) / mass
    d = mids - com
    second = np.einsum("t,kti,ktj->ij", w, d, d)
    inertia = np.trace(second) * np.eye(3) - second
    return area.sum(), mass, com, inertia


def test_shell_matches_quadrature_on_open_and_closed_meshes(rng):
    sphere = trimesh.creation.icosphere(subdivisions=4)
    open_sphere = trimesh.Trimesh(sphere.vertices, sphere.faces[sphere.vertices[sphere.faces[:, 0], 2] < 0.6])
    for mesh in (sphere, open_sphere, trimesh.creation.box(extents=[1, 2, 3])):
        R, t = _random_pose(rng)
        V, F = np.asarray(mesh.vertices) @ R.T + t, np.asarray(mesh.faces)
        area, mass, com, inertia = _shell_by_quadrature(V, F, 0.7)
        r = rotkit.mass_properties(V, F, density=0.7, mode="shell")
        assert r.mode == "shell"
        assert r.area == pytest.approx(area, rel=1e-12) and r.mass == pytest.approx(mass, rel=1e-12)
        assert np.allclose(r.center_of_mass, com, atol=1e-11)
        assert np.allclose(r.inertia, inertia, atol=1e-11 * np.abs(inertia).max())
    # A thin spherical shell: I = 2/3 m R^2.
    r = rotkit.mass_properties(sphere.vertices, sphere.faces, mode="shell")
    assert np.allclose(r.principal_moments, 2.0 / 3.0 * r.mass, rtol=2e-3)


def test_convex_matches_qhull(rng):
    for i in range(10):
        pts = rng.normal(size=(20 + 300 * i, 3)) * [3.0, 1.0, 0.5] + rng.uniform(-1e3, 1e3, size=3)
        qh = ConvexHull(pts)
        r = rotkit.mass_properties(pts, np.zeros((0, 3), dtype=np.int64), mode="convex")
        assert r.volume == pytest.approx(qh.volume, rel=1e-10)
        assert r.area == pytest.approx(qh.area, rel=1e-10)
        truth = trimesh.triangles.mass_properties(_oriented(pts, qh))
        assert np.allclose(r.center_of_mass, truth.center_mass, atol=1e-9)
        assert np.allclose(r.inertia, truth.inertia, atol=1e-8 * np.abs(truth.inertia).max())
        hull = rotkit.convex_hull(pts)
        assert set(np.unique(hull)) <= set(qh.vertices)  # hull vertices are qhull's extreme points
    # The hull of a non-convex mesh (torus): qhull of its vertices.
    torus = trimesh.creation.torus(major_radius=1.0, minor_radius=0.3)
    r = rotkit.mass_properties(torus.vertices, torus.faces, mode="convex")
    assert r.volume == pytest.approx(ConvexHull(torus.vertices).volume, rel=1e-10)
    assert r.diagnostics.closed  # diagnostics are the input's


def _oriented(pts, qh):
    """qhull's simplices turned outward using its facet normals."""
    tris = pts[qh.simplices]
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    flip = np.einsum("ij,ij->i", n, qh.equations[:, :3]) < 0
    tris[flip] = tris[flip][:, [0, 2, 1]]
    return tris


def test_open_mesh_is_an_error_in_exact_mode():
    m = trimesh.creation.icosphere(subdivisions=2)
    with pytest.raises(rotkit.MeshError, match=r"open \(\d+ boundary edges.*mode='shell'.*mode='convex'"):
        rotkit.mass_properties(m.vertices, m.faces[:-4])
    assert issubclass(rotkit.MeshError, ValueError)
    d = rotkit.mesh_diagnostics(m.vertices, m.faces[:-4])
    assert not d.closed and d.consistently_oriented and d.boundary_edges == 6


def test_misoriented_mesh_is_an_error_and_inverted_is_flipped():
    m = trimesh.creation.icosphere(subdivisions=2)
    F = np.array(m.faces)
    F[0] = F[0, ::-1]
    with pytest.raises(rotkit.MeshError, match=r"not consistently oriented \(3 edges used twice in the same"):
        rotkit.mass_properties(m.vertices, F)
    good = rotkit.mass_properties(m.vertices, m.faces)
    inv = rotkit.mass_properties(m.vertices, m.faces[:, ::-1])
    assert inv.diagnostics.inverted and inv.diagnostics.signed_volume == pytest.approx(-good.volume)
    assert inv.volume == pytest.approx(good.volume) and np.allclose(inv.inertia, good.inertia, atol=1e-14)


def test_index_types_and_float32_agree():
    m = trimesh.creation.icosphere(subdivisions=2)
    ref = rotkit.mass_properties(m.vertices, m.faces)
    for F in (
        m.faces.astype(np.int32),
        m.faces.astype(np.uint32),
        m.faces.astype(np.int16),
        m.faces.tolist(),
    ):
        assert np.array_equal(rotkit.mass_properties(m.vertices, F).inertia, ref.inertia)
    r32 = rotkit.mass_properties(m.vertices.astype(np.float32), m.faces)
    assert np.allclose(r32.inertia, ref.inertia, rtol=1e-6)


@pytest.mark.parametrize(
    "vertices, triangles, kwargs, message",
    [
        (np.zeros((0, 3)), np.zeros((0, 3), int), {}, "'vertices' is empty"),
        (np.eye(3), np.zeros((0, 3), int), {}, "'triangles' is empty"),
        (np.eye(3), [[0, 1, 2]], {}, "open"),
        (np.eye(3)[:, :2], [[0, 1, 2]], {}, r"'vertices' must have shape \(n, 3\) \(one mesh\), got \(3, 2\)"),
        (np.zeros((2, 3, 3)), [[0, 1, 2]], {}, r"'vertices' must have shape \(n, 3\) \(one mesh\), got \(2, 3, 3\)"),
        (np.eye(3), [[0, 1, 2, 0]], {}, r"'triangles' must have shape \(n, 3\), got \(1, 4\)"),
        (np.eye(3), [[0.0, 1.0, 2.0]], {}, "'triangles' must be an integer array"),
        (np.array([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]]), [[0, 1, 2]], {}, r"contains NaN at index \(0, 2\)"),
        (np.eye(3), [[0, 1, 3]], {}, "triangle 0 has vertex index 3 .corner 2., out of range for 3"),
        (np.eye(3), [[0, -1, 2]], {}, "vertex index -1"),
        (np.eye(3), [[0, 1, 2]], {"mode": "solid"}, "'mode' must be 'exact', 'shell' or 'convex'"),
        (np.eye(3), [[0, 1, 2]], {"density": 0.0}, "'density' must be positive"),
        (np.eye(3), [[0, 1, 2]], {"density": np.nan}, "'density' must be positive"),
        (np.eye(3), [[0, 1, 2]], {"mode": "convex"}, "at least 4 points"),
        (
            np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.0]]),
            [[0, 1, 2]],
            {"mode": "convex"},
            "coplanar",
        ),
        (np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0.0]]), [[0, 1, 2]], {"mode": "shell"}, "zero surface area"),
        (np.eye(3), [[0, 1, 2], [0, 2, 1]], {}, "zero volume"),
    ],
)
def test_bad_input(vertices, triangles, kwargs, message):
    with pytest.raises(ValueError, match=message):
        rotkit.mass_properties(vertices, triangles, **kwargs)


def test_mass_properties_releases_the_gil():
    """While one thread integrates a large mesh, Python code in another keeps running."""
    import threading

    m = trimesh.creation.icosphere(subdivisions=7)  # 327,680 triangles
    v, f = np.asarray(m.vertices, dtype=np.float64), np.asarray(m.faces)
    done = threading.Event()

    def work():
        for _ in range(5):
            rotkit.mass_properties(v, f)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
    t.join()
    assert ticks > 1000


def test_nan_is_located_by_its_index_in_the_array_given():
    """The first NaN is named by its numpy index: (vertex, axis) for a mesh, (sequence, element,
    component) for a batch of sequences, so a user can look it up directly."""
    import re

    V, F = np.eye(4, 3), np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])
    V = V.copy()
    V[3, 0] = np.nan
    for mode in ("exact", "shell", "convex"):
        with pytest.raises(ValueError, match=re.escape("'vertices' contains NaN at index (3, 0)")):
            rotkit.mass_properties(V, F, mode=mode)
    with pytest.raises(ValueError, match=re.escape("'vertices' contains NaN at index (3, 0)")):
        rotkit.mesh_diagnostics(V, F)
    for tris, kw in [(np.zeros((0, 3), int), {"mode": "convex"}), (np.zeros((0, 3), int), {}), (F.astype(float), {})]:
        # the NaN first, whatever else is wrong with the triangles
        with pytest.raises(ValueError, match=re.escape("'vertices' contains NaN at index (3, 0)")):
            rotkit.mass_properties(V, tris, **kw)
    with pytest.raises(ValueError, match=re.escape("'vertices' contains NaN at index (3, 0)")):
        rotkit.mesh_diagnostics(V, F.astype(float))
    big = np.tile(np.eye(4, 3), (20000, 1))  # both threads' halves of the check
    big[-1, 2] = -np.inf
    with pytest.raises(ValueError, match=re.escape("'vertices' contains inf at index (79999, 2)")):
        rotkit.mass_properties(big, F)
    q = np.tile([1.0, 0.0, 0.0, 0.0], (2, 5, 1))
    q[1, 3, 2] = np.inf
    with pytest.raises(ValueError, match=re.escape("'q' contains inf at index (1, 3, 2)")):
        rotkit.quat_continuity(q)
    with pytest.raises(ValueError, match=re.escape("contains NaN at index (4, 0)")):
        rotkit.convex_hull(np.r_[np.eye(3), [[0, 0, 0], [np.nan, 0, 0]]])


def test_float32_vertices_and_a_transform_match_trimesh_on_the_moved_points(rng):
    # float32 is widened inside (no numpy copy) and the transform applied in that pass: the truth is
    # trimesh on the same float32 values widened and moved in numpy.
    for name, mesh in list(_closed_meshes(rng))[:8]:
        V32 = np.asarray(mesh.vertices, dtype=np.float32)
        F = np.asarray(mesh.faces)
        R, t = _random_pose(rng)
        M = np.eye(4)
        M[:3, :3] = R * np.array([1.5, 0.7, 2.0])  # rotation and a non-uniform scale
        M[:3, 3] = t
        moved = V32.astype(np.float64) @ M[:3, :3].T + M[:3, 3]
        truth = trimesh.triangles.mass_properties(moved[F], density=1.5)
        for r in (rotkit.mass_properties(V32, F, density=1.5, transform=M),
                  rotkit.mass_properties(V32.astype(np.float64), F.astype(np.int32), density=1.5, transform=M)):
            assert r.volume == pytest.approx(truth.volume, rel=1e-11), name
            assert np.allclose(r.center_of_mass, truth.center_mass, rtol=0, atol=1e-9), name
            scale = np.abs(truth.inertia).max()
            assert np.allclose(r.inertia, truth.inertia, rtol=0, atol=1e-9 * scale), name
        plain = trimesh.triangles.mass_properties(V32.astype(np.float64)[F])
        assert rotkit.mass_properties(V32, F).volume == pytest.approx(plain.volume, rel=1e-12), name


def test_float32_widening_memory_reused_across_sizes_and_threads(rng):
    # The widened points live in a block kept from call to call: meshes of growing, shrinking and growing
    # sizes, one after another and from four threads at once, each give trimesh's values on its own points
    # (a block handed to two calls at once, or a stale tail of a larger mesh, would not).
    import concurrent.futures

    meshes = [trimesh.creation.icosphere(subdivisions=s, radius=1.0 + s) for s in (4, 1, 5, 2, 5, 3)]
    for m in meshes:
        m.apply_translation(rng.normal(size=3) * 3)
    truth = [trimesh.triangles.mass_properties(np.asarray(m.vertices, np.float32).astype(np.float64)[m.faces])
             for m in meshes]

    def check(i):
        m = meshes[i]
        r = rotkit.mass_properties(np.asarray(m.vertices, dtype=np.float32), np.asarray(m.faces))
        assert r.volume == pytest.approx(truth[i].volume, rel=1e-11), i
        assert np.allclose(r.center_of_mass, truth[i].center_mass, rtol=0, atol=1e-9), i
        return i

    for i in range(len(meshes)):
        check(i)
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        assert sorted(pool.map(check, list(range(len(meshes))) * 4)) == sorted(list(range(len(meshes))) * 4)


def test_float32_and_transform_errors_are_named():
    V = np.eye(3, dtype=np.float32)
    V[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"contains NaN at index \(1, 2\)"):
        rotkit.mass_properties(V, [[0, 1, 2]])
    with pytest.raises(ValueError, match="not affine"):
        rotkit.mass_properties(np.eye(3, dtype=np.float32), [[0, 1, 2]], transform=np.ones((4, 4)))
    with pytest.raises(ValueError, match="'transform' must have shape"):
        rotkit.mass_properties(np.eye(3), [[0, 1, 2]], transform=np.eye(3))


@pytest.mark.parametrize("isa", ["sse2", "avx2"])
def test_each_instruction_set_the_cpu_runs_matches_trimesh(isa):
    # ROTKIT_MASS_ISA caps the kernels chosen at import (mass_kernel_dispatch.cpp), so each
    # narrower path runs in its own process; the result is checked there against trimesh.
    import os
    import subprocess
    import sys

    code = (
        "import numpy as np, trimesh, rotkit\n"
        "m = trimesh.creation.torus(major_radius=2.0, minor_radius=0.4, major_sections=300, minor_sections=120)\n"
        "rng = np.random.default_rng(1)\n"
        "F = m.faces[rng.permutation(len(m.faces))]\n"
        "F = np.take_along_axis(F, (np.arange(3) + rng.integers(0, 3, len(F))[:, None]) % 3, 1)\n"
        "for T in (F, F.astype(np.int32)):\n"
        "    r = rotkit.mass_properties(m.vertices, T)\n"
        "    t = trimesh.triangles.mass_properties(m.vertices[T])\n"
        "    assert r.diagnostics.closed and abs(r.volume - t.volume) < 1e-11 * t.volume\n"
        "    assert np.abs(r.inertia - t.inertia).max() < 1e-9 * np.abs(t.inertia).max()\n"
        "    d = rotkit.mesh_diagnostics(m.vertices, np.concatenate([T[:-5], T[-5:, ::-1]]))\n"
        "    assert d.misoriented_edges > 0 and not d.closed\n"
        "print(rotkit.MASS_KERNEL_ISA)\n"
    )
    env = dict(os.environ, ROTKIT_MASS_ISA=isa)
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    chosen = proc.stdout.split()[-1]
    if chosen != isa:  # the cap only narrows: a CPU without AVX2 + FMA runs sse2 under both
        assert isa == "avx2" and chosen == "sse2", chosen
        pytest.skip("this CPU has no AVX2 + FMA: the AVX2 kernels cannot run here")
