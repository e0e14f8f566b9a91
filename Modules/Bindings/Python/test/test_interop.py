"""DiffDRR's and DeepDRR's cameras (vesseldrr.interop): each tool's pixel geometry, re-built here
from its sources' formulas (DiffDRR 0.4.9 detector.py; DeepDRR 1.2.2 project_kernel.cu and
killeengeo core.py), lands on the same pixels as this toolkit's views, and the conversions
round-trip to 1e-9."""

import numpy as np
import pytest

import vesseldrr

RAS_FROM_LPS = np.diag([-1.0, -1.0, 1.0, 1.0])


def relative(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def project(P, points):
    h = P @ np.c_[points, np.ones(len(points))].T
    return (h[:2] / h[2]).T


def example_views():
    """C-arm views of both handednesses, and an off-centre principal point on a non-square grid."""
    carm = vesseldrr.carm_views([(30, 20), (-45, -10), (90, 0), (0, 0)], sid=1100, sod=750,
                                size=(200, 150), spacing=(0.5, 0.6))
    K, Rt = carm.intrinsics, carm.extrinsics
    K = K.copy()
    K[:, 0, 2] += 13.25
    K[:, 1, 2] -= 7.5
    shifted = vesseldrr.views_from_camera(K, Rt, (200, 150), (0.5, 0.6))
    # A camera-like view (u × v away from the source: the pinhole's image).
    mirror = np.diag([-1.0, 1.0, 1.0])
    Km = K[:1].copy()
    Km[0, 0, 2] = 199 - Km[0, 0, 2]
    Rtm = Rt[:1].copy()
    Rtm[0, :3, :] = mirror @ Rtm[0, :3, :]
    camera_like = vesseldrr.views_from_camera(Km, Rtm, (200, 150), (0.5, 0.6))
    return [carm, shifted, camera_like]


def diffdrr_pixel_centres(camera, orientation, rows, columns):
    """World (DiffDRR's frame) positions of the pixel centres, as DiffDRR's Detector places them."""
    H, W = camera["height"], camera["width"]
    t = -(np.arange(-H // 2, H // 2) + (0.5 if H % 2 == 0 else 1.0))
    s = -(np.arange(-W // 2, W // 2) + (0.5 if W % 2 == 0 else 1.0))
    if not camera["reverse_x_axis"]:
        s = -s
    reorient = {"AP": [[1, 0, 0], [0, 0, -1], [0, 1, 0]], "PA": [[1, 0, 0], [0, 0, 1], [0, 1, 0]], None: np.eye(3)}
    R = np.eye(4)
    R[:3, :3] = reorient[orientation]
    cam = np.c_[camera["delx"] * s[columns] + camera["x0"], camera["dely"] * t[rows] + camera["y0"],
                np.full(len(rows), camera["sdd"]), np.ones(len(rows))]
    return (camera["pose"] @ R @ cam.T).T[:, :3]


@pytest.mark.parametrize("orientation", ["AP", "PA", None])
@pytest.mark.parametrize("world", ["ras", "lps"])
def test_diffdrr_pixels_land_where_the_views_put_them(orientation, world):
    rng = np.random.default_rng(3)
    for views in example_views():
        W, H = views.detector_size
        for camera, P in zip(vesseldrr.diffdrr_camera(views, orientation=orientation, world=world), views.matrices):
            rotation = camera["pose"][:3, :3]
            assert np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-12)
            assert np.linalg.det(rotation) == pytest.approx(1.0)
            rows, columns = rng.integers(0, H, 50), rng.integers(0, W, 50)
            centres = diffdrr_pixel_centres(camera, orientation, rows, columns)
            if world == "ras":
                centres = centres @ RAS_FROM_LPS[:3, :3]  # its own inverse
            # A pixel centre, and any point on its ray from the source, projects onto that pixel.
            source = (camera["pose"] @ [0, 0, 0, 1])[:3]
            if world == "ras":
                source = RAS_FROM_LPS[:3, :3] @ source
            for point in (centres, source + 0.37 * (centres - source)):
                assert np.abs(project(P, point) - np.c_[columns, rows]).max() < 1e-9


def test_diffdrr_round_trip():
    for views in example_views():
        for orientation in ("AP", "PA", None):
            cameras = vesseldrr.diffdrr_camera(views, orientation=orientation)
            for camera, P in zip(cameras, views.matrices):
                back = vesseldrr.views_from_diffdrr(orientation=orientation, **camera)
                assert relative(back.matrices[0] / np.linalg.norm(back.matrices[0, 2, :3]), P) < 1e-9


def test_diffdrr_readme_pose():
    """DiffDRR's README example: rotations 0, translations (0, 850, 0), sdd 1020, 200 x 200 of 2 mm,
    an AP subject: the source is 850 mm anterior of the origin, the beam goes to the back."""
    pose = np.eye(4)
    pose[:3, 3] = [0, 850, 0]  # [R | R·t] with R = I
    views = vesseldrr.views_from_diffdrr(pose, sdd=1020, height=200, width=200, delx=2.0)
    source = views.sources[0]
    assert np.allclose(source, [0, -850, 0])  # LPS: anterior is −y
    P = views.matrices[0]
    # The origin projects to the centre of the grid, a point to the patient's left (LPS +x) to
    # the image's right (radiological), and a point up (LPS +z, superior) to the top.
    assert np.allclose(project(P, np.zeros((1, 3))), [[99.5, 99.5]])
    assert project(P, np.array([[10.0, 0, 0]]))[0, 0] > 99.5
    assert project(P, np.array([[0, 0, 10.0]]))[0, 1] < 99.5


def deepdrr_ray_points(camera, columns, rows, depth):
    """Points on DeepDRR's rays: pixel (u, v) is sampled at (u + 0.5, v + 0.5) through index_from_world."""
    K, E = camera["intrinsic"], camera["extrinsic"]
    directions = (np.linalg.inv(K) @ np.c_[columns + 0.5, rows + 0.5, np.ones(len(rows))].T).T
    cam = np.c_[directions * depth, np.ones(len(rows))]
    return (np.linalg.inv(E) @ cam.T).T[:, :3]


@pytest.mark.parametrize("world", ["ras", "lps"])
def test_deepdrr_pixels_land_where_the_views_put_them(world):
    rng = np.random.default_rng(5)
    for views in example_views():
        W, H = views.detector_size
        for camera, P in zip(vesseldrr.deepdrr_camera(views, world=world), views.matrices):
            assert np.allclose(camera["index_from_world"], camera["intrinsic"] @ camera["extrinsic"][:3])
            assert camera["source_to_detector_distance"] == pytest.approx(1100)
            rows, columns = rng.integers(0, H, 50), rng.integers(0, W, 50)
            points = deepdrr_ray_points(camera, columns, rows, rng.uniform(300, 1000, (50, 1)))
            if world == "ras":
                points = points @ RAS_FROM_LPS[:3, :3]
            assert np.abs(project(P, points) - np.c_[columns, rows]).max() < 1e-9


def test_deepdrr_round_trip_and_from_sizes():
    for views in example_views():
        cameras = vesseldrr.deepdrr_camera(views)
        back = vesseldrr.views_from_deepdrr(np.array([c["index_from_world"] for c in cameras]),
                                            views.detector_size, views.detector_spacing)
        assert relative(back.matrices, views.matrices) < 1e-9
    # CameraIntrinsicTransform.from_sizes puts the optical centre at (W/2, H/2), the centre of
    # the grid: a C-arm view's principal point.
    carm = vesseldrr.carm_views([(30, 20)], size=(200, 150), spacing=(0.5, 0.5))
    K = vesseldrr.deepdrr_camera(carm)[0]["intrinsic"]
    assert np.allclose(K, [[2400, 0, 100], [0, 2400, 75], [0, 0, 1]])


def test_conversions_refuse_bad_values():
    with pytest.raises(ValueError, match="orientation: expected 'AP', 'PA' or None"):
        vesseldrr.views_from_diffdrr(np.eye(4), sdd=1000, height=10, width=10, delx=1, orientation="LR")
    with pytest.raises(ValueError, match="world: expected 'ras' or 'lps'"):
        vesseldrr.deepdrr_camera(vesseldrr.carm_views([(0, 0)]), world="xyz")
    with pytest.raises(ValueError, match="pose: expected finite"):
        vesseldrr.views_from_diffdrr(np.full((4, 4), np.nan), sdd=1000, height=10, width=10, delx=1)
    with pytest.raises(ValueError, match="delx: expected a pixel size"):
        vesseldrr.views_from_diffdrr(np.eye(4), sdd=1000, height=10, width=10, delx=0)
    with pytest.raises(ValueError, match="index_from_world: expected finite"):
        vesseldrr.views_from_deepdrr(np.zeros((2, 4, 4)), (10, 10), 1.0)
