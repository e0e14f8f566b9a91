"""The dataset iterator against vdrr-dataset: every image and label, however the trees are split."""

import json

import numpy as np
import pytest

import vesseldrr
from conftest import application, read_mha, read_png, run_application


@pytest.fixture(scope="module")
def small_manifest(tmp_path_factory):
    folder = tmp_path_factory.mktemp("manifest")
    manifest = {
        "format": "vesseldrr-dataset/1",
        "trees": {"preset": "rca", "count": 3, "first_seed": 11},
        "views": {"random": {"count": 2, "seed": 5, "detector": {"size": [96, 96], "spacing": [1.6, 1.6]}}},
        "noise_draws": 2,
        "imaging": {"anatomy": {"enabled": False}},
    }
    path = folder / "small.dataset.json"
    path.write_text(json.dumps(manifest))
    return path


@pytest.fixture(scope="module")
def per_view_manifest(tmp_path_factory, small_manifest):
    """The small manifest drawing its exposure and display per view (imaging_ranges_per "view")."""
    manifest = json.loads(small_manifest.read_text())
    manifest["imaging_ranges"] = {"detector.quanta": [100, 400], "display.gamma": [0.9, 1.5]}
    manifest["imaging_ranges_per"] = "view"
    path = tmp_path_factory.mktemp("per-view") / "per-view.dataset.json"
    path.write_text(json.dumps(manifest))
    return path


@pytest.mark.parametrize("which", ["per_tree", "per_view"])
def test_iterator_equals_the_applications_files(small_manifest, per_view_manifest, which, work):
    manifest = small_manifest if which == "per_tree" else per_view_manifest
    work = work / which
    run_application(application("VDRR_DATASET"), manifest, "-o", work / "out")
    small_manifest = manifest
    dataset = vesseldrr.Dataset(small_manifest)
    assert len(dataset) == 3 * 2 * 2 and dataset.trees == 3 and len(dataset.views) == 2
    items = list(vesseldrr.iterate_dataset(small_manifest))
    assert len(items) == len(dataset)
    for item in items:
        folder = work / "out" / item["path"].rsplit("/", 1)[0]
        assert np.array_equal(item["image"], read_png(work / "out" / item["path"])), item["path"]
        assert np.array_equal(item["mask"], read_png(folder / "mask.png"))
        assert np.array_equal(item["labels"], read_png(folder / "labels.png"))
        depth, _ = read_mha(folder / "depth.mha")
        assert np.array_equal(item["depth"], depth.reshape(item["depth"].shape))
    index = (work / "out/index.csv").read_text().splitlines()
    header = index[0].split(",")
    rows = [dict(zip(header, line.split(","))) for line in index[1:]]
    assert [r["image"] for r in rows] == [i["path"] for i in items]
    assert [int(r["noise_seed"]) for r in rows] == [i["noise_seed"] for i in items]


def test_workers_split_the_trees_and_cover_the_dataset(small_manifest):
    whole = [(i["path"], i["image"]) for i in vesseldrr.iterate_dataset(small_manifest)]
    split = []
    for worker in range(2):
        split += [(i["path"], i["image"]) for i in vesseldrr.iterate_dataset(small_manifest, worker, 2)]
    assert sorted(p for p, _ in split) == sorted(p for p, _ in whole)
    by_path = dict(whole)
    for path, image in split:
        assert np.array_equal(image, by_path[path])


def test_torch_adapter(small_manifest):
    torch = pytest.importorskip("torch")
    from vesseldrr.torch import AngiogramDataset

    loader = torch.utils.data.DataLoader(AngiogramDataset(small_manifest), batch_size=4, num_workers=2)
    images = sum(batch[0].shape[0] for batch in loader)
    assert images == 12
