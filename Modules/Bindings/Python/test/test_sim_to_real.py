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


def test_frames_named_by_a_calibration_readme_are_left_out(benchmark, source_dir, work):
    angiograms = source_dir / "Data" / "Angiograms"
    for folder, name in (("Angios_testing", "5"), ("Angios_testing", "6"), ("Angios_training", "5")):
        (work / folder).mkdir(exist_ok=True)
        shutil.copy(angiograms / "lca-rao28-cau18.png", work / folder / f"{name}.png")
        shutil.copy(angiograms / "lca-rao28-cau18-mask.png", work / folder / f"{name}_gt.png")
    shutil.copy(angiograms / "lca-lao42-cau42.png", work / "Angios_testing" / "7.png")  # no mask: not a pair
    readme = work / "README.md"
    readme.write_text("| file | repository | path |\n|---|---|---|\n"
                      "| cal-01.png | someone/Coronary | `Angios_testing/5.png` |\n"
                      "| cal-02.png | someone/other | `images/119.png` |\n")
    assert benchmark.excluded_sources(readme) == {"Angios_testing/5.png", "images/119.png"}
    pairs, dropped = benchmark.real_pairs(work, benchmark.excluded_sources(readme))
    assert dropped == 1
    assert [name for name, _, _ in pairs] == ["Angios_testing/6.png", "Angios_training/5.png"]
    name, image, mask = pairs[0]
    # The image standardised, the mask the vessel pixels of the 8-bit mask.
    assert image.dtype == np.float32 and abs(float(image.mean())) < 1e-4 and abs(float(image.std()) - 1) < 1e-3
    expected = benchmark.read_png(angiograms / "lca-rao28-cau18-mask.png") > 127
    assert np.array_equal(mask > 0, expected) and set(np.unique(mask)) == {0.0, 1.0}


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
