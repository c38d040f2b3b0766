"""rotkit.orientation_map_bake against a numpy barycentric reference on small meshes.

The reference finds, for every texel centre, the UV triangle containing it by
barycentric coordinates (solved with numpy.linalg), interpolates the corner
tangents and normals, and orthonormalizes; the baked texels are decoded with the
quaternion-to-matrix formula written out here (not rotkit's decoder).
"""

import numpy as np
import pytest

import rotkit


def random_mesh(rng, grid=4, jitter=0.25):
    """A jittered grid of UV triangles (two per cell, each with its own corners),
    random per-corner tangents and normals, one bitangent sign per triangle."""
    step = 1.0 / grid
    points = np.stack(np.meshgrid(np.arange(grid + 1), np.arange(grid + 1), indexing="xy"), -1).reshape(-1, 2)
    points = points * step
    inner = (points > 0) & (points < 1)
    points = points + inner * rng.uniform(-jitter, jitter, points.shape) * step
    tris = []
    for j in range(grid):
        for i in range(grid):
            a, b = j * (grid + 1) + i, j * (grid + 1) + i + 1
            c, d = b + grid + 1, a + grid + 1
            tris += [(a, b, c), (a, c, d)]
    tris = np.array(tris)
    uvs = points[tris].reshape(-1, 2)
    n = len(uvs)
    normals = rng.normal(size=(n, 3)) * 0.3 + [0, 0, 1]
    tangents = rng.normal(size=(n, 3)) * 0.3 + [1, 0, 0]
    signs = np.repeat(rng.choice([-1.0, 1.0], len(tris)), 3)
    return uvs, tangents, normals, signs, np.arange(n).reshape(-1, 3)


def reference(uvs, tangents, normals, signs, triangles, width, height, eps=1e-6):
    """Per texel: the triangle index containing its centre (-1 none, -2 on an edge
    or in two), and the interpolated orthonormal T, N and sign."""
    i, j = np.meshgrid(np.arange(width), np.arange(height), indexing="xy")
    centres = np.stack([(i + 0.5) / width, (j + 0.5) / height], -1).reshape(-1, 2)
    owner = np.full(len(centres), -1)
    bary = np.zeros((len(centres), 3))
    for f, c in enumerate(triangles):
        p = uvs[c]
        m = np.stack([p[1] - p[0], p[2] - p[0]], 1)  # columns
        if abs(np.linalg.det(m)) < 1e-14:
            continue
        l12 = np.linalg.solve(m, (centres - p[0]).T).T
        lam = np.column_stack([1 - l12.sum(1), l12])
        inside = (lam >= -eps).all(1)
        clear = (lam > eps).all(1)
        prev = owner.copy()
        owner[clear & (prev == -1)] = f
        owner[(clear & (prev != -1)) | (inside & ~clear)] = -2
        bary[owner == f] = lam[owner == f]
    ok = owner >= 0
    c = triangles[owner[ok]]
    lam = bary[ok][:, :, None]
    n = (lam * normals[c]).sum(1)
    t = (lam * tangents[c]).sum(1)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    t -= (t * n).sum(1, keepdims=True) * n
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    s = np.where(signs[c].sum(1) < 0, -1.0, 1.0)
    return owner.reshape(height, width), ok.reshape(height, width), t, n, s


def decode_texels(pixels):
    """RGBA = (x, y, z, w) / 2 + 1/2 -> columns 0 and 2 of R(q) and sign(w)."""
    x, y, z, w = np.moveaxis(2.0 * pixels.astype(np.float64) - 1.0, -1, 0)
    norm = np.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    t = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], -1)
    n = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], -1)
    return t, n, np.where(w < 0, -1.0, 1.0)


@pytest.mark.parametrize("size", [(32, 32), (45, 29)])
def test_texels_are_the_barycentric_frames(size):
    rng = np.random.default_rng(2203)
    mesh = random_mesh(rng)
    width, height = size
    pixels, coverage, zero = rotkit.orientation_map_bake(*mesh, width, height, margin=0)
    assert pixels.shape == (height, width, 4) and pixels.dtype == np.float32
    assert coverage.shape == (height, width) and zero == 0
    owner, ok, t_ref, n_ref, s_ref = reference(*mesh, width, height)
    assert ok.sum() > 0.9 * width * height
    assert (coverage[owner != -2] == np.where(ok, 0, rotkit.ORIENTATION_MAP_EMPTY)[owner != -2]).all()
    t, n, s = decode_texels(pixels[ok])
    np.testing.assert_allclose(n, n_ref, atol=2e-6)
    np.testing.assert_allclose(t, t_ref, atol=2e-6)
    np.testing.assert_array_equal(s, s_ref)
    assert (s_ref < 0).any() and (s_ref > 0).any()


def test_rgba8_texels_are_the_rgba8_codes():
    rng = np.random.default_rng(2204)
    mesh = random_mesh(rng)
    exact, coverage, _ = rotkit.orientation_map_bake(*mesh, 24, 24, margin=2)
    rgba8, coverage8, _ = rotkit.orientation_map_bake(*mesh, 24, 24, margin=2, encoding="rgba8")
    np.testing.assert_array_equal(coverage, coverage8)
    codes = np.round(rgba8.astype(np.float64) * 255.0)
    np.testing.assert_allclose(rgba8, codes / 255.0, atol=1e-7)
    # round(255 (c / 2 + 1/2)) of the exact texel's components, half a code either way.
    assert np.abs(codes - exact.astype(np.float64) * 255.0).max() <= 0.5 + 1e-3
    # the sign of w survives the quantization
    assert ((codes[..., 3] >= 128) == (exact[..., 3] > 0.5)).all()


def test_margin_copies_the_first_neighbour_filled_before():
    rng = np.random.default_rng(2205)
    uvs, t, n, s, tris = random_mesh(rng, grid=2)
    uvs = 0.3 + 0.4 * uvs  # one island in the middle, room around it
    margin = 5
    pixels, coverage, _ = rotkit.orientation_map_bake(uvs, t, n, s, tris, 40, 40, margin=margin)
    filled = coverage != rotkit.ORIENTATION_MAP_EMPTY
    # Chebyshev distance to the rasterized texels, by brute force.
    jj, ii = np.nonzero(coverage == 0)
    yy, xx = np.mgrid[0:40, 0:40]
    dist = np.min(np.maximum(np.abs(yy[..., None] - jj), np.abs(xx[..., None] - ii)), -1)
    np.testing.assert_array_equal(np.where(dist <= margin, dist, 255), coverage)
    order = [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (1, -1), (-1, 1), (1, 1)]
    for y, x in zip(*np.nonzero(filled & (coverage > 0)), strict=True):
        k = coverage[y, x]
        src = next((y + dy, x + dx) for dx, dy in order
                   if 0 <= y + dy < 40 and 0 <= x + dx < 40 and coverage[y + dy, x + dx] < k)
        np.testing.assert_array_equal(pixels[y, x], pixels[src])
    np.testing.assert_array_equal(pixels[~filled], np.broadcast_to([0.5, 0.5, 0.5, 1.0], pixels[~filled].shape))


@pytest.mark.parametrize("space", ["object", "tangent"])
def test_normal_map_perturbs_the_normal(space):
    rng = np.random.default_rng(2206)
    mesh = random_mesh(rng)
    uvs, tangents, normals, signs, tris = mesh
    w = h = 20
    m = rng.normal(size=(h, w, 3)) * 0.3 + [0, 0, 1]
    m /= np.linalg.norm(m, axis=-1, keepdims=True)
    nmap = (m * 0.5 + 0.5).astype(np.float32)
    pixels, _, _ = rotkit.orientation_map_bake(*mesh, w, h, margin=0, space=space, normal_map=nmap)
    owner, ok, t0, n0, s = reference(*mesh, w, h)
    mm = 2.0 * nmap.astype(np.float64)[ok] - 1.0  # texel centres coincide: the bilinear sample is the texel
    if space == "object":
        b0 = s[:, None] * np.cross(n0, t0)
        n_ref = mm[:, :1] * t0 + mm[:, 1:2] * b0 + mm[:, 2:] * n0
        t_ref = t0
        s_ref = s
    else:
        n_ref = mm
        t_ref = np.broadcast_to([1.0, 0.0, 0.0], mm.shape)
        s_ref = np.ones(len(mm))
    n_ref = n_ref / np.linalg.norm(n_ref, axis=1, keepdims=True)
    t_ref = t_ref - (t_ref * n_ref).sum(1, keepdims=True) * n_ref
    t_ref /= np.linalg.norm(t_ref, axis=1, keepdims=True)
    t, n, sg = decode_texels(pixels[ok])
    np.testing.assert_allclose(n, n_ref, atol=2e-5)
    np.testing.assert_allclose(t, t_ref, atol=2e-5)
    np.testing.assert_array_equal(sg, s_ref)


def test_tangent_space_without_a_normal_map_is_the_identity():
    rng = np.random.default_rng(2207)
    pixels, coverage, _ = rotkit.orientation_map_bake(*random_mesh(rng), 16, 16, space="tangent")
    np.testing.assert_allclose(pixels, np.broadcast_to([0.5, 0.5, 0.5, 1.0], pixels.shape), atol=1e-7)


def test_zero_area_triangles_are_counted_and_drawn_nowhere():
    uvs = np.array([[0.1, 0.1], [0.5, 0.5], [0.9, 0.9], [0.2, 0.2], [0.2, 0.2], [0.2, 0.2]])
    t = np.tile([1.0, 0, 0], (6, 1))
    n = np.tile([0, 0, 1.0], (6, 1))
    _, coverage, zero = rotkit.orientation_map_bake(uvs, t, n, np.ones(6), [[0, 1, 2], [3, 4, 5]], 16, 16)
    assert zero == 2
    assert (coverage == rotkit.ORIENTATION_MAP_EMPTY).all()


def test_bad_input_is_named():
    rng = np.random.default_rng(2208)
    uvs, t, n, s, tris = random_mesh(rng, grid=1)
    bake = rotkit.orientation_map_bake
    with pytest.raises(ValueError, match="'normals' must have shape"):
        bake(uvs, t, n[:-1], s, tris, 8, 8)
    with pytest.raises(ValueError, match="refers to corner 6"):
        bake(uvs, t, n, s, [[0, 1, 6]], 8, 8)
    s2 = s.copy()
    s2[2] = 0.0
    with pytest.raises(ValueError, match="sign of corner 2"):
        bake(uvs, t, n, s2, tris, 8, 8)
    t2 = t.copy()
    t2[1, 1] = np.nan
    with pytest.raises(ValueError, match="'tangents' contains NaN"):
        bake(uvs, t2, n, s, tris, 8, 8)
    with pytest.raises(ValueError, match="image size"):
        bake(uvs, t, n, s, tris, 0, 8)
    with pytest.raises(ValueError, match="margin"):
        bake(uvs, t, n, s, tris, 8, 8, margin=300)
    with pytest.raises(ValueError, match="'space' must be"):
        bake(uvs, t, n, s, tris, 8, 8, space="world")
    with pytest.raises(ValueError, match="'normal_map' must be"):
        bake(uvs, t, n, s, tris, 8, 8, normal_map=np.zeros((4, 4)))
