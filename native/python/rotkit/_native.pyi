"""
Rotation Toolkit native core. Quaternions are [w, x, y, z], dual quaternions [rw, rx, ry, rz, dw, dx, dy, dz], matrices row-major; see docs/conventions.md.
"""
from __future__ import annotations
import numpy
import numpy.typing
import typing
__all__: list[str] = ['DEFAULT_AXIS_COLORS', 'DEFAULT_LEFT_HANDED_COLORS', 'MASS_KERNEL_ISA', 'MassProperties', 'MeshDiagnostics', 'MeshError', 'OPENSUBDIV_VERSION', 'ORIENTATION_MAP_EMPTY', 'PrincipalAxes', 'QTANGENT_BIAS', 'QTANGENT_FALLBACK_NORMAL', 'QTANGENT_FALLBACK_TANGENT', 'angular_velocity_lines', 'axis_angle_from_quat', 'box_lines', 'checksum', 'convex_hull', 'corners_form_quads', 'diagonalize', 'dq_apply', 'dq_blend', 'dq_conj', 'dq_from_matrix', 'dq_from_screw', 'dq_from_transform', 'dq_mul', 'dq_normalize', 'dq_pow', 'dq_sclerp', 'euler_filter', 'euler_from_quat', 'euler_sequence_from_quat', 'face_sizes', 'fcurves_sample', 'fit_grid_times', 'fitted_conversion', 'fitted_conversion_of_samples', 'hermite_angles', 'limit_surface_evaluate', 'limit_surface_frames', 'line_tubes', 'mass_properties', 'matrix_from_dq', 'matrix_from_quat', 'mesh_diagnostics', 'mikktspace_tangents', 'octahedral_decode', 'octahedral_encode', 'orientation_map_bake', 'principal_axes', 'qtangent_decode', 'qtangent_dequantize', 'qtangent_encode', 'qtangent_quantize', 'quat_angle', 'quat_between', 'quat_conj', 'quat_continuity', 'quat_exp', 'quat_from_axis_angle', 'quat_from_euler', 'quat_from_matrix', 'quat_log', 'quat_mul', 'quat_nlerp', 'quat_rotate', 'quat_slerp', 'screw_from_dq', 'spin_energy', 'spin_integrate', 'spin_momentum', 'split_quads', 'subdivide', 'swing_twist', 'tangent_frame_lines', 'transform_from_dq', 'triad_lines', 'triad_lines_from_quats']
class PrincipalAxes:
    """
    Result of principal_axes: the frame of a point cloud and its oriented box.
    """
    def __repr__(self) -> str:
        ...
    @property
    def box_center(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) center of the oriented bounding box
        """
    @property
    def box_size(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) full side lengths of that box along the axes
        """
    @property
    def center(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) weighted mean of the points
        """
    @property
    def defined(self) -> tuple[bool, bool, bool]:
        """
        (long, medium, short): whether the points determine each axis (False where its variance equals another's within tol: the axis given there is an arbitrary choice)
        """
    @property
    def dimension(self) -> int:
        """
        1 (collinear), 2 (coplanar) or 3: the dimensions the points span
        """
    @property
    def orientation(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (4,) [w, x, y, z], w >= 0: R's columns are the long, medium and short axes
        """
    @property
    def variances(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) covariance eigenvalues along those axes, descending (length^2)
        """
class MeshError(ValueError):
    pass
class MeshDiagnostics:
    """
    Topology and geometry checks of a triangle mesh.
    """
    def __repr__(self) -> str:
        ...
    @property
    def boundary_edges(self) -> int:
        """
        edges used by one triangle only
        """
    @property
    def closed(self) -> bool:
        """
        every edge used exactly twice, in opposite directions
        """
    @property
    def consistently_oriented(self) -> bool:
        """
        manifold and no edge used twice in the same direction
        """
    @property
    def degenerate_triangles(self) -> int:
        """
        triangles with a repeated index or |e1 x e2| <= 1e-12 |e1||e2|
        """
    @property
    def inverted(self) -> bool:
        """
        closed and consistent but the total signed volume is negative (inside out)
        """
    @property
    def misoriented_edges(self) -> int:
        """
        edges used twice in the same direction
        """
    @property
    def nonmanifold_edges(self) -> int:
        """
        edges used by three or more triangles
        """
    @property
    def num_triangles(self) -> int:
        """
        #T
        """
    @property
    def num_vertices(self) -> int:
        """
        #V
        """
    @property
    def signed_volume(self) -> float:
        """
        divergence-theorem volume with the triangles as oriented
        """
class MassProperties:
    """
    Result of mass_properties: mass, center of mass, inertia, principal frame, box.
    """
    def __repr__(self) -> str:
        ...
    @property
    def area(self) -> float:
        """
        surface area (convex: of the hull)
        """
    @property
    def box_center(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) the box's center (= center_of_mass)
        """
    @property
    def box_clamped(self) -> bool:
        """
        True if some s_i^2 was negative (no solid box has these moments) and was set to 0
        """
    @property
    def box_size(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) full sides of the solid box with the same mass and moments, along the principal axes: s_i^2 = 6/m (I_j + I_k - I_i)
        """
    @property
    def center_of_mass(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) in the vertices' coordinates
        """
    @property
    def diagnostics(self) -> MeshDiagnostics:
        """
        MeshDiagnostics of the input triangles
        """
    @property
    def hull_triangles(self) -> int:
        """
        convex mode: triangles of the hull
        """
    @property
    def inertia(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3, 3) row-major inertia tensor about the center of mass: integral of (|r|^2 E - r r^T) dm
        """
    @property
    def mass(self) -> float:
        """
        density * volume (shell: density * area)
        """
    @property
    def mode(self) -> str:
        """
        'exact', 'shell' or 'convex'
        """
    @property
    def principal_moments(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) eigenvalues of inertia, descending
        """
    @property
    def principal_orientation(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (4,) [w, x, y, z], w >= 0: columns of R are the axes of principal_moments
        """
    @property
    def volume(self) -> float:
        """
        solid volume (convex: of the hull); shell: enclosed volume if closed, else nan
        """
def angular_velocity_lines(origins: numpy.typing.ArrayLike, before: numpy.typing.ArrayLike, after: numpy.typing.ArrayLike, dt: typing.SupportsFloat | typing.SupportsIndex, scale: typing.SupportsFloat | typing.SupportsIndex = 1.0, color: numpy.typing.ArrayLike | None = None) -> tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.float32]]:
    """
    Angular velocity arrows by finite differences of two rotations.
    
    omega = 2 log(after * before^-1) / dt (rad per unit of dt, world axes), the
    shorter way round (q and -q are one rotation; atan2, so exact near 0 and pi).
    Per arrow a shaft from the origin to origin + scale * omega and two head
    strokes.
    
    Parameters
    ----------
    origins : (..., 3) array_like
    before, after : (..., 4) array_like, [w, x, y, z]
        World rotations dt apart (normalized here); the same leading shape as
        origins.
    dt : float
        > 0.
    scale : float
    color : (4,) array_like, RGBA, optional
        Default amber.
    
    Returns
    -------
    positions : (6N, 3) ndarray of float32
    colors : (6N, 4) ndarray of float32
    """
def axis_angle_from_quat(q: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.float64 | numpy.typing.NDArray[numpy.float64]]:
    """
    Axis and angle of q (normalized first; the w >= 0 representative).
    
    angle = 2 atan2(|v|, |w|) (no acos). The identity gives axis [1, 0, 0] and
    angle 0 (like mathutils). Unlike mathutils the angle never exceeds pi.
    
    Parameters
    ----------
    q : (..., 4) array_like, [w, x, y, z]
    
    Returns
    -------
    axis : (..., 3) ndarray of float64
        Unit.
    angle : (...) ndarray of float64 (a numpy float64 for a single q)
        In [0, pi].
    """
def box_lines(centers: numpy.typing.ArrayLike, quaternions: numpy.typing.ArrayLike, sizes: numpy.typing.ArrayLike, colors: numpy.typing.ArrayLike | None = None) -> tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.float32]]:
    """
    Oriented boxes as line segments: 12 edges per box.
    
    Per box the 4 edges parallel to local X (in colors[0]), then Y, then Z.
    
    Parameters
    ----------
    centers : (..., 3) array_like
    quaternions : (..., 4) array_like, [w, x, y, z]
    sizes : (..., 3) array_like
        Full side lengths along the box's local X, Y, Z; all three the same
        leading shape.
    colors : (3, 4) array_like, RGBA, optional
    
    Returns
    -------
    positions : (24N, 3) ndarray of float32
    colors : (24N, 4) ndarray of float32
    """
def checksum(data: numpy.typing.ArrayLike, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> int:
    """
    A 64-bit checksum of an array's bytes, for telling whether data changed.
    
    At memory speed (several GB/s: a few tenths of a ms for a 10^5-corner mesh's
    positions, corners, normals and UVs), for cache keys; not for security. The
    bytes in C order (dtype and shape are not part of it: equal bytes give equal
    checksums). Several arrays: each one's checksum the seed of the next, e.g.
    checksum(b, checksum(a)), so their order counts.
    
    Parameters
    ----------
    data : (...) array_like
        Any dtype.
    seed : int
        The checksum of the data before (0 for none), 0 <= seed < 2**64.
    
    Returns
    -------
    int
        The checksum, 0 <= value < 2**64.
    """
def convex_hull(points: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.int32]:
    """
    Convex hull of points by Quickhull.
    
    Closed and consistently oriented; coplanar facets come out triangulated.
    
    Parameters
    ----------
    points : (n, 3) array_like
        Positions.
    
    Returns
    -------
    triangles : (h, 3) ndarray of int32
        Outward-oriented triangles indexing points.
    
    Raises
    ------
    MeshError
        For fewer than 4 points, or coincident, collinear or coplanar ones.
    """
def corners_form_quads(corner_verts: typing.Annotated[numpy.typing.ArrayLike, numpy.int32], corner_edges: typing.Annotated[numpy.typing.ArrayLike, numpy.int32], edge_verts: typing.Annotated[numpy.typing.ArrayLike, numpy.int32]) -> bool:
    """
    Whether corners read 4 by 4 are quads, from the corners' edges alone.
    
    For a mesh with 4 corners per face on average (corners = 4 faces) without
    reading its face offsets: each corner's edge must join the corner's vertex and
    the next corner's in its group of 4, with two distinct vertices, and each
    group's opposite corners must differ. A triangle or a longer face anywhere
    breaks this at the first such face.
    
    Parameters
    ----------
    corner_verts : (4Q,) or (Q, 4) array_like of int32
        Each corner's vertex ('.corner_vert').
    corner_edges : (4Q,) array_like of int32
        Each corner's edge, to the next corner ('.corner_edge').
    edge_verts : (E, 2) or (2E,) array_like of int32
        Each edge's two vertices ('.edge_verts').
    
    Returns
    -------
    bool
        False also for an edge index out of range.
    
    Raises
    ------
    ValueError
        For a wrong shape or length.
    """
def diagonalize(S: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Diagonalize symmetric 3x3 matrices by Jacobi rotations accumulated in a quaternion.
    
    S = R diag(eigenvalues) R^T with R = matrix_from_quat(q) a right-handed
    rotation whose columns are the eigenvectors. With repeated eigenvalues the axes
    of that eigenspace are arbitrary (orthonormal).
    
    Parameters
    ----------
    S : (..., 3, 3) array_like, row-major
        Symmetric matrices (only (S + S^T)/2 is used).
    
    Returns
    -------
    q : (..., 4) ndarray of float64, [w, x, y, z]
        Unit, w >= 0.
    eigenvalues : (..., 3) ndarray of float64
        Sorted descending.
    
    Raises
    ------
    ValueError
        For a wrong shape, a non-real dtype, NaN or inf.
    """
def dq_apply(dq: numpy.typing.ArrayLike, points: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Transform points: p' = R p + t of dq_normalize(dq).
    
    Parameters
    ----------
    dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
    points : (..., 3) array_like
        Leading shapes broadcast with dq's (one dq for many points: dq of shape
        (8,) and points (N, 3)).
    
    Returns
    -------
    points_moved : (..., 3) ndarray of float64
    """
def dq_blend(dqs: numpy.typing.ArrayLike, weights: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Dual-quaternion linear blending (DLB, Kavan et al. 2008).
    
    Each dq is scaled to a unit real part, its sign flipped if its real part has a
    negative dot with the pivot (the dq of largest weight, the first on ties), the
    weighted sum is taken and fully normalized (dq_normalize).
    
    Parameters
    ----------
    dqs : (..., K, 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
        K >= 1 dual quaternions per blend.
    weights : (..., K) array_like
        Leading shapes broadcast with dqs'; K must match.
    
    Returns
    -------
    dq : (..., 8) ndarray of float64
        Unit.
    
    Raises
    ------
    ValueError
        If the weights cancel to a zero real part.
    """
def dq_conj(dq: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Quaternion conjugate of both parts, [r*, d*]: the inverse of a unit dq.
    
    Parameters
    ----------
    dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
    
    Returns
    -------
    dq_conj : (..., 8) ndarray of float64
    """
def dq_from_matrix(M: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Dual quaternion of a 4x4 rigid transform.
    
    Its 3x3 block goes through quat_from_matrix's rules (scale and shear removed by
    the nearest rotation; reflections and singular blocks raise).
    
    Parameters
    ----------
    M : (..., 4, 4) array_like, row-major
        Affine (last row [0, 0, 0, 1]), translation in the last column.
    
    Returns
    -------
    dq : (..., 8) ndarray of float64, [rw, rx, ry, rz, dw, dx, dy, dz]
        Real w >= 0.
    """
def dq_from_screw(axis: numpy.typing.ArrayLike, point: numpy.typing.ArrayLike, angle: numpy.typing.ArrayLike, displacement: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Unit dual quaternion of a screw motion (inverse of screw_from_dq).
    
    Parameters
    ----------
    axis : (..., 3) array_like
        Direction (normalized; zero raises).
    point : (..., 3) array_like
        Any point on the axis.
    angle : (...) array_like
        Radians.
    displacement : (...) array_like
        Along axis. All four leading shapes broadcast.
    
    Returns
    -------
    dq : (..., 8) ndarray of float64, [rw, rx, ry, rz, dw, dx, dy, dz]
    """
def dq_from_transform(q: numpy.typing.ArrayLike, t: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Unit dual quaternion of the rigid transform p -> R(q) p + t.
    
    Parameters
    ----------
    q : (..., 4) array_like, [w, x, y, z]
        Normalized first.
    t : (..., 3) array_like
        Translation; leading shapes broadcast with q's.
    
    Returns
    -------
    dq : (..., 8) ndarray of float64, [rw, rx, ry, rz, dw, dx, dy, dz]
        dual = 1/2 (0, t) q.
    """
def dq_mul(a: numpy.typing.ArrayLike, b: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Dual-quaternion product a * b (the transform b first, then a).
    
    Parameters
    ----------
    a, b : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
        Leading shapes broadcast.
    
    Returns
    -------
    ab : (..., 8) ndarray of float64
        Not normalized.
    """
def dq_normalize(dq: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Unit dual quaternion: real part unit AND real . dual = 0.
    
    real / |real|; dual / |real| minus its component along the real part (dividing
    by the real norm alone leaves real . dual != 0, which is no rigid transform).
    
    Parameters
    ----------
    dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
        Real part non-zero.
    
    Returns
    -------
    dq_unit : (..., 8) ndarray of float64
    """
def dq_pow(dq: numpy.typing.ArrayLike, t: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Power dq^t of a rigid transform: the same screw with angle and displacement times t.
    
    Closed form without the axis point, smooth as the angle goes to 0 (pure
    translation) and to pi.
    
    Parameters
    ----------
    dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
        dq_normalize'd and taken with real w >= 0 (the short way round).
    t : (...) array_like
        Exponents; shapes broadcast as in dq_sclerp.
    
    Returns
    -------
    dq_t : (..., 8) ndarray of float64
        Unit.
    """
def dq_sclerp(a: numpy.typing.ArrayLike, b: numpy.typing.ArrayLike, t: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Screw linear interpolation a (a* b)^t on the short path.
    
    b is replaced by -b when a.real . b.real < 0. Exactly a at t = 0 and +-b at
    t = 1; smooth as the relative angle goes to 0 and to pi.
    
    Parameters
    ----------
    a, b : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
        dq_normalize'd first.
    t : (...) array_like
        Interpolation parameters. All three leading shapes broadcast like numpy
        (the Batches rule in docs/conventions.md): for N pairs at M times pass
        a[:, None], b[:, None] and t of shape (M,) -> (N, M, 8).
    
    Returns
    -------
    dq : (..., 8) ndarray of float64
        Unit.
    """
def euler_filter(angles: numpy.typing.ArrayLike, order: str = 'XYZ', start: numpy.typing.ArrayLike | None = None) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.int64], numpy.typing.NDArray[numpy.uint8]]:
    """
    Euler angle sequences made continuous, each frame the same rotation.
    
    An Euler filter (as Blender's Discontinuity Filter, on every frame): frame i
    becomes, of the input's two Euler sets for its rotation ((x_i, x_j, x_k) and
    (x_i + pi, pi - x_j, x_k + pi) for the order's first, middle and last axes),
    each moved by whole turns per angle toward filtered frame i - 1, the one
    nearest to it (Euclidean distance of the triples; a tie keeps the previous
    frame's set). The first frame stays as it is, or is moved toward `start`.
    Both the 360-degree jumps and the branch flips go.
    
    Parameters
    ----------
    angles : (..., n, 3) array_like, [x, y, z]
        Radians, finite; each sequence runs along axis -2 (e.g. one bone's
        rotation_euler sampled at every frame).
    order : str
        As in quat_from_euler.
    start : (..., 3) array_like, [x, y, z], optional
        Angles the first frame of each sequence is moved toward; its leading
        shape broadcasts to the sequences'.
    
    Returns
    -------
    angles : (..., n, 3) ndarray of float64, [x, y, z]
        The filtered angles, radians.
    flips : (...) ndarray of int64
        Per sequence, the frames (from the second on) whose correction (the set,
        and the whole turns per angle) differs from the previous frame's: the
        discontinuities removed.
    alternate : (..., n) ndarray of uint8
        1 where the filtered frame holds the input's other set, else 0 (it
        differs from the input by whole turns per angle only).
    """
def euler_from_quat(q: numpy.typing.ArrayLike, order: str = 'XYZ', compatible: numpy.typing.ArrayLike | None = None) -> numpy.typing.NDArray[numpy.float64]:
    """
    Euler angles [x, y, z] of q for a Blender rotation order.
    
    Like mathutils Quaternion.to_euler(order[, compatible]): without `compatible`,
    the solution with the smallest sum of |angles|; with it, each of the two
    solutions is wrapped by whole turns toward `compatible` and the closer one is
    returned (keeps F-curves free of 360-degree jumps).
    
    Parameters
    ----------
    q : (..., 4) array_like, [w, x, y, z]
        Normalized first.
    order : str
        As in quat_from_euler.
    compatible : (..., 3) array_like, [x, y, z], optional
        Previous Euler angles, radians; leading shapes broadcast with q's.
    
    Returns
    -------
    angles : (..., 3) ndarray of float64, [x, y, z]
        Radians.
    """
def euler_sequence_from_quat(q: numpy.typing.ArrayLike, order: str = 'XYZ', start: numpy.typing.ArrayLike | None = None) -> numpy.typing.NDArray[numpy.float64]:
    """
    Euler angles of a sequence of rotations, continuous along the sequence.
    
    Element i is euler_from_quat(q[i], order, compatible=result[i - 1]); the first
    uses `start` as its compatible set, or none. No 360-degree jumps and no branch
    flips between neighbours: what an F-curve needs.
    
    Parameters
    ----------
    q : (..., n, 4) array_like, [w, x, y, z]
        Normalized first; each sequence runs along axis -2. A zero quaternion
        raises, naming its element.
    order : str
        As in quat_from_euler.
    start : (..., 3) array_like, [x, y, z], optional
        E.g. the original angles; its leading shape broadcasts with q's
        sequences.
    
    Returns
    -------
    angles : (..., n, 3) ndarray of float64, [x, y, z]
        Radians.
    """
def face_sizes(corner_verts: typing.Annotated[numpy.typing.ArrayLike, numpy.int32], corner_edges: typing.Annotated[numpy.typing.ArrayLike, numpy.int32], edge_verts: typing.Annotated[numpy.typing.ArrayLike, numpy.int32]) -> numpy.typing.NDArray[numpy.int32]:
    """
    Each face's corner count, from a mesh's corner arrays alone (no face offsets).
    
    Blender stores a mesh's corners face after face; corner i's edge joins its
    vertex to the next corner's in its face, and the last corner's back to the
    face's first vertex. A face ends where its edge returns to its first vertex
    (a valid face passes each vertex once), so the sizes follow from the corners'
    vertices and edges in one pass, where Blender's Python API gives face offsets
    only item by item (polygons.foreach_get('loop_total')).
    
    Parameters
    ----------
    corner_verts : (L,) array_like of int32
        Each corner's vertex ('.corner_vert').
    corner_edges : (L,) array_like of int32
        Each corner's edge ('.corner_edge').
    edge_verts : (E, 2) or (2E,) array_like of int32
        Each edge's two vertices ('.edge_verts').
    
    Returns
    -------
    sizes : (F,) ndarray of int32
        Corners per face, in face order (they sum to L).
    
    Raises
    ------
    ValueError
        For wrong shapes, or corners whose edges do not close into faces (an
        edge out of range or not at its corner's vertex, one that leads neither
        to the next corner nor back to the face's first vertex, corners left
        over), naming the corner.
    """
def fcurves_sample(co: numpy.typing.ArrayLike, handle_left: numpy.typing.ArrayLike, handle_right: numpy.typing.ArrayLike, interpolation: numpy.typing.ArrayLike, key_counts: numpy.typing.ArrayLike, extrapolation: numpy.typing.ArrayLike, frames: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Evaluate many Blender F-curves at the same frames, from their keyframe arrays.
    
    The keys of C curves are concatenated in order, as foreach_get returns them.
    Bezier segments get Blender's handle correction, so results match
    FCurve.evaluate to Blender's float32 precision.
    
    Parameters
    ----------
    co, handle_left, handle_right : (k, 2) array_like, (frame, value)
        Key points and their handles.
    interpolation : (k,) array_like of int
        Blender's Keyframe.interpolation values: 0 CONSTANT, 1 LINEAR, 2 BEZIER;
        others are rejected (evaluate those curves in Blender).
    key_counts : (C,) array_like of int
        Keys per curve, each at least 1, summing to k.
    extrapolation : (C,) array_like of int
        0 constant, 1 linear.
    frames : (m,) array_like
    
    Returns
    -------
    values : (C, m) ndarray of float64
        Curve i's values at the frames in row i.
    
    Raises
    ------
    ValueError
        Naming the curve and the problem: no keys, keys out of order, an
        unsupported mode or extrapolation, counts that do not add up to k.
    """
def fit_grid_times(every: numpy.typing.ArrayLike, kinks: numpy.typing.ArrayLike, subframes: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    The sub-frame grid of a fitted conversion, in time order.
    
    Frame by frame: (f - 2 eps where kinked), f - eps, f, f + eps, (f + 2 eps where
    kinked), then the interval's check samples f + gap j / subframes (0 < j <
    subframes); eps = 1e-3 min(1, subframes * smallest gap) frames.
    
    Parameters
    ----------
    every : (F,) array_like
        Frames, strictly ascending, F >= 1.
    kinks : (F,) array_like of int
        Nonzero where the grid adds +-2 eps.
    subframes : int
        Check samples per frame interval, at least 1.
    
    Returns
    -------
    times : (T,) ndarray of float64
    
    Raises
    ------
    ValueError
        Frames not ascending, shapes that do not match.
    """
def fitted_conversion(co: numpy.typing.ArrayLike, handle_left: numpy.typing.ArrayLike, handle_right: numpy.typing.ArrayLike, interpolation: numpy.typing.ArrayLike, key_counts: numpy.typing.ArrayLike, extrapolation: numpy.typing.ArrayLike, rows: numpy.typing.ArrayLike, held: numpy.typing.ArrayLike, every: numpy.typing.ArrayLike, kinks: numpy.typing.ArrayLike, subframes: typing.SupportsInt | typing.SupportsIndex, source_mode: str, mode: str, delta_source: numpy.typing.ArrayLike, delta_target: numpy.typing.ArrayLike, check: bool = True) -> dict[str, numpy.typing.NDArray[numpy.float64]]:
    """
    Convert F-curve rotation channels to another mode with keys fitted to the motion, in one pass.
    
    The source curves (keys as for fcurves_sample) are sampled at the check samples
    of the frames `every` (`subframes` per frame interval; see check_times below),
    turned into rotations (delta_source @ rotation), and converted into channels of
    `mode` (delta_target removed) that are continuous along them: each sample's
    quaternion sign, Euler solution and turns nearest the one before, so fast spins
    keep their turns. At every frame: the slopes of those channels, from the curves'
    own slopes there (arriving and leaving: apart at their keys) carried through the
    angular velocity and the inverse Jacobian of `mode` (finite differences at +-eps
    and +-2 eps, as fitted_conversion_of_samples takes them, where that is singular:
    Euler gimbal lock, axis-angle at no rotation, a vertical Bezier tangent), and the
    key values from the source rounded to float32 (as Blender holds it), each the
    set nearest the continuous channels there.
    
    Parameters
    ----------
    co, handle_left, handle_right : (k, 2) array_like, (frame, value)
        The source curves' keys, concatenated curve after curve.
    interpolation : (k,) array_like of int
        0 CONSTANT, 1 LINEAR, 2 BEZIER.
    key_counts : (C,) array_like of int
        Keys per curve.
    extrapolation : (C,) array_like of int
        0 constant, 1 linear.
    rows : (C,) array_like of int
        The source channel each curve animates.
    held : (ks,) array_like
        The value of each source channel no curve animates (ks: 4 for 'QUATERNION'
        and 'AXIS_ANGLE', 3 for Euler orders).
    every : (F,) array_like
        The frames that can get keys, strictly ascending, F >= 1.
    kinks : (F,) array_like of int
        Nonzero where the source may have a kink (its keys): one-sided differences
        there where finite differences are taken.
    subframes : int
        Check samples per frame interval, at least 1.
    source_mode, mode : str
        'QUATERNION', 'AXIS_ANGLE' or an Euler order 'XYZ' ... 'ZYX'.
    delta_source, delta_target : (4,) array_like, [w, x, y, z]
        The delta rotations Blender applies in the source and the new mode.
    check : bool
        Also measure keys on every frame (hermite_angles at the check samples).
    
    Returns
    -------
    result : dict of str to ndarray
        'values', 'left', 'right' (kn, F): the new channels at the frames and their
        slopes arriving at and leaving each (per frame); 'original' (S, 4): the
        original rotations at the S check samples (from the float32 source where a
        non-quaternion source channel exceeds 4 radians); 'check_times' (S,); with
        `check`, 'angles' (S,): radians between keys on every frame with those slopes
        and the original.
    
    Raises
    ------
    ValueError
        Shapes that do not match, frames not ascending, an unknown mode, curves
        fcurves_sample refuses, a source that is NaN or inf, or a quaternion source
        whose channels are zero (as float32) at a time (named).
    """
def fitted_conversion_of_samples(src: numpy.typing.ArrayLike, every: numpy.typing.ArrayLike, kinks: numpy.typing.ArrayLike, subframes: typing.SupportsInt | typing.SupportsIndex, source_mode: str, mode: str, delta_source: numpy.typing.ArrayLike, delta_target: numpy.typing.ArrayLike, dense: bool = False, check: bool = False) -> dict[str, numpy.typing.NDArray[numpy.float64]]:
    """
    fitted_conversion of source channels already sampled on the grid.
    
    Parameters
    ----------
    src : (ks, T) array_like
        The source channels at the T times of fit_grid_times(every, kinks, subframes).
    every : (F,) array_like
        The frames that can get keys, strictly ascending, F >= 1.
    kinks : (F,) array_like of int
        Nonzero where the source may have a kink.
    subframes : int
        Check samples per frame interval, at least 1.
    source_mode, mode : str
        'QUATERNION', 'AXIS_ANGLE' or an Euler order 'XYZ' ... 'ZYX'.
    delta_source, delta_target : (4,) array_like, [w, x, y, z]
        The delta rotations Blender applies in the source and the new mode.
    dense : bool
        Also return 'dense' (kn, T): the new channels on the whole grid.
    check : bool
        Also return 'angles' (S,), as fitted_conversion.
    
    Returns
    -------
    result : dict of str to ndarray
        As fitted_conversion, with 'dense' if asked.
    
    Raises
    ------
    ValueError
        As fitted_conversion.
    """
def hermite_angles(key_times: numpy.typing.ArrayLike, values: numpy.typing.ArrayLike, left: numpy.typing.ArrayLike, right: numpy.typing.ArrayLike, times: numpy.typing.ArrayLike, mode: str, delta: numpy.typing.ArrayLike, original: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Angles between rotation channels made of cubic Hermite segments and an original motion.
    
    The sub-frame check of a fitted conversion in one pass: each channel is, between
    neighbouring keys, the cubic Hermite curve in time through the keys' values
    (rounded to float32, as Blender stores them) with the given slopes (what Bezier
    keys with handles at 1/3 of their intervals evaluate to), constant outside the
    keys. At each time the channels are read as a rotation in `mode`, rotated by
    `delta` (delta @ rotation, as Blender applies a delta rotation) and compared
    with the original rotation there.
    
    Parameters
    ----------
    key_times : (K,) array_like
        Key times, strictly ascending, K >= 1.
    values, left, right : (k, K) array_like
        Per channel: the key values and the slopes arriving at (left) and leaving
        (right) each key, per frame. k is 4 for 'QUATERNION' ([w, x, y, z]) and
        'AXIS_ANGLE' ([angle, x, y, z]), 3 for Euler orders ([x, y, z]).
    times : (S,) array_like
        Where to compare; ascending is fastest, any order works.
    mode : str
        'QUATERNION' (normalized), 'AXIS_ANGLE' (a zero axis is no rotation) or an
        Euler order 'XYZ' ... 'ZYX'.
    delta : (4,) array_like, [w, x, y, z]
        Applied on the left of the channels' rotation.
    original : (S, 4) array_like, [w, x, y, z]
        Unit quaternions to compare with, one per time.
    
    Returns
    -------
    angles : (S,) ndarray of float64
        Radians in [0, pi]: 4 atan2(|p - q|, |p + q|) with q on p's hemisphere.
    
    Raises
    ------
    ValueError
        Shapes that do not match, key times not ascending, an unknown mode, NaN
        or inf anywhere, or quaternion channels that are zero at a time (named).
    """
def limit_surface_evaluate(vertices: numpy.typing.ArrayLike, face_sizes: numpy.typing.ArrayLike, face_indices: numpy.typing.ArrayLike, faces: numpy.typing.ArrayLike, uv: numpy.typing.ArrayLike, approx_level: typing.SupportsInt | typing.SupportsIndex = 3) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Limit surface position and first derivatives at given face parameters.
    
    Parameters
    ----------
    vertices, face_sizes, face_indices : array_like
        The cage, as for subdivide.
    faces : (S,) array_like of int
        Face indices.
    uv : (S, 2) array_like
        OpenSubdiv face parameters (as limit_surface_frames returns).
    approx_level : int
        As for limit_surface_frames.
    
    Returns
    -------
    positions : (S, 3) ndarray of float64
    du : (S, 3) ndarray of float64
        dP/du.
    dv : (S, 3) ndarray of float64
        dP/dv.
    
    Raises
    ------
    ValueError
        For a face out of range or without a limit surface.
    """
def limit_surface_frames(vertices: numpy.typing.ArrayLike, face_sizes: numpy.typing.ArrayLike, face_indices: numpy.typing.ArrayLike, density: typing.SupportsInt | typing.SupportsIndex = 2, approx_level: typing.SupportsInt | typing.SupportsIndex = 3) -> dict[str, numpy.typing.NDArray[numpy.int32] | numpy.typing.NDArray[numpy.float64]]:
    """
    Frames on the Catmull-Clark limit surface (OpenSubdiv Bfr).
    
    Each quad gets a density x density grid of samples at cell centers of its
    (u, v) in [0, 1]^2, each other n-gon the same grid on each of its n quad
    sub-faces. Holes and faces without a limit surface get no samples.
    
    Parameters
    ----------
    vertices, face_sizes, face_indices : array_like
        The cage, as for subdivide.
    density : int
        1..64.
    approx_level : int
        1..10, adaptive depth near irregular vertices (3 = Blender's default
        quality).
    
    Returns
    -------
    dict of str to ndarray
        S samples, faces in order: faces (S,) int32, uv (S, 2) OpenSubdiv face
        parameters, positions (S, 3), du (S, 3) dP/du, dv (S, 3) dP/dv, normals
        (S, 3) unit(du x dv) (zero where degenerate), float64.
    
    Raises
    ------
    ValueError
        For bad topology or input.
    """
def line_tubes(positions: numpy.typing.ArrayLike, radius: typing.SupportsFloat | typing.SupportsIndex, sides: typing.SupportsInt | typing.SupportsIndex = 6) -> tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.int32]]:
    """
    Thin tubes around line segments (for rendering overlay lines).
    
    Per segment a ring of `sides` vertices at its start, then one at its end, and
    `sides` outward-facing side quads.
    
    Parameters
    ----------
    positions : (2S, 3) array_like
        Segment ends in pairs, as the *_lines functions return.
    radius : float
        > 0, world units.
    sides : int
        3..64.
    
    Returns
    -------
    vertices : (2 * sides * S, 3) ndarray of float32
    quads : (sides * S, 4) ndarray of int32
    """
def mass_properties(vertices: numpy.typing.ArrayLike, triangles: numpy.typing.ArrayLike, density: typing.SupportsFloat | typing.SupportsIndex = 1.0, mode: str = 'exact', transform: numpy.typing.ArrayLike | None = None) -> MassProperties:
    """
    Mass properties of a triangle mesh, integrated exactly (divergence theorem).
    
    Integrates about the bounding-box center with compensated sums. A closed mesh
    whose normals all point inwards is integrated flipped and reported in
    diagnostics.inverted.
    
    Parameters
    ----------
    vertices : (V, 3) array_like
        Positions, V >= 1. float32 (C-contiguous) is widened to float64 inside,
        in one pass, with no numpy copy (Blender's positions).
    triangles : (T, 3) array_like of int
        Vertex indices (int32 and int64 used in place); may be empty in 'convex'
        mode.
    density : float
        Mass per volume (per area in 'shell' mode), > 0.
    mode : str
        'exact' (closed, consistently oriented solid), 'shell' (uniform thin
        surface) or 'convex' (solid convex hull of all vertices).
    transform : (4, 4) array_like, optional
        A row-major affine matrix (last row 0 0 0 1, e.g. an object's world
        matrix): the mesh measured is the vertices moved by it (p' = M p),
        applied in the same pass as the widening. The triangles are taken as
        given (a mirroring transform turns their winding inside out).
    
    Returns
    -------
    MassProperties
        volume, area, mass, center_of_mass (3,), inertia (3, 3) about the center
        of mass, principal_moments (3,) descending, principal_orientation (4,)
        [w, x, y, z], box_size (3,), box_center (3,), box_clamped, diagnostics.
    
    Raises
    ------
    MeshError
        (a ValueError) When the mode does not fit the mesh (open, misoriented,
        non-manifold, zero volume), naming the problem.
    ValueError
        For wrong shapes, NaN/inf, indices out of range, empty input or a bad
        density/mode.
    """
def matrix_from_dq(dq: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    4x4 rigid transform of a dual quaternion (dq_normalize'd first).
    
    Parameters
    ----------
    dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
    
    Returns
    -------
    M : (..., 4, 4) ndarray of float64, row-major
        Translation in the last column.
    """
def matrix_from_quat(q: numpy.typing.ArrayLike, size: typing.SupportsInt | typing.SupportsIndex = 3) -> numpy.typing.NDArray[numpy.float64]:
    """
    Rotation matrix of q (normalized first; a zero quaternion raises).
    
    Parameters
    ----------
    q : (..., 4) array_like, [w, x, y, z]
    size : int
        3 or 4.
    
    Returns
    -------
    R : (..., 3, 3) or (..., 4, 4) ndarray of float64, row-major
        Columns are the rotated basis axes; the 4x4 has zero translation.
    """
def mesh_diagnostics(vertices: numpy.typing.ArrayLike, triangles: numpy.typing.ArrayLike) -> MeshDiagnostics:
    """
    The checks mass_properties runs, alone.
    
    Closed, consistently oriented, inverted, boundary / non-manifold / misoriented
    edge counts, degenerate triangles, signed volume.
    
    Parameters
    ----------
    vertices : (V, 3) array_like
        Positions, V >= 1.
    triangles : (T, 3) array_like of int
        Vertex indices.
    
    Returns
    -------
    MeshDiagnostics
    """
def mikktspace_tangents(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float32], corner_verts: typing.Annotated[numpy.typing.ArrayLike, numpy.int32], face_sizes: typing.Annotated[numpy.typing.ArrayLike, numpy.int32], corner_normals: typing.Annotated[numpy.typing.ArrayLike, numpy.float32], corner_uvs: typing.Annotated[numpy.typing.ArrayLike, numpy.float32]) -> tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.float32]]:
    """
    MikkTSpace tangents and bitangent signs of a mesh's face corners.
    
    The tangent space Blender's Mesh.calc_tangents (and glTF, most engines) use,
    computed natively from arrays: quads split along their shorter UV diagonal,
    corners with one position, normal and UV welded, per-triangle tangents from
    positions and UVs, grouped per vertex by UV orientation across shared edges,
    each corner's tangent the corner-angle weighted sum of its group's, projected
    into the plane of its normal (Blender's 180 degree threshold and its angle
    weights). Corners of degenerate triangles (two corners at one position) take
    the tangent of their vertex's first proper corner. Matches Blender's
    loop.tangent and loop.bitangent_sign to float rounding (about 1e-7 rad;
    tests/blender/test_mikktspace.py).
    
    Parameters
    ----------
    positions : (V, 3) array_like of float32
        Vertex positions.
    corner_verts : (L,) array_like of int32
        Each face corner's vertex, face after face ('.corner_vert').
    face_sizes : (F,) array_like of int32
        Corners per face, each 3 or 4, summing to L (rotkit.face_sizes).
    corner_normals : (L, 3) array_like of float32
        Unit normal per corner (Mesh.corner_normals: smooth, flat, custom).
    corner_uvs : (L, 2) array_like of float32
        The UV map's coordinates per corner.
    
    Returns
    -------
    tangents : (L, 3) ndarray of float32
        Unit tangent per corner, perpendicular to its normal; (1, 0, 0) with
        sign -1 (as Blender gives it) for a corner no proper triangle reaches
        (a face whose UVs are all one point, not welded to a neighbour).
    signs : (L,) ndarray of float32
        +1 or -1: bitangent = sign * cross(normal, tangent).
    
    Raises
    ------
    ValueError
        For wrong shapes, a face of fewer than 3 or more than 4 corners (MikkTSpace
        takes triangles and quads; naming the face), face sizes that do not sum to
        L, a vertex index out of range or a NaN or infinite input (naming the
        corner).
    """
def octahedral_decode(codes: numpy.typing.ArrayLike, bits: typing.SupportsInt | typing.SupportsIndex = 15) -> tuple[numpy.float64 | numpy.typing.NDArray[numpy.float64], numpy.float64 | numpy.typing.NDArray[numpy.float64], numpy.float64 | numpy.typing.NDArray[numpy.float64]]:
    """
    Tangent frames from octahedral codes (the inverse of octahedral_encode).
    
    Parameters
    ----------
    codes : (..., 4) array_like of integers
        [N_u, N_v, T_u, T_v | sign bit 15], each coordinate in 0..2^bits - 1.
    bits : int, optional
        Bits per coordinate, as encoded (default 15).
    
    Returns
    -------
    tangents : (..., 3) float64
        Unit T as stored: not re-orthogonalized against N, so T . N is of the
        order of the quantization error.
    normals : (..., 3) float64
        Unit N.
    signs : (...) float64
        -1.0 where bit 15 of the last word is set, else +1.0.
    
    Raises
    ------
    ValueError
        bits outside 2..15, non-integer codes or a code out of range.
    """
def octahedral_encode(tangents: numpy.typing.ArrayLike, normals: numpy.typing.ArrayLike, signs: numpy.typing.ArrayLike, bits: typing.SupportsInt | typing.SupportsIndex = 15, return_degenerate: bool = False) -> numpy.typing.NDArray[numpy.uint16] | tuple[numpy.typing.NDArray[numpy.uint16], numpy.typing.NDArray[numpy.uint8]]:
    """
    Tangent frames as two octahedral unit vectors and a sign bit (as Godot 4 stores them).
    
    T and N are made orthonormal exactly as in qtangent_encode (same fallbacks),
    each mapped to the octahedron [-1, 1]^2 (v / |v|_1, the lower half folded) and
    each coordinate stored as a `bits`-bit unorm round((2^bits - 1) (c + 1) / 2).
    Budget 4 * bits + 1 bits in four uint16 words; bits = 15 fills 64 bits, the
    size of an int16 QTangent.
    
    Parameters
    ----------
    tangents : (..., 3) array_like
        Tangents T, any non-zero length.
    normals : (..., 3) array_like
        Normals N, any non-zero length.
    signs : (...) array_like
        Bitangent signs, each +1 or -1. Leading shapes broadcast.
    bits : int, optional
        Bits per octahedral coordinate, 2..15 (default 15).
    return_degenerate : bool, optional
        Also return the fallback mask, as qtangent_encode (default False).
    
    Returns
    -------
    codes : (..., 4) uint16
        [N_u, N_v, T_u, T_v], bit 15 of the last word set for mirrored frames.
    degenerate : (...) uint8, only with return_degenerate=True
        As qtangent_encode.
    
    Raises
    ------
    ValueError
        bits outside 2..15, a wrong shape, NaN or inf, or a sign not +1 / -1.
    """
def orientation_map_bake(uvs: numpy.typing.ArrayLike, tangents: numpy.typing.ArrayLike, normals: numpy.typing.ArrayLike, signs: numpy.typing.ArrayLike, triangles: numpy.typing.ArrayLike, width: typing.SupportsInt | typing.SupportsIndex, height: typing.SupportsInt | typing.SupportsIndex, *, margin: typing.SupportsInt | typing.SupportsIndex = 16, space: str = 'object', encoding: str = 'float', normal_map: numpy.typing.ArrayLike | None = None) -> tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.uint8], int]:
    """
    Bake a mesh's tangent frames into an orientation map (RGBA texels holding QTangents).
    
    A UV-space rasterizer: the texel in column i, row j (row 0 at v = 0, Blender's
    pixel order) is sampled at its centre ((i + 1/2) / width, (j + 1/2) / height).
    Inside a UV triangle (barycentrics >= 0; on a shared edge the later triangle
    wins) the corner tangents and normals are interpolated barycentrically, the
    sign is the majority of the triangle's corners, and the frame is encoded as
    qtangent_encode does (T made perpendicular to N) and stored as
    RGBA = (x, y, z, w) / 2 + 1/2 of q = [w, x, y, z]. Texels no triangle covers
    are filled from their neighbours for `margin` passes (each takes the first
    of its 8 neighbours, order -x, +x, -y, +y, then diagonals, filled in an earlier
    pass); the others hold the identity (0.5, 0.5, 0.5, 1.0). Triangles with zero
    UV area are skipped and counted. Runs on two threads without the GIL.
    
    Parameters
    ----------
    uvs : (c, 2) array_like
        Texture coordinates per face corner; texels outside [0, 1]^2 are not drawn.
    tangents : (c, 3) array_like
        Tangents per corner (any length; object space).
    normals : (c, 3) array_like
        Normals per corner (any length; object space).
    signs : (c,) array_like
        Bitangent signs per corner, each +1 or -1 (B = sign * cross(N, T)).
    triangles : (f, 3) array_like of integers
        Corner indices of each triangle (Blender's loop_triangles' loops).
    width, height : int
        Image size in texels, 1..16384 each.
    margin : int, optional, keyword-only
        Padding passes around the UV islands, 0..254 (default 16).
    space : str, optional, keyword-only
        'object' (default): the frame in the mesh's coordinates. 'tangent': the
        frame in the coordinates of the mesh's own (T, B, N), the identity unless
        a normal map perturbs it.
    encoding : str, optional, keyword-only
        'float' (default): (x, y, z, w) / 2 + 1/2 exactly (float or half
        images). 'rgba8': the qtangent_quantize 'rgba8' codes / 255 (8-bit
        images store exactly these), reordered to (x, y, z, w).
    normal_map : (h, w, 3 or 4) array_like, optional, keyword-only
        A tangent-space normal map (OpenGL, Y up), colours c in [0, 1] decoding
        to n = 2 c - 1, sampled bilinearly (repeat wrapping) at each texel's uv.
        It perturbs the normal: N' = normalize(n.x t + n.y b + n.z n0) with
        n0 = N / |N|, t = T made perpendicular to n0, b = sign * cross(n0, t); the
        tangent is then made perpendicular to N'.
    
    Returns
    -------
    pixels : (height, width, 4) float32
        RGBA texels as described.
    coverage : (height, width) uint8
        0 rasterized, k filled by margin pass k, ORIENTATION_MAP_EMPTY (255) left
        empty.
    zero_area_triangles : int
        How many triangles had zero UV area (nothing drawn for them).
    
    Raises
    ------
    ValueError
        Wrong shapes, NaN or inf, a sign not +1 / -1, a corner index out of range,
        an image size or margin out of range, an unknown space or encoding.
    """
def principal_axes(points: numpy.typing.ArrayLike, weights: numpy.typing.ArrayLike | None = None, *, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-06) -> PrincipalAxes:
    """
    Principal axes of a point cloud (orientation from its covariance).
    
    The covariance sum w (p - c)(p - c)^T / sum w about the weighted mean c is
    diagonalized (see diagonalize); columns of R(orientation) are the long, medium
    and short axes.
    
    An axis is undefined where its variance equals another's (within tol of the
    largest variance): any rotation within that plane fits the points as well, so
    the axis returned there is an arbitrary (deterministic, right-handed) choice,
    and `defined` says so. Collinear points (two points, an edge loop on a line):
    only the long axis is defined. Coplanar points: all three if the in-plane
    variances differ (the short axis is the plane's normal; box_size[2] is 0),
    only the short axis for a regular polygon. A cube's corners: none.
    
    Parameters
    ----------
    points : (n, 3) array_like
        Positions, n >= 2, not all at one position.
    weights : (n,) array_like, optional
        Non-negative weights with a positive sum; all ones when None. Points of
        zero weight count for the box only.
    tol : float, keyword-only
        Relative to the largest variance, in [0, 1) (default 1e-6): variances
        closer than tol * largest count as equal, smaller ones as zero.
    
    Returns
    -------
    PrincipalAxes
        center (3,), orientation (4,) [w, x, y, z], variances (3,) descending,
        box_center (3,) and box_size (3,): the box of all points in that frame;
        defined, a tuple of 3 bools (long, medium, short axis), and dimension
        (1 collinear, 2 coplanar, 3).
    
    Raises
    ------
    ValueError
        For a wrong shape, no points, a single point, all points (of positive
        weight) at one position (no axis is defined; the message says which),
        NaN or inf, negative weights, a zero weight sum or tol outside [0, 1).
    """
def qtangent_decode(q: numpy.typing.ArrayLike) -> tuple[numpy.float64 | numpy.typing.NDArray[numpy.float64], numpy.float64 | numpy.typing.NDArray[numpy.float64], numpy.float64 | numpy.typing.NDArray[numpy.float64]]:
    """
    Tangent frames of quaternion tangent frames (the inverse of qtangent_encode).
    
    Parameters
    ----------
    q : (..., 4) array_like
        QTangents [w, x, y, z], any non-zero length (normalized first).
    
    Returns
    -------
    tangents : (..., 3) float64
        T = column 0 of R(q), unit.
    normals : (..., 3) float64
        N = column 2 of R(q), unit, perpendicular to T.
    signs : (...) float64
        -1.0 where w < 0 (mirrored), else +1.0 (w = 0 and -0.0 read +1). The
        bitangent is signs * cross(normals, tangents).
    
    Raises
    ------
    ValueError
        A wrong shape, NaN or inf, or a zero quaternion, naming the index.
    """
def qtangent_dequantize(codes: numpy.typing.ArrayLike, format: str, signs: numpy.typing.ArrayLike | None = None) -> numpy.float64 | numpy.typing.NDArray[numpy.float64]:
    """
    Quaternion tangent frames from quantized codes (the inverse of qtangent_quantize).
    
    Parameters
    ----------
    codes : (..., 4) or (...) array_like of integers
        As qtangent_quantize returns for `format` (any integer dtype; values in
        the format's range).
    format : str
        'int16', 'rgba8' or 'smallest3_1010102'.
    signs : (...) array_like, required for 'smallest3_1010102' only
        The handedness the format does not store, each +1 or -1; broadcasts
        against codes. Refused for the other formats (they store it in w).
    
    Returns
    -------
    q : (..., 4) float64
        Unit quaternions [w, x, y, z]; for 'int16' and 'rgba8' sign(w) is the
        stored handedness; for 'smallest3_1010102' |w| >= QTANGENT_BIAS with the
        sign of `signs`, as qtangent_encode makes them.
    
    Raises
    ------
    ValueError
        An unknown format, non-integer codes, a code out of range, all-zero int16
        codes, signs missing (or given where not used), or a sign not +1 / -1.
    """
def qtangent_encode(tangents: numpy.typing.ArrayLike, normals: numpy.typing.ArrayLike, signs: numpy.typing.ArrayLike, return_degenerate: bool = False) -> numpy.typing.NDArray[numpy.float64] | tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.uint8]]:
    """
    Tangent frames as quaternion tangent frames (QTangents), handedness in the sign of w.
    
    T is made perpendicular to N (Gram-Schmidt); q is the unit quaternion whose
    rotation matrix has columns (T, N x T, N), which is (T, B, N) for a
    right-handed frame (B = sign * cross(N, T), Blender's and glTF's convention).
    Right-handed frames get w >= QTANGENT_BIAS (1/32767, one int16 step, so w never
    quantizes to 0); mirrored frames (sign -1) the same rotation with
    w <= -QTANGENT_BIAS. A rotation whose |w| is below the bias is moved to it,
    which turns the frame by at most 2 asin(QTANGENT_BIAS) = 6.1e-5 rad.
    
    Degenerate frames never give NaN: a zero normal becomes +Z [0, 0, 1]; a zero
    tangent, or one within 1e-6 rad of +-N, becomes a unit vector perpendicular to
    N ([1, 0, 0] for N = +Z). Which elements fell back is reported with
    return_degenerate=True.
    
    Parameters
    ----------
    tangents : (..., 3) array_like
        Tangents T, any non-zero length.
    normals : (..., 3) array_like
        Normals N, any non-zero length.
    signs : (...) array_like
        Bitangent signs, each exactly +1 or -1 (Blender's bitangent_sign, glTF's
        TANGENT.w). Leading shapes of the three broadcast.
    return_degenerate : bool, optional
        Also return the fallback mask (default False).
    
    Returns
    -------
    q : (..., 4) float64
        Unit quaternions [w, x, y, z], sign(w) = sign, |w| >= QTANGENT_BIAS.
    degenerate : (...) uint8, only with return_degenerate=True
        Bit set per frame: QTANGENT_FALLBACK_TANGENT (1) the tangent was replaced,
        QTANGENT_FALLBACK_NORMAL (2) the normal was replaced; 0 none.
    
    Raises
    ------
    ValueError
        A wrong shape, NaN or inf, or a sign other than +1 / -1, naming the
        argument and the index.
    """
def qtangent_quantize(q: numpy.typing.ArrayLike, format: str) -> numpy.typing.NDArray[numpy.integer]:
    """
    Quantize quaternion tangent frames into a compact format (round to nearest).
    
    Formats (error bounds and measurements: docs/qtangent.md):
    
    - 'int16': (..., 4) int16 [w, x, y, z], round(32767 c); keeps the sign of w.
    - 'rgba8': (..., 4) uint8 [w, x, y, z], round(255 (c / 2 + 1/2)) (an RGBA8
      texel); w >= QTANGENT_BIAS gives a w code >= 128, w <= -QTANGENT_BIAS <= 127,
      so the handedness survives.
    - 'smallest3_1010102': (...) uint32; bits 30-31 the index (0 w, 1 x, 2 y, 3 z)
      of the largest |component|, made positive (q or -q) and dropped; the other
      three in order, times sqrt(2), as 10-bit unorms round(1023 (s + 1) / 2) in
      bits 0-9, 10-19, 20-29. This format does NOT store the handedness (q and -q
      give the same code): keep the signs separately and pass them to
      qtangent_dequantize.
    
    Parameters
    ----------
    q : (..., 4) array_like
        Quaternions [w, x, y, z] (from qtangent_encode; normalized first).
    format : str
        'int16', 'rgba8' or 'smallest3_1010102'.
    
    Returns
    -------
    codes : (..., 4) int16, (..., 4) uint8 or (...) uint32
        As listed above.
    
    Raises
    ------
    ValueError
        An unknown format, a wrong shape, NaN or inf, or a zero quaternion.
    """
def quat_angle(a: numpy.typing.ArrayLike, b: numpy.typing.ArrayLike) -> numpy.float64 | numpy.typing.NDArray[numpy.float64]:
    """
    Angle of the rotation between a and b: the angle of a^-1 b, in [0, pi].
    
    Computed from the chord between the unit quaternions (same hemisphere):
    4 atan2(|a - b|, |a + b|), which keeps a small angle's relative precision; no
    acos. q and -q give the same answer.
    
    Parameters
    ----------
    a, b : (..., 4) array_like, [w, x, y, z]
        Normalized first; leading shapes broadcast.
    
    Returns
    -------
    angle : (...) ndarray of float64 (a numpy float64 for a single pair)
        Radians, in [0, pi].
    """
def quat_between(v0: numpy.typing.ArrayLike, v1: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Shortest-arc rotation taking direction v0 to direction v1.
    
    Angle from atan2(|u0 x u1|, u0 . u1); near antiparallel the axis is the cross
    product made exactly perpendicular to v0; exactly antiparallel gives a half
    turn about v0 x e, e the basis axis least aligned with v0.
    
    Parameters
    ----------
    v0, v1 : (..., 3) array_like
        Any non-zero length (normalized first; zero raises); leading shapes
        broadcast.
    
    Returns
    -------
    q : (..., 4) ndarray of float64, [w, x, y, z]
        Unit, with R v0/|v0| = v1/|v1| to rounding.
    """
def quat_conj(q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Conjugate [w, -x, -y, -z]: the inverse rotation of a unit quaternion.
    
    Parameters
    ----------
    q : (..., 4) array_like, [w, x, y, z]
    
    Returns
    -------
    q_conj : (..., 4) ndarray of float64, [w, x, y, z]
        Not normalized.
    """
def quat_continuity(q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Flip signs along a sequence so that neighbours have a non-negative dot product.
    
    Parameters
    ----------
    q : (..., N, 4) array_like, [w, x, y, z]
        Each sequence runs along axis -2 (leading axes are independent
        sequences). q[..., 0, :] is kept; values are not normalized.
    
    Returns
    -------
    q_continuous : (..., N, 4) ndarray of float64, [w, x, y, z]
        A new array (same rotations).
    """
def quat_exp(p: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Quaternion exponential: e^a (cos|u|, sin(|u|) u / |u|) for p = [a, u].
    
    A pure quaternion [0, u] gives the unit rotation by 2|u| about u. Series near
    |u| = 0.
    
    Parameters
    ----------
    p : (..., 4) array_like, [w, x, y, z]
        Real part at most 709 (beyond, exp overflows and raises).
    
    Returns
    -------
    exp_p : (..., 4) ndarray of float64, [w, x, y, z]
    """
def quat_from_axis_angle(axis: numpy.typing.ArrayLike, angle: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Rotation by angle (radians, right-hand rule) about axis.
    
    Parameters
    ----------
    axis : (..., 3) array_like
        Normalized first; zero length raises.
    angle : (...) array_like
        Radians; leading shapes broadcast with axis's.
    
    Returns
    -------
    q : (..., 4) ndarray of float64, [w, x, y, z]
        Unit.
    """
def quat_from_euler(angles: numpy.typing.ArrayLike, order: str = 'XYZ') -> numpy.typing.NDArray[numpy.float64]:
    """
    Quaternion of Euler angles, with exactly Blender's rotation orders.
    
    Matches mathutils.Euler(angles, order).to_quaternion() up to sign.
    
    Parameters
    ----------
    angles : (..., 3) array_like, [x, y, z]
        Radians: the angle about each axis, like mathutils.Euler, whatever the
        order.
    order : str
        'XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY' or 'ZYX', the axis applied first
        leftmost: 'XYZ' is R = Rz(z) Ry(y) Rx(x). Lower case names the same
        order ('zxy' is 'ZXY'; SciPy's lower-case, extrinsic 'zxy' is this
        rotation too); mixed case is refused.
    
    Returns
    -------
    q : (..., 4) ndarray of float64, [w, x, y, z]
        Unit.
    """
def quat_from_matrix(M: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Quaternion of a rotation matrix, robust for every rotation (Shepperd's method).
    
    Scale and slight non-orthogonality are removed: a matrix more than 1e-10 from
    orthonormal (max |M^T M - I|) is replaced by its nearest rotation (the
    orthonormal polar factor, which also strips uniform and non-uniform scale).
    
    Parameters
    ----------
    M : (..., 3, 3) or (..., 4, 4) array_like, row-major
        numpy / mathutils layout. A 4x4 must be affine (last row [0, 0, 0, 1]);
        its translation is ignored.
    
    Returns
    -------
    q : (..., 4) ndarray of float64, [w, x, y, z]
        Unit, w >= 0.
    
    Raises
    ------
    ValueError
        For a reflection (det < 0), a (nearly) singular matrix or a 4x4 that is
        not affine, naming the element.
    """
def quat_log(q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Quaternion logarithm: (ln|q|, atan2(|v|, w) v / |v|).
    
    For a unit q the result is [0, (angle / 2) axis]. A negative real q gives
    [ln|w|, pi, 0, 0]. quat_exp(quat_log(q)) == q to rounding.
    
    Parameters
    ----------
    q : (..., 4) array_like, [w, x, y, z]
        Any non-zero quaternion (not normalized, not canonicalized:
        log(-q) != log(q)).
    
    Returns
    -------
    log_q : (..., 4) ndarray of float64, [w, x, y, z]
    """
def quat_mul(a: numpy.typing.ArrayLike, b: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Hamilton product a * b (applies b first, then a).
    
    Parameters
    ----------
    a, b : (..., 4) array_like, [w, x, y, z]
        Quaternions; leading shapes broadcast.
    
    Returns
    -------
    ab : (..., 4) ndarray of float64, [w, x, y, z]
        Not normalized (it is plain algebra).
    """
def quat_nlerp(a: numpy.typing.ArrayLike, b: numpy.typing.ArrayLike, t: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Normalized linear interpolation on the short path: normalize((1 - t) a + t b').
    
    Parameters
    ----------
    a, b : (..., 4) array_like, [w, x, y, z]
        Normalized first; b' = +-b with a . b' >= 0.
    t : (...) array_like
        Interpolation parameters; shapes broadcast as in quat_slerp.
    
    Returns
    -------
    q : (..., 4) ndarray of float64, [w, x, y, z]
        Unit.
    """
def quat_rotate(q: numpy.typing.ArrayLike, v: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Rotate vectors: v' = R(q) v (active rotation, column vectors).
    
    Parameters
    ----------
    q : (..., 4) array_like, [w, x, y, z]
        Normalized first; a zero quaternion raises.
    v : (..., 3) array_like
        Vectors; leading shapes broadcast with q's.
    
    Returns
    -------
    v_rotated : (..., 3) ndarray of float64
    """
def quat_slerp(a: numpy.typing.ArrayLike, b: numpy.typing.ArrayLike, t: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Spherical linear interpolation on the short path.
    
    b is replaced by -b when a . b < 0. Exactly a at t = 0 and +-b (the short-path
    sign) at t = 1; t outside [0, 1] extrapolates. Stable for nearly equal and
    nearly opposite inputs (atan2 angle, series weights).
    
    Parameters
    ----------
    a, b : (..., 4) array_like, [w, x, y, z]
        Normalized first (zero raises).
    t : (...) array_like
        Interpolation parameters. All three leading shapes broadcast like numpy
        (the Batches rule in docs/conventions.md): for N pairs at M times pass
        a[:, None], b[:, None] and t of shape (M,) to get (N, M, 4).
    
    Returns
    -------
    q : (..., 4) ndarray of float64, [w, x, y, z]
        Unit.
    """
def screw_from_dq(dq: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.float64 | numpy.typing.NDArray[numpy.float64], numpy.float64 | numpy.typing.NDArray[numpy.float64]]:
    """
    Screw parameters of a rigid transform: rotate by angle about a line, slide along it.
    
    Computed from atan2(|v|, w) and the translation split along / across the axis
    (no division by sin or tan of a tiny angle). A pure translation (sin(angle/2)
    <= 1e-12) gives angle 0, point 0, axis t/|t| ([0, 0, 1] for the identity) and
    displacement |t|.
    
    Parameters
    ----------
    dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
        dq_normalize'd first and taken with real w >= 0.
    
    Returns
    -------
    axis : (..., 3) ndarray of float64
        Unit direction.
    point : (..., 3) ndarray of float64
        The point of the axis nearest the origin.
    angle : (...) ndarray of float64 (a numpy float64 for a single dq)
        Radians, in [0, pi].
    displacement : (...) ndarray of float64 (a numpy float64 for a single dq)
        Along axis.
    """
def spin_energy(inertia: numpy.typing.ArrayLike, q: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> numpy.float64 | numpy.typing.NDArray[numpy.float64]:
    """
    Kinetic energy of rotation, 1/2 omega . (R J R^T omega), in joules.
    
    Parameters
    ----------
    inertia : (..., 3) or (..., 3, 3) array_like
        Principal moments along the body axes, or the body-frame tensor (as in spin_integrate).
    q : (..., 4) array_like
        Body-to-world orientations [w, x, y, z], nonzero.
    omega : (..., 3) array_like
        World-frame angular velocities (rad/s).
    
    Returns
    -------
    energy : ndarray, shape (...)
        Broadcast over the leading shapes (a float for single inputs).
    """
def spin_integrate(inertia: numpy.typing.ArrayLike, q0: numpy.typing.ArrayLike, omega0: numpy.typing.ArrayLike, dt: typing.SupportsFloat | typing.SupportsIndex, steps: typing.SupportsInt | typing.SupportsIndex, method: str = 'rk4') -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Spin of free rigid bodies (no torque) from their inertia, over `steps` steps of `dt`.
    
    Conventions: q is the body-to-world rotation [w, x, y, z] (v_world = R(q) v_body);
    omega is the WORLD-frame angular velocity in rad/s (dq/dt = 1/2 (0, omega) q); the
    inertia is about the center of mass in body coordinates. Angular momentum
    L = R J R^T omega is conserved, and so is the kinetic energy 1/2 omega . L.
    
    Parameters
    ----------
    inertia : (..., 3) or (..., 3, 3) array_like
        Principal moments along the body axes (kg m^2, > 0, obeying the triangle
        inequality), or the symmetric body-frame inertia tensor (diagonalized here).
        An array whose last two dimensions are 3 x 3 is read as tensors.
    q0 : (..., 4) array_like
        Initial body-to-world orientations [w, x, y, z], nonzero (normalized here).
    omega0 : (..., 3) array_like
        Initial world-frame angular velocities (rad/s).
    dt : float
        Time step (s), finite.
    steps : int
        Number of steps, >= 1.
    method : {'rk4', 'euler', 'implicit', 'exact'}
        'euler': the talk's forward Euler, q += dt/2 (0, omega(q)) q with omega(q) =
        R I^-1 R^T L and L held fixed (|L| kept; the energy rises and the spin drifts
        toward the axis of least moment). 'rk4': classical Runge-Kutta on the same
        equation (energy drift O(dt^4)). 'implicit': a gyroscopic-implicit step as
        physics engines use (Bullet's: one Newton step on the body-frame Euler
        equation, then q <- exp(dt omega / 2) q; stable, loses energy). 'exact': the
        closed-form torque-free solution (Jacobi elliptic functions, Carlson's RJ),
        accurate to rounding for any dt.
    
    Returns
    -------
    q : ndarray, shape (..., steps + 1, 4)
        Orientations at t = 0, dt, ..., steps dt (row 0 is q0 / |q0|); consecutive
        rows on one hemisphere (dot >= 0).
    omega : ndarray, shape (..., steps + 1, 3)
        World-frame angular velocities at the same times.
    
    Raises
    ------
    ValueError
        Naming the argument: non-positive or triangle-violating moments, a
        non-symmetric tensor, NaN or inf anywhere, a zero quaternion, steps < 1, a
        non-finite dt, an unknown method, a wrong shape or leading shapes that do not
        broadcast.
    """
def spin_momentum(inertia: numpy.typing.ArrayLike, q: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> numpy.float64 | numpy.typing.NDArray[numpy.float64]:
    """
    World-frame angular momentum L = R J R^T omega (kg m^2 / s).
    
    Parameters
    ----------
    inertia : (..., 3) or (..., 3, 3) array_like
        Principal moments along the body axes, or the body-frame tensor (as in spin_integrate).
    q : (..., 4) array_like
        Body-to-world orientations [w, x, y, z], nonzero.
    omega : (..., 3) array_like
        World-frame angular velocities (rad/s).
    
    Returns
    -------
    L : ndarray, shape (..., 3)
        Broadcast over the leading shapes.
    """
def split_quads(corner_verts: typing.Annotated[numpy.typing.ArrayLike, numpy.int32], positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float32]) -> numpy.typing.NDArray[numpy.int32]:
    """
    The two triangles of each quad, split the way Blender tessellates quads.
    
    Each quad (v0, v1, v2, v3) gives (v0, v1, v2), (v0, v2, v3), or (v0, v1, v3),
    (v1, v2, v3) where the first split folds over: dot((v1 - v0) x (v2 - v0),
    (v3 - v0) x (v2 - v0)) > 0 in float32, Blender's own test
    (is_quad_flip_v3_first_third_fast), so the triangles are Blender's loop
    triangles. One pass at memory speed.
    
    Parameters
    ----------
    corner_verts : (4Q,) or (Q, 4) array_like of int32
        The quads' vertex indices, 4 per quad (e.g. Blender's '.corner_vert').
    positions : (V, 3) array_like of float32
        Vertex positions (float32 as Blender stores them; other types are cast).
    
    Returns
    -------
    triangles : (2Q, 3) ndarray of int32
        Each quad's two triangles together, in quad order.
    
    Raises
    ------
    ValueError
        For a wrong shape or a vertex index out of range (naming the corner).
    """
def subdivide(vertices: numpy.typing.ArrayLike, face_sizes: numpy.typing.ArrayLike, face_indices: numpy.typing.ArrayLike, level: typing.SupportsInt | typing.SupportsIndex, crease_edges: numpy.typing.ArrayLike | None = None, creases: numpy.typing.ArrayLike | None = None, limit: bool = False) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.int32]]:
    """
    Uniform Catmull-Clark subdivision (OpenSubdiv).
    
    Boundaries interpolate edges, like Blender's Subdivision Surface modifier with
    Boundary Smooth = All. Next to semi-sharp creases (0 < c < 1) the limit is
    taken past the level where they have decayed (refining internally to level
    ceil(10 c^2) + 1, as long as that stays within level 8 and 2^20 faces), and
    then matches the modifier at any level; past that budget, points next to those
    creases stay slightly off the surface. Two differences from the modifier: at a
    boundary corner that belongs to one face only, the modifier's limit point is
    off the surface by ~1e-3 of the mesh size (ours is on it), and vertex creases
    are not taken. Vertices are in OpenSubdiv's order (not Blender's): compare
    positions, not indices.
    
    Parameters
    ----------
    vertices : (n, 3) array_like
        Cage positions.
    face_sizes : (f,) array_like of int
        Corners per face (>= 3).
    face_indices : (sum(face_sizes),) array_like of int
        Vertex indices, faces in order (Blender's polygon loop layout).
    level : int
        0..8. 0 returns the cage's own faces, so every face must be a quad
        (ValueError otherwise; with limit its points are moved onto the limit
        surface).
    crease_edges : (c, 2) array_like of int, optional
        Vertex pairs of creased edges.
    creases : (c,) array_like, optional
        Their Blender crease values 0..1 (the "crease_edge" attribute; sharpness
        = 10 c^2 as in Blender).
    limit : bool
        Move the last level's vertices onto the limit surface (the modifier's Use
        Limit Surface, on by default): a watertight mesh whose vertices lie on the
        limit surface.
    
    Returns
    -------
    vertices : (m, 3) ndarray of float64
    quads : (q, 4) ndarray of int32
    
    Raises
    ------
    ValueError
        For bad topology or input.
    """
def swing_twist(q: numpy.typing.ArrayLike, axis: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Split q into swing * twist, twist a rotation about axis (applied first).
    
    twist = normalize([w, (v . a) a]) keeps the sign of q; swing turns about an
    axis perpendicular to `axis`. If q is a half turn about an axis perpendicular
    to `axis`, twist is the identity.
    
    Parameters
    ----------
    q : (..., 4) array_like, [w, x, y, z]
        Normalized first.
    axis : (..., 3) array_like
        Normalized first; leading shapes broadcast with q's.
    
    Returns
    -------
    swing : (..., 4) ndarray of float64, [w, x, y, z]
    twist : (..., 4) ndarray of float64, [w, x, y, z]
        q/|q| = swing * twist.
    """
def tangent_frame_lines(points: numpy.typing.ArrayLike, tangents: numpy.typing.ArrayLike, bitangent_signs: numpy.typing.ArrayLike, normals: numpy.typing.ArrayLike, size: numpy.typing.ArrayLike = 0.1, colors: numpy.typing.ArrayLike | None = None, left_colors: numpy.typing.ArrayLike | None = None, transform: numpy.typing.ArrayLike | None = None) -> tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.float32]]:
    """
    Tangent frames as line segments (Blender's MikkTSpace data).
    
    Per frame the segments along unit(tangent), sign * unit(cross(normal,
    tangent)) (Blender's bitangent) and unit(normal), each size long. Frames with
    sign < 0 (left-handed, mirrored UVs) are drawn in left_colors instead of
    colors.
    
    Parameters
    ----------
    points, tangents, normals : (..., 3) array_like
        All the same leading shape (e.g. per face corner from
        Mesh.calc_tangents()).
    bitangent_signs : (...) array_like
        The same leading shape.
    size : () or (...) array_like
        A scalar, or one per frame.
    colors : (3, 4) array_like, RGBA, optional
        Right-handed frames (default red, green, blue).
    left_colors : (3, 4) array_like, RGBA, optional
        Left-handed frames (default orange, cyan, pale blue).
    transform : (4, 4) array_like, optional
        An affine matrix (row-major, column vectors, e.g. an object's
        matrix_world) the frames are moved by first, in the same pass: points by
        it, tangents by its linear part L, normals by L's inverse transpose; a
        mirroring L (det < 0) negates the signs, so each bitangent keeps its
        direction.
    
    Returns
    -------
    positions : (6N, 3) ndarray of float32
    colors : (6N, 4) ndarray of float32
    
    Raises
    ------
    ValueError
        For a transform that is not (4, 4) or has a non-finite element.
    """
def transform_from_dq(dq: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Rotation and translation of a dual quaternion (dq_normalize'd first).
    
    Parameters
    ----------
    dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
    
    Returns
    -------
    q : (..., 4) ndarray of float64, [w, x, y, z]
        With the sign of the real part.
    t : (..., 3) ndarray of float64
    """
def triad_lines(matrices: numpy.typing.ArrayLike, size: numpy.typing.ArrayLike = 1.0, normalize: bool = True, colors: numpy.typing.ArrayLike | None = None) -> tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.float32]]:
    """
    Orientation triads as line segments, from 4x4 transforms.
    
    Per frame the segments origin->X, origin->Y, origin->Z.
    
    Parameters
    ----------
    matrices : (..., 4, 4) array_like, row-major
        Affine matrices (mathutils.Matrix layout): origin = column 3, local X/Y/Z
        = columns 0/1/2.
    size : () or (...) array_like
        A scalar, or one per matrix.
    normalize : bool
        True draws each axis size world units long; False draws size times the
        matrix's own (scaled) column.
    colors : (3, 4) array_like, RGBA, optional
        For X, Y, Z (default red, green, blue).
    
    Returns
    -------
    positions : (6N, 3) ndarray of float32
        N = number of matrices.
    colors : (6N, 4) ndarray of float32
    """
def triad_lines_from_quats(origins: numpy.typing.ArrayLike, quaternions: numpy.typing.ArrayLike, size: numpy.typing.ArrayLike = 1.0, colors: numpy.typing.ArrayLike | None = None) -> tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.float32]]:
    """
    Orientation triads as line segments, from positions and rotations.
    
    Parameters
    ----------
    origins : (..., 3) array_like
    quaternions : (..., 4) array_like, [w, x, y, z]
        Normalized here; the same leading shape as origins.
    size : () or (...) array_like
        World units: a scalar, or one per frame.
    colors : (3, 4) array_like, RGBA, optional
        For X, Y, Z (default red, green, blue).
    
    Returns
    -------
    positions : (6N, 3) ndarray of float32
        As triad_lines.
    colors : (6N, 4) ndarray of float32
    
    Raises
    ------
    ValueError
        Naming the element, for a zero quaternion.
    """
DEFAULT_AXIS_COLORS: numpy.ndarray
DEFAULT_LEFT_HANDED_COLORS: numpy.ndarray
MASS_KERNEL_ISA: str
OPENSUBDIV_VERSION: str
ORIENTATION_MAP_EMPTY: int = 255
QTANGENT_BIAS: float = 3.051850947599719e-05
QTANGENT_FALLBACK_NORMAL: int = 2
QTANGENT_FALLBACK_TANGENT: int = 1
