"""The sim-to-real benchmark's parts (benchmark/sim_to_real.py): which real frames it tests on, what
it reads, the network it trains and the crops it trains on. Needs Debian's python3-torch."""

import importlib.util
import pathlib
import shutil

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="python3-torch is not installed: the sim-to-real benchmark needs it")

BENCHMARK = pathlib.Path(__file__).resolve().parents[1] / "benchmark" / "sim_to_real.py"


@pytest.fixture(scope="module")
def benchmark():
    spec = importlib.util.spec_from_file_location("sim_to_real", BENCHMARK)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_calibration_frames_are_left_out_by_their_pixels_whatever_their_names(benchmark, source_dir, work):
    angiograms = source_dir / "Data" / "Angiograms"
    real = work / "real"
    for folder, name, frame in (("testing", "5", "lca-rao28-cau18"), ("testing", "6", "lca-lao42-cau42"),
                                ("training", "5", "rca-lao30")):
        (real / folder).mkdir(parents=True, exist_ok=True)
        shutil.copy(angiograms / f"{frame}.png", real / folder / f"{name}.png")
        shutil.copy(angiograms / "lca-rao28-cau18-mask.png", real / folder / f"{name}_gt.png")
    shutil.copy(angiograms / "rca-rao30.png", real / "testing" / "7.png")  # no mask: not a pair
    calibration = work / "calibration"
    calibration.mkdir()
    shutil.copy(angiograms / "lca-lao42-cau42.png", calibration / "cal-01.png")  # the same pixels, renamed
    keys = benchmark.calibration_keys(calibration)
    assert len(keys) == 1
    pairs, dropped = benchmark.real_pairs(real, keys)
    assert dropped == 1
    assert [name for name, _, _ in pairs] == ["testing/5.png", "training/5.png"]
    name, image, mask = pairs[0]
    # The image standardised, the mask the vessel pixels of the 8-bit mask.
    assert image.dtype == np.float32 and abs(float(image.mean())) < 1e-4 and abs(float(image.std()) - 1) < 1e-3
    expected = benchmark.read_png(angiograms / "lca-rao28-cau18-mask.png") > 127
    assert np.array_equal(mask > 0, expected) and set(np.unique(mask)) == {0.0, 1.0}
    assert [name for name, _, _ in benchmark.real_pairs(real, set(), limit=2)[0]] == ["testing/5.png", "testing/6.png"]


def test_polygon_labels_fill_the_pixels_whose_centres_they_enclose(benchmark, source_dir, work):
    (work / "images").mkdir()
    (work / "labels").mkdir()
    shutil.copy(source_dir / "Data" / "Angiograms" / "lca-rao28-cau18.png", work / "images" / "1.png")
    rows, columns = benchmark.read_png(work / "images" / "1.png").shape
    # A rectangle over pixel centres 10..29 (x) and 40..49 (y), and a triangle that overlaps it.
    square = [10 / columns, 40 / rows, 30 / columns, 40 / rows, 30 / columns, 50 / rows, 10 / columns, 50 / rows]
    triangle = [20 / columns, 45 / rows, 60 / columns, 45 / rows, 20 / columns, 85 / rows]
    (work / "labels" / "1.txt").write_text("3 " + " ".join(map(str, square)) + "\n5 " + " ".join(map(str, triangle)) + "\n")
    pairs, _ = benchmark.real_pairs(work, set())
    assert [name for name, _, _ in pairs] == ["images/1.png"]
    mask = pairs[0][2] > 0
    expected = np.zeros((rows, columns), bool)
    expected[40:50, 10:30] = True
    y, x = np.mgrid[0:rows, 0:columns] + 0.5
    expected |= (x >= 20) & (y >= 45) & (x - 20 + y - 45 <= 40)
    assert np.array_equal(mask, expected)
    (work / "labels" / "1.txt").write_text("3 0.1 0.2 0.3\n")
    with pytest.raises(ValueError, match="1.txt:1: expected a class and at least three x y pairs"):
        benchmark.real_pairs(work, set())


def test_the_network_is_a_half_million_parameter_unet_of_any_frame_size(benchmark):
    model = benchmark.UNet()
    assert 4.5e5 < sum(p.numel() for p in model.parameters()) < 5.5e5
    model.eval()
    with torch.no_grad():
        for rows, columns in ((300, 300), (128, 128), (97, 131)):
            assert model(torch.zeros(1, 1, rows, columns)).shape == (1, 1, rows, columns)


def test_training_crops_keep_image_and_mask_aligned(benchmark):
    # A mask that is the image's own bright pixels: whatever the crop's scale, turn and flip, the
    # two must still agree away from the interpolated edges.
    image = np.zeros((300, 300), np.float32)
    image[100:200, 140:160] = 1
    image[40:60, 20:280] = 1
    pairs = [("a", image, image.copy())]
    images, masks = benchmark.training_batch(pairs, 16, 128, np.random.default_rng(3))
    assert images.shape == (16, 1, 128, 128) and masks.shape == (16, 1, 128, 128)
    assert set(torch.unique(masks).tolist()) <= {0.0, 1.0}
    assert float(masks.sum()) > 0
    agree = ((images > 0.5).float() == masks).float().mean()
    assert float(agree) > 0.99


def test_dice_counts_overlap_of_the_thresholded_logits(benchmark):
    mask = torch.zeros(1, 1, 4, 4)
    mask[..., :2, :] = 1
    logits = torch.full((1, 1, 4, 4), -1.0)
    logits[..., :1, :] = 1  # half of the mask found, nothing else
    assert benchmark.dice(logits, mask) == pytest.approx(2 * 4 / (4 + 8))
    assert benchmark.dice(torch.full((1, 1, 4, 4), -1.0), torch.zeros(1, 1, 4, 4)) == 0
