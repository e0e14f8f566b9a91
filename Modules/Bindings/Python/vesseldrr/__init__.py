"""VesselDRR: digitally reconstructed radiographs of vessel trees, exactly known geometry.

The C++ library through NumPy: scenes (read_scene, generate_tree, scene_from_centrelines), views
(read_views, carm_views, views_from_matrices, views_from_camera, and the DiffDRR and DeepDRR
conventions in vesseldrr.interop), render(), angiogram(), the datasets, and register() (the
pose of a tree from angiogram frames). Errors raise
InputError (a ValueError) for bad files and values, ValueError for other refusals, with the same
one-line messages as the command-line applications.

    import vesseldrr
    scene = vesseldrr.read_scene("Data/Scenes/lca.scene.json")
    views = vesseldrr.carm_views([(30, 20), (-30, -20)], size=(512, 512), spacing=(0.4, 0.4))
    p = vesseldrr.render(scene, views)["line_integrals"]   # float32, (views, rows, columns)
"""

import json as _json

from ._vesseldrr import (  # noqa: F401  (the module's public names)
    Dataset,
    InputError,
    Scene,
    _angiogram,
    _register,
    Views,
    carm_views,
    generate_tree,
    read_scene,
    read_views,
    render,
    scene_from_centrelines,
    views_from_camera,
    views_from_matrices,
    views_from_xa,
)
from .interop import deepdrr_camera, diffdrr_camera, views_from_deepdrr, views_from_diffdrr  # noqa: F401

__all__ = [
    "Dataset",
    "InputError",
    "iterate_dataset",
    "angiogram",
    "Scene",
    "Views",
    "carm_views",
    "deepdrr_camera",
    "diffdrr_camera",
    "generate_tree",
    "read_scene",
    "read_views",
    "register",
    "render",
    "scene_from_centrelines",
    "views_from_camera",
    "views_from_deepdrr",
    "views_from_diffdrr",
    "views_from_matrices",
    "views_from_xa",
]


def angiogram(scene, views, settings=None):
    """Synthetic X-ray angiograms of `scene` from `views`, as vdrr-angiogram makes them.

    `settings` is a dict with the keys of vdrr-angiogram's settings.json (for example
    {"kvp": 70, "frames": 10, "frame_rate": 15, "seed": 3}); missing keys take their defaults.
    Returns a dict of arrays shaped (frames, views, rows, columns), one frame for a still:
    'images' (uint8, or uint16 with display_bits 16), 'iodine' (g/cm2), and with labels (the
    default) 'mask' (uint8, 255 on vessels and devices), 'labels' (uint16, cylinder index + 1),
    'depth' (mm from the source); 'centrelines' (per frame and view, the -centrelines.json
    content); 'times', 'contractions', per view 'photons_per_pixel' and 'window', and the
    'settings' used, complete.
    """
    return _angiogram(scene, views, "" if settings is None else _json.dumps(settings))


def register(scene, views, images, *, scale=False, initial=None, search_mm=24.0, point_step=1.0,
             image_iterations=20):
    """The pose of `scene` that lays its centrelines onto the vessels of `images`, as vdrr-register finds it.

    `images` holds one 2-D uint8 or uint16 frame per view of `views`, in order, each the size of the
    views' detector (angiogram()["images"][0][v] is one). `initial` (a 4x4 array) is the pose to
    start from, applied to the scene first; `scale` also finds an isotropic scale; `search_mm` is
    the translation searched exhaustively at the coarsest level (0: none); `point_step` the
    centreline point spacing (mm); `image_iterations` the sweeps of the last stage, the tree
    rendered against the frames (0: none). Returns a dict: 'matrix' (4x4, x -> matrix @ x takes the scene
    as given to where the frames see it), 'scene' (the scene moved by it), 'pose' and 'report'
    (dicts, as pose.json and report.json), 'seconds'.
    """
    if isinstance(image_iterations, bool) or int(image_iterations) != image_iterations or image_iterations < 0:
        raise ValueError(f"image_iterations: expected a count >= 0, got {image_iterations!r}")
    result = _register(scene, views, list(images), scale, initial, float(search_mm), float(point_step),
                       int(image_iterations))
    result["pose"] = _json.loads(result["pose"])
    result["report"] = _json.loads(result["report"])
    return result


def iterate_dataset(manifest, worker=0, workers=1):
    """Yield the images of a dataset manifest (vdrr-dataset's) as they are rendered, tree by tree.

    Worker `worker` of `workers` takes the trees t with t % workers == worker; every image's seeds
    depend on its tree, view and noise draw alone, so the union over workers is the whole dataset,
    image for image what vdrr-dataset writes, however it is split. Each item is a dict: 'image',
    'iodine', with labels 'mask', 'labels', 'depth', 'centrelines', and 'tree', 'view',
    'noise_draw', 'noise_seed', 'path' (where vdrr-dataset writes it).
    """
    if not 0 <= worker < workers:
        raise ValueError(f"worker: expected 0 <= worker < workers ({workers}), got {worker}")
    dataset = manifest if isinstance(manifest, Dataset) else Dataset(manifest)
    for tree in range(worker, dataset.trees, workers):
        yield from dataset.render_tree(tree)
