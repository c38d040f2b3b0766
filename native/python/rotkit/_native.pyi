"""
Rotation Toolkit native core. Quaternions are [w, x, y, z], dual quaternions [rw, rx, ry, rz, dw, dx, dy, dz], matrices row-major; see docs/conventions.md.
"""
from __future__ import annotations
import numpy
import numpy.typing
import typing
__all__: list[str] = ['OPENSUBDIV_VERSION', 'PrincipalAxes', 'axis_angle_from_quat', 'diagonalize', 'dq_apply', 'dq_blend', 'dq_conj', 'dq_from_matrix', 'dq_from_screw', 'dq_from_transform', 'dq_mul', 'dq_normalize', 'dq_pow', 'dq_sclerp', 'euler_from_quat', 'matrix_from_dq', 'matrix_from_quat', 'principal_axes', 'quat_angle', 'quat_between', 'quat_conj', 'quat_continuity', 'quat_exp', 'quat_from_axis_angle', 'quat_from_euler', 'quat_from_matrix', 'quat_log', 'quat_mul', 'quat_nlerp', 'quat_rotate', 'quat_slerp', 'screw_from_dq', 'subdivide', 'swing_twist', 'transform_from_dq']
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
    def orientation(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (4,) [w, x, y, z], w >= 0: R's columns are the long, medium and short axes
        """
    @property
    def variances(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) covariance eigenvalues along those axes, descending (length^2)
        """
def axis_angle_from_quat(q: typing.Any) -> tuple:
    """
    Axis and angle of q (normalized first; the w >= 0 representative).
    
    q: (..., 4) [w, x, y, z]. Returns (axis (..., 3) unit, angle (...) in [0, pi]),
    float64; angle = 2 atan2(|v|, |w|) (no acos). The identity gives axis [1, 0, 0]
    and angle 0 (like mathutils). Unlike mathutils the angle never exceeds pi.
    """
def diagonalize(S: typing.Any) -> tuple:
    """
    Diagonalize symmetric 3x3 matrices by Jacobi rotations accumulated in a quaternion.
    
    S: (..., 3, 3) row-major symmetric matrices (only (S + S^T)/2 is used).
    Returns (q, eigenvalues): q (..., 4) unit quaternions [w, x, y, z] with w >= 0, and
    eigenvalues (..., 3) sorted descending, such that S = R diag(eigenvalues) R^T with
    R = matrix_from_quat(q) a right-handed rotation whose columns are the eigenvectors.
    With repeated eigenvalues the axes of that eigenspace are arbitrary (orthonormal).
    Raises ValueError for a wrong shape, a non-real dtype, NaN or inf.
    """
def dq_apply(dq: typing.Any, points: typing.Any) -> typing.Any:
    """
    Transform points: p' = R p + t of dq_normalize(dq).
    
    dq: (..., 8); points: (..., 3); shapes broadcast (one dq for many points:
    dq of shape (8,) and points (N, 3)). Returns (..., 3) float64.
    """
def dq_blend(dqs: typing.Any, weights: typing.Any) -> typing.Any:
    """
    Dual-quaternion linear blending (DLB, Kavan et al. 2008).
    
    dqs: (..., K, 8); weights: (..., K); leading shapes broadcast, K must match.
    Each dq is scaled to a unit real part, its sign flipped if its real part has a
    negative dot with the pivot (the dq of largest weight, the first on ties), the
    weighted sum is taken and fully normalized (dq_normalize). Raises ValueError if
    the weights cancel to a zero real part. Returns (..., 8) float64, unit.
    """
def dq_conj(dq: typing.Any) -> typing.Any:
    """
    Quaternion conjugate of both parts, [r*, d*]: the inverse of a unit dq.
    
    dq: (..., 8). Returns (..., 8) float64.
    """
def dq_from_matrix(M: typing.Any) -> typing.Any:
    """
    Dual quaternion of a 4x4 rigid transform.
    
    M: (..., 4, 4) row-major, affine (last row [0, 0, 0, 1]), translation in the
    last column. Its 3x3 block goes through quat_from_matrix's rules (scale and
    shear removed by the nearest rotation; reflections and singular blocks raise).
    Returns (..., 8) float64, real w >= 0.
    """
def dq_from_screw(axis: typing.Any, point: typing.Any, angle: typing.Any, displacement: typing.Any) -> typing.Any:
    """
    Unit dual quaternion of a screw motion (inverse of screw_from_dq).
    
    axis: (..., 3) direction (normalized; zero raises); point: (..., 3) any point on
    the axis; angle: (...) radians; displacement: (...) along axis. Shapes
    broadcast. Returns (..., 8) float64.
    """
def dq_from_transform(q: typing.Any, t: typing.Any) -> typing.Any:
    """
    Unit dual quaternion of the rigid transform p -> R(q) p + t.
    
    q: (..., 4) [w, x, y, z], normalized first; t: (..., 3); shapes broadcast.
    Returns (..., 8) float64 [rw, rx, ry, rz, dw, dx, dy, dz], dual = 1/2 (0, t) q.
    """
def dq_mul(a: typing.Any, b: typing.Any) -> typing.Any:
    """
    Dual-quaternion product a * b (the transform b first, then a).
    
    a, b: (..., 8); shapes broadcast. Returns (..., 8) float64; not normalized.
    """
def dq_normalize(dq: typing.Any) -> typing.Any:
    """
    Unit dual quaternion: real part unit AND real . dual = 0.
    
    dq: (..., 8), real part non-zero. real / |real|; dual / |real| minus its
    component along the real part (dividing by the real norm alone leaves
    real . dual != 0, which is no rigid transform). Returns (..., 8) float64.
    """
def dq_pow(dq: typing.Any, t: typing.Any) -> typing.Any:
    """
    Power dq^t of a rigid transform: the same screw with angle and displacement times t.
    
    dq: (..., 8), dq_normalize'd and taken with real w >= 0 (the short way round);
    t: (...) scalars; shapes broadcast as in dq_sclerp. Closed form without the
    axis point, smooth as the angle goes to 0 (pure translation) and to pi.
    Returns (..., 8) float64, unit.
    """
def dq_sclerp(a: typing.Any, b: typing.Any, t: typing.Any) -> typing.Any:
    """
    Screw linear interpolation a (a* b)^t on the short path.
    
    a, b: (..., 8), dq_normalize'd first; t: (...) scalars. All three leading
    shapes broadcast like numpy (the Batches rule in docs/conventions.md): for N
    pairs at M times pass a[:, None], b[:, None] and t of shape (M,) -> (N, M, 8).
    b is replaced by -b when a.real . b.real < 0. Exactly a at t = 0 and +-b at
    t = 1; smooth as the relative angle goes to 0 and to pi. Returns (..., 8)
    float64, unit.
    """
def euler_from_quat(q: typing.Any, order: str = 'XYZ', compatible: typing.Any = None) -> typing.Any:
    """
    Euler angles [x, y, z] of q for a Blender rotation order.
    
    q: (..., 4) [w, x, y, z], normalized first; order as in quat_from_euler;
    compatible: None or (..., 3) previous Euler angles (broadcast with q). Like
    mathutils Quaternion.to_euler(order[, compatible]): without `compatible`, the
    solution with the smallest sum of |angles|; with it, each of the two solutions
    is wrapped by whole turns toward `compatible` and the closer one is returned
    (keeps F-curves free of 360-degree jumps). Returns (..., 3) float64 radians.
    """
def matrix_from_dq(dq: typing.Any) -> typing.Any:
    """
    4x4 rigid transform of a dual quaternion (dq_normalize'd first).
    
    dq: (..., 8). Returns (..., 4, 4) float64, row-major, translation in the last column.
    """
def matrix_from_quat(q: typing.Any, size: typing.SupportsInt | typing.SupportsIndex = 3) -> typing.Any:
    """
    Rotation matrix of q (normalized first; a zero quaternion raises).
    
    q: (..., 4) [w, x, y, z]; size: 3 or 4. Returns (..., 3, 3) or (..., 4, 4) float64,
    row-major; the 4x4 has zero translation. Columns are the rotated basis axes.
    """
def principal_axes(points: typing.Any, weights: typing.Any = None) -> PrincipalAxes:
    """
    Principal axes of a point cloud (orientation from its covariance).
    
    points: (n, 3) positions; weights: optional (n,) non-negative weights (sum > 0).
    The covariance sum w (p - c)(p - c)^T / sum w about the weighted mean c is
    diagonalized (see diagonalize); columns of R(orientation) are the long, medium
    and short axes. Returns PrincipalAxes with center (3,), orientation (4,)
    [w, x, y, z], variances (3,) descending, box_center (3,) and box_size (3,): the
    box of all points in that frame. Raises ValueError for a wrong shape, no
    points, NaN or inf, negative weights or a zero weight sum.
    """
def quat_angle(a: typing.Any, b: typing.Any) -> typing.Any:
    """
    Angle of the rotation between a and b: the angle of a^-1 b, in [0, pi].
    
    a, b: (..., 4) [w, x, y, z], normalized first; q and -q give the same answer.
    Computed as 2 atan2(|vec|, |w|) of a* b (exact near 0 and pi; no acos).
    Returns (...) float64.
    """
def quat_between(v0: typing.Any, v1: typing.Any) -> typing.Any:
    """
    Shortest-arc rotation taking direction v0 to direction v1.
    
    v0, v1: (..., 3), any non-zero length (normalized first; zero raises); leading
    shapes broadcast. Returns (..., 4) float64 [w, x, y, z], unit, with
    R v0/|v0| = v1/|v1| to rounding. Angle from atan2(|u0 x u1|, u0 . u1); near
    antiparallel the axis is the cross product made exactly perpendicular to v0;
    exactly antiparallel gives a half turn about v0 x e, e the basis axis least
    aligned with v0.
    """
def quat_conj(q: typing.Any) -> typing.Any:
    """
    Conjugate [w, -x, -y, -z]: the inverse rotation of a unit quaternion.
    
    q: (..., 4) [w, x, y, z]. Returns (..., 4) float64. Not normalized.
    """
def quat_continuity(q: typing.Any) -> typing.Any:
    """
    Flip signs along a sequence so that neighbours have a non-negative dot product.
    
    q: (..., N, 4) [w, x, y, z]; each sequence runs along axis -2 (leading axes are
    independent sequences). q[..., 0, :] is kept; values are not normalized.
    Returns a new (..., N, 4) float64 array (same rotations).
    """
def quat_exp(p: typing.Any) -> typing.Any:
    """
    Quaternion exponential: e^a (cos|u|, sin(|u|) u / |u|) for p = [a, u].
    
    p: (..., 4) [w, x, y, z] (a pure quaternion [0, u] gives the unit rotation by
    2|u| about u). Series near |u| = 0. Returns (..., 4) float64.
    """
def quat_from_axis_angle(axis: typing.Any, angle: typing.Any) -> typing.Any:
    """
    Rotation by angle (radians, right-hand rule) about axis.
    
    axis: (..., 3), normalized first (zero length raises); angle: (...) radians.
    Leading shapes broadcast. Returns (..., 4) float64 [w, x, y, z], unit.
    """
def quat_from_euler(angles: typing.Any, order: str = 'XYZ') -> typing.Any:
    """
    Quaternion of Euler angles, with exactly Blender's rotation orders.
    
    angles: (..., 3) radians, always [x, y, z] (the angle about each axis, like
    mathutils.Euler, whatever the order); order: 'XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY'
    or 'ZYX', the axis applied first leftmost: 'XYZ' is R = Rz(z) Ry(y) Rx(x).
    Returns (..., 4) float64 [w, x, y, z], unit (matches
    mathutils.Euler(angles, order).to_quaternion() up to sign).
    """
def quat_from_matrix(M: typing.Any) -> typing.Any:
    """
    Quaternion of a rotation matrix, robust for every rotation (Shepperd's method).
    
    M: (..., 3, 3) or (..., 4, 4) row-major (numpy / mathutils layout). A 4x4 must be
    affine (last row [0, 0, 0, 1]); its translation is ignored. Scale and slight
    non-orthogonality are removed: a matrix more than 1e-10 from orthonormal
    (max |M^T M - I|) is replaced by its nearest rotation (the orthonormal polar
    factor, which also strips uniform and non-uniform scale). Raises ValueError for
    a reflection (det < 0) or a (nearly) singular matrix. Returns (..., 4) float64
    [w, x, y, z], unit, w >= 0.
    """
def quat_log(q: typing.Any) -> typing.Any:
    """
    Quaternion logarithm: (ln|q|, atan2(|v|, w) v / |v|).
    
    q: (..., 4) [w, x, y, z], any non-zero quaternion (not normalized, not
    canonicalized: log(-q) != log(q)). For a unit q the result is
    [0, (angle / 2) axis]. A negative real q gives [ln|w|, pi, 0, 0].
    Returns (..., 4) float64; quat_exp(quat_log(q)) == q to rounding.
    """
def quat_mul(a: typing.Any, b: typing.Any) -> typing.Any:
    """
    Hamilton product a * b (applies b first, then a).
    
    a, b: (..., 4) quaternions [w, x, y, z]; leading shapes broadcast.
    Returns (..., 4) float64. Not normalized (it is plain algebra).
    """
def quat_nlerp(a: typing.Any, b: typing.Any, t: typing.Any) -> typing.Any:
    """
    Normalized linear interpolation on the short path: normalize((1 - t) a + t b').
    
    a, b: (..., 4) [w, x, y, z], normalized first; b' = +-b with a . b' >= 0;
    t: (...) scalars; shapes broadcast as in quat_slerp. Returns (..., 4) float64.
    """
def quat_rotate(q: typing.Any, v: typing.Any) -> typing.Any:
    """
    Rotate vectors: v' = R(q) v (active rotation, column vectors).
    
    q: (..., 4) [w, x, y, z], normalized first (a zero quaternion raises);
    v: (..., 3). Leading shapes broadcast. Returns (..., 3) float64.
    """
def quat_slerp(a: typing.Any, b: typing.Any, t: typing.Any) -> typing.Any:
    """
    Spherical linear interpolation on the short path.
    
    a, b: (..., 4) [w, x, y, z], normalized first (zero raises); t: (...) scalars.
    All three leading shapes broadcast like numpy (the Batches rule in
    docs/conventions.md): for N pairs at M times pass a[:, None], b[:, None] and
    t of shape (M,) to get (N, M, 4). b is replaced by -b when a . b < 0. Exactly a
    at t = 0 and +-b (the short-path sign) at t = 1; t outside [0, 1] extrapolates.
    Stable for nearly equal and nearly opposite inputs (atan2 angle, series
    weights). Returns (..., 4) float64, unit.
    """
def screw_from_dq(dq: typing.Any) -> tuple:
    """
    Screw parameters of a rigid transform: rotate by angle about a line, slide along it.
    
    dq: (..., 8), dq_normalize'd first and taken with real w >= 0. Returns
    (axis (..., 3) unit direction, point (..., 3) the point of the axis nearest the
    origin, angle (...) in [0, pi], displacement (...) along axis), float64.
    Computed from atan2(|v|, w) and the translation split along / across the axis
    (no division by sin or tan of a tiny angle). A pure translation (sin(angle/2)
    <= 1e-12) gives angle 0, point 0, axis t/|t| ([0, 0, 1] for the identity) and
    displacement |t|.
    """
def subdivide(vertices: typing.Any, face_sizes: typing.Any, face_indices: typing.Any, level: typing.SupportsInt | typing.SupportsIndex) -> tuple:
    """
    Uniform Catmull-Clark subdivision (OpenSubdiv).
    
    vertices: (n, 3) cage positions; face_sizes: (f,) corners per face (>= 3);
    face_indices: (sum(face_sizes),) vertex indices, faces in order (Blender's
    polygon loop layout); level: 0..8. Boundaries interpolate edges, like Blender's
    Subdivision Surface modifier with Boundary Smooth = All. Returns (vertices (m, 3)
    float64, quads (q, 4) int32). Raises ValueError for bad topology or input.
    """
def swing_twist(q: typing.Any, axis: typing.Any) -> tuple:
    """
    Split q into swing * twist, twist a rotation about axis (applied first).
    
    q: (..., 4) [w, x, y, z], normalized first; axis: (..., 3), normalized first.
    Returns (swing (..., 4), twist (..., 4)) float64 with q/|q| = swing * twist;
    twist = normalize([w, (v . a) a]) keeps the sign of q, swing turns about an
    axis perpendicular to `axis`. If q is a half turn about an axis perpendicular
    to `axis`, twist is the identity.
    """
def transform_from_dq(dq: typing.Any) -> tuple:
    """
    Rotation and translation of a dual quaternion (dq_normalize'd first).
    
    dq: (..., 8) [rw, rx, ry, rz, dw, dx, dy, dz]. Returns (q (..., 4) [w, x, y, z]
    with the sign of the real part, t (..., 3)), float64.
    """
OPENSUBDIV_VERSION: str = 'v3_5_0'
