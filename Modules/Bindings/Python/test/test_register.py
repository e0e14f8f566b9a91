"""vesseldrr.register: the pose of a tree from angiogram frames, as vdrr-register finds it."""

import json

import numpy as np
import pytest

import vesseldrr
from conftest import read_png


def _start_pose(source_dir):
    return np.array(json.loads((source_dir / "Data/Registration/lca-start.pose.json").read_text())["matrix"])


def test_the_bundled_frames_bring_the_offset_tree_back(source_dir):
    # Data/Angiograms/lca-*.png are the frames of this tree in these views (Data/Angiograms/README.md).
    scene = vesseldrr.generate_tree("lca", 1)
    views = vesseldrr.read_views(source_dir / "Data/Views/lca-clinical.views.json")
    frames = [read_png(source_dir / "Data/Angiograms/lca-rao28-cau18.png"),
              read_png(source_dir / "Data/Angiograms/lca-lao42-cau42.png")]
    result = vesseldrr.register(scene, views, frames, initial=_start_pose(source_dir))
    # The answer is the identity: the frames were rendered with the tree as generated.
    assert np.abs(result["matrix"][:3, :3] - np.eye(3)).max() < 0.02
    assert np.abs(result["matrix"][:3, 3]).max() < 1.0
    assert result["pose"]["format"] == "vesseldrr-pose/1"
    assert result["report"]["final_value"] < result["report"]["initial_value"]
    assert result["seconds"] > 0
    assert result["report"]["image"]["renders"] > 0
    # The moved scene is the scene moved by the matrix.
    moved = scene.transformed(result["matrix"])
    assert np.allclose(result["scene"].centre(), moved.centre())


def test_a_moved_scene_moves_its_centre_as_the_matrix_says():
    scene = vesseldrr.generate_tree("rca", 2)
    turn = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    matrix = np.eye(4)
    matrix[:3, :3] = 1.5 * turn
    matrix[:3, 3] = [3.0, -4.0, 5.0]
    # A quarter turn about z maps the bounding box onto the moved tree's box, so its centre moves
    # with the matrix; to a micrometre, as the walls' bounds come from sections sliced at a fixed
    # length, and the scaled tree is sliced into more of them.
    expected = 1.5 * turn @ np.array(scene.centre()) + matrix[:3, 3]
    assert np.allclose(scene.transformed(matrix).centre(), expected, atol=1e-3)
    with pytest.raises(ValueError, match="similarity"):
        scene.transformed(np.diag([1.0, 2.0, 1.0, 1.0]))


def test_frames_that_do_not_fit_the_views_are_refused(source_dir):
    scene = vesseldrr.generate_tree("lca", 1)
    views = vesseldrr.read_views(source_dir / "Data/Views/lca-clinical.views.json")
    frame = read_png(source_dir / "Data/Angiograms/lca-rao28-cau18.png")
    with pytest.raises(vesseldrr.InputError, match="1 frames for 2 views"):
        vesseldrr.register(scene, views, [frame])
    with pytest.raises(vesseldrr.InputError, match=r"images\[1\]: image size: 256x256 does not match view"):
        vesseldrr.register(scene, views, [frame, frame[::2, ::2].copy()])
    with pytest.raises(vesseldrr.InputError, match=r"images\[0\]: dtype: expected uint8 or uint16"):
        vesseldrr.register(scene, views, [frame.astype(np.float32), frame])
    far = np.eye(4)
    far[0, 3] = 5000.0
    with pytest.raises(vesseldrr.InputError, match="scene: pose: no view sees any point"):
        vesseldrr.register(scene, views, [frame, frame], initial=far)


def test_options_out_of_range_are_refused_before_any_work(source_dir):
    scene = vesseldrr.generate_tree("lca", 1)
    views = vesseldrr.read_views(source_dir / "Data/Views/lca-clinical.views.json")
    frame = read_png(source_dir / "Data/Angiograms/lca-rao28-cau18.png")
    shear = np.eye(4)
    shear[0, 1] = 0.2
    with pytest.raises(vesseldrr.InputError, match="initial: the transform is not a rotation"):
        vesseldrr.register(scene, views, [frame, frame], initial=shear)
    with pytest.raises(vesseldrr.InputError, match="search_mm: expected a search range in"):
        vesseldrr.register(scene, views, [frame, frame], search_mm=float("inf"))
    with pytest.raises(vesseldrr.InputError, match="point_step_mm"):
        vesseldrr.register(scene, views, [frame, frame], point_step=0.0)
    with pytest.raises(vesseldrr.InputError, match=r"image_iterations: expected a count in \[0, 1000\]"):
        vesseldrr.register(scene, views, [frame, frame], image_iterations=1001)
    with pytest.raises(ValueError, match="image_iterations: expected a count >= 0, got -1"):
        vesseldrr.register(scene, views, [frame, frame], image_iterations=-1)


def test_the_image_stage_can_be_left_out(source_dir):
    scene = vesseldrr.generate_tree("lca", 1)
    views = vesseldrr.read_views(source_dir / "Data/Views/lca-clinical.views.json")
    frames = [read_png(source_dir / "Data/Angiograms/lca-rao28-cau18.png"),
              read_png(source_dir / "Data/Angiograms/lca-lao42-cau42.png")]
    result = vesseldrr.register(scene, views, frames, initial=_start_pose(source_dir), image_iterations=0)
    assert result["report"]["image"] is None
    assert np.abs(result["matrix"][:3, 3]).max() < 1.0
