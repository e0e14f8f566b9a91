"""Views to and from the camera conventions of DiffDRR and DeepDRR.

Both tools describe a view as a pinhole camera in a world frame of their own, with their own pixel
conventions; these functions convert exactly, through the 3x4 matrix that every description shares
(Documentation/Geometry-conversions.md, "DiffDRR" and "DeepDRR", with the derivations and a worked
example). The conventions were read from the tools' sources: DiffDRR 0.4.9 (diffdrr/detector.py,
pose.py, data.py) and DeepDRR 1.2.2 with killeengeo 0.0.5 (core.py, projector/project_kernel.cu).

World frames. VesselDRR's world is LPS patient coordinates in mm. DiffDRR and DeepDRR work in the
frame of the volume they read, usually RAS (NIfTI, torchio): ``world="ras"`` (the default) converts,
``world="lps"`` takes their world to be VesselDRR's. A tree and a volume must of course share the
patient frame (DiffDRR's ``center_volume=True`` moves the volume's centre to the origin: place the
tree in that frame too).

Handedness. A VesselDRR image is the radiograph as read, from the detector's side; a pinhole
camera at the source sees its mirror. DiffDRR renders either (``reverse_x_axis``), so
``diffdrr_camera`` picks the flag that makes the pose a proper rotation. DeepDRR's camera is always
the pinhole's, so ``deepdrr_camera`` gives an extrinsic whose rotation is a reflection for such
views; DeepDRR projects through ``index_from_world`` and renders it as it is.
"""

import numpy as _np

from ._vesseldrr import views_from_matrices as _views_from_matrices

__all__ = ["diffdrr_camera", "views_from_diffdrr", "deepdrr_camera", "views_from_deepdrr"]

# DiffDRR's reorientation of the camera frame (data.py, read(orientation=...)).
_DIFFDRR_ORIENTATION = {
    "AP": _np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]]),
    "PA": _np.array([[1.0, 0, 0], [0, 0, 1], [0, 1, 0]]),
    None: _np.eye(3),
}

# DeepDRR samples pixel (u, v) at u + 0.5, v + 0.5; VesselDRR's pixel centres are at integers.
_DEEPDRR_HALF_PIXEL = _np.array([[1.0, 0, -0.5], [0, 1, -0.5], [0, 0, 1]])


def _world(world):
    """The 4x4 map from VesselDRR's LPS points to the peer's world (its own inverse)."""
    if world == "ras":
        return _np.diag([-1.0, -1.0, 1.0, 1.0])
    if world == "lps":
        return _np.eye(4)
    raise ValueError(f"world: expected 'ras' or 'lps', got {world!r}")


def _orientation(orientation):
    if orientation not in _DIFFDRR_ORIENTATION:
        raise ValueError(f"orientation: expected 'AP', 'PA' or None (DiffDRR's read()), got {orientation!r}")
    reorient = _np.eye(4)
    reorient[:3, :3] = _DIFFDRR_ORIENTATION[orientation]
    return reorient


def _homogeneous(rotation, translation):
    m = _np.eye(4)
    m[:3, :3] = rotation
    m[:3, 3] = translation
    return m


def _stack(array, shape, name):
    a = _np.asarray(array, dtype=float)
    if a.shape == shape:
        a = a[None]
    if a.ndim != len(shape) + 1 or a.shape[1:] != shape or not _np.all(_np.isfinite(a)):
        raise ValueError(f"{name}: expected finite ({', '.join(['n'] + [str(s) for s in shape])}) values, got shape {a.shape}")
    return a


def _per_view(value, n, name):
    a = _np.broadcast_to(_np.asarray(value, dtype=float), (n,))
    if not _np.all(_np.isfinite(a)):
        raise ValueError(f"{name}: expected finite numbers, got {value!r}")
    return a


def _cameras(views):
    """Each view's K·[R | t] with positive focal lengths and positive depth in front of the source:
    Views.intrinsics and .extrinsics as they are for a radiograph (R a reflection), and for a view
    whose u × v faces away from the source (f < 0 there) K·diag(1, 1, −1) and diag(1, 1, −1)·[R | t]
    up to the sign of the whole matrix (R a rotation)."""
    for k, e in zip(views.intrinsics, views.extrinsics):
        if k[0, 0] < 0:
            k = k.copy()
            k[0, 0], k[1, 1] = -k[0, 0], -k[1, 1]
            e = e.copy()
            e[2] = -e[2]
        yield k, e


def diffdrr_camera(views, orientation="AP", world="ras"):
    """DiffDRR's description of each view: a list of dicts, one per view, with the keywords of
    ``DRR(subject, sdd=, height=, width=, delx=, dely=, x0=, y0=, reverse_x_axis=)`` and ``pose``, the
    4x4 camera-to-world matrix for ``RigidTransform(pose)`` (its rotation is proper). ``orientation``
    is the one the subject was read with (``read(..., orientation=...)``: "AP", "PA" or None)."""
    to_peer = _world(world)
    reorient = _orientation(orientation)
    columns, rows = views.detector_size
    delx, dely = views.detector_spacing
    cameras = []
    for k, e in _cameras(views):
        # Extrinsic in the peer's world: camera = R·x + t with x = W·y.
        peer = e @ to_peer
        rotation = peer[:3, :3]
        # DiffDRR's pixel grid maps camera x, y to columns, rows with the signs D; the pose is a
        # rotation when det D = det R · det(reorientation).
        reverse = _np.linalg.det(rotation) * _np.linalg.det(reorient[:3, :3]) > 0
        flip = _np.diag([-1.0, -1.0, 1.0, 1.0]) if reverse else _np.diag([1.0, -1.0, 1.0, 1.0])
        world_from_camera = _np.linalg.inv(flip @ peer)
        fx, fy, cx, cy = k[0, 0], k[1, 1], k[0, 2], k[1, 2]
        sdd = fx * delx
        if not _np.isclose(sdd, fy * dely, rtol=1e-9, atol=0):
            raise ValueError(f"views: f/s_u·s_u = {sdd} mm differs from f/s_v·s_v = {fy * dely} mm")
        x0 = delx * (cx - (columns - 1) / 2) if reverse else delx * ((columns - 1) / 2 - cx)
        y0 = dely * (cy - (rows - 1) / 2)
        cameras.append(
            {
                "sdd": float(sdd),
                "height": int(rows),
                "width": int(columns),
                "delx": float(delx),
                "dely": float(dely),
                "x0": float(x0),
                "y0": float(y0),
                "reverse_x_axis": bool(reverse),
                "pose": world_from_camera @ _np.linalg.inv(reorient),
            }
        )
    return cameras


def views_from_diffdrr(pose, sdd, height, width, delx, dely=None, x0=0.0, y0=0.0, reverse_x_axis=True,
                       orientation="AP", world="ras"):
    """Views from DiffDRR's detector keywords and poses: ``pose`` (n, 4, 4) or (4, 4), the
    camera-to-world matrices of ``RigidTransform`` (``convert(rotations, translations)`` gives
    [R | R·t]); sdd, x0 and y0 one number or one per view; ``orientation`` as the subject was read.
    The image DiffDRR renders (rows, columns) is then this toolkit's image of the same views."""
    poses = _stack(pose, (4, 4), "pose")
    n = len(poses)
    dely = delx if dely is None else dely
    sdd, x0, y0 = (_per_view(v, n, name) for v, name in ((sdd, "sdd"), (x0, "x0"), (y0, "y0")))
    for value, name in ((height, "height"), (width, "width")):
        if int(value) != value or value < 1:
            raise ValueError(f"{name}: expected a whole number of pixels, got {value!r}")
    for value, name in ((delx, "delx"), (dely, "dely")):
        if not value > 0:
            raise ValueError(f"{name}: expected a pixel size in mm > 0, got {value!r}")
    sign = -1.0 if reverse_x_axis else 1.0
    reorient = _orientation(orientation)
    to_peer = _world(world)
    matrices = []
    for i in range(n):
        # detector.py: pixel (row r, column c) lies at (delx·s_c + x0, dely·t_r + y0, sdd) in the
        # camera frame, s_c = sign·(c − (W−1)/2), t_r = (H−1)/2 − r; world = pose·reorientation·camera.
        intrinsic = _np.array(
            [
                [sign * sdd[i] / delx, 0, (width - 1) / 2 - sign * x0[i] / delx],
                [0, -sdd[i] / dely, (height - 1) / 2 + y0[i] / dely],
                [0, 0, 1],
            ]
        )
        camera_from_world = _np.linalg.inv(poses[i] @ reorient)
        matrices.append(intrinsic @ camera_from_world[:3] @ to_peer)
    return _views_from_matrices(_np.array(matrices), size=(int(width), int(height)), spacing=(delx, dely))


def deepdrr_camera(views, world="ras"):
    """DeepDRR's description of each view: a list of dicts with ``intrinsic`` (3x3, for
    ``geo.CameraIntrinsicTransform(intrinsic, sensor_height=, sensor_width=)``), ``extrinsic``
    (4x4 camera3d_from_world, for ``geo.FrameTransform``), ``sensor_width``, ``sensor_height``,
    ``pixel_size`` (columns, rows) in mm, ``source_to_detector_distance`` and ``index_from_world``
    (3x4, DeepDRR's ``CameraProjection.index_from_world``)."""
    to_peer = _world(world)
    columns, rows = views.detector_size
    spacing = views.detector_spacing
    cameras = []
    for k, e in _cameras(views):
        intrinsic = _np.linalg.inv(_DEEPDRR_HALF_PIXEL) @ k
        extrinsic = e @ to_peer
        cameras.append(
            {
                "intrinsic": intrinsic,
                "extrinsic": extrinsic,
                "sensor_width": int(columns),
                "sensor_height": int(rows),
                "pixel_size": (float(spacing[0]), float(spacing[1])),
                "source_to_detector_distance": float(k[0, 0] * spacing[0]),
                "index_from_world": intrinsic @ extrinsic[:3],
            }
        )
    return cameras


def views_from_deepdrr(index_from_world, sensor_size, pixel_size, world="ras"):
    """Views from DeepDRR's ``CameraProjection.index_from_world`` matrices ((n, 3, 4) or (3, 4);
    for a ``MobileCArm``, ``device.get_camera_projection().index_from_world``), on a sensor of
    ``sensor_size`` (width, height) pixels of ``pixel_size`` mm (one number or (columns, rows))."""
    projections = _stack(index_from_world, (3, 4), "index_from_world")
    spacing = _np.broadcast_to(_np.asarray(pixel_size, dtype=float), (2,))
    matrices = _np.array([_DEEPDRR_HALF_PIXEL @ p @ _world(world) for p in projections])
    return _views_from_matrices(matrices, size=tuple(int(s) for s in sensor_size), spacing=tuple(spacing))
