#!/usr/bin/env python3
"""Sim-to-real: does a segmentation network trained only on our angiograms segment real ones?

    PYTHONPATH=build/python /usr/bin/python3 Modules/Bindings/Python/benchmark/sim_to_real.py \
        --real REAL_DIR [--exclude ../shared/calibration-angiograms] [--max-real N] [MANIFEST ...]

REAL_DIR holds real angiograms with expert vessel masks (subfolders are searched), in either of
two layouts: NAME.png beside NAME_gt.png (the CIMAT coronary set, `Angios_40_training/` and
`Angios_40_testing/` of the public repository fercer/Coronary), or images/NAME.png with
labels/NAME.txt, YOLO segmentation polygons (ARCADE's `syntax` task as public copies hold it).
Any real frame whose pixels equal a frame of the --exclude folder is dropped, whatever its name,
so that no frame the realism settings were tuned on is tested on.

The same small U-Net (about 0.5 M parameters) is trained, with one training budget (steps, batch,
crop, augmentation, optimiser), in two ways for every seed:

- **ours**: on the synthetic images and masks of the manifests, rendered once, in memory: the
  realism set's 200 images with the mask of what an annotator sees (`mask_min_iodine_mg_per_cm2`
  30), at the test frames' vessel width in pixels: Data/Datasets/sim-to-real-300px-{lca,rca}
  (the default; 300² over the same field, for CIMAT's cut-outs) or sim-to-real-512px-{lca,rca}
  (the realism set's 512², for full frames such as ARCADE's);
- **real**: on one half of the real frames (the seed picks the split),

and both are tested on the other half of the real frames. The report gives the mean Dice over the
seeds of each, and the ratio: ours reach the real-trained network when the ratio is 1 or more.
Images are standardised per image (zero mean, unit variance); training crops are drawn at a random
scale (0.7 to 1.4), flipped and turned, so neither way gets an advantage of resolution. Needs
Debian's python3-torch; CPU only. With the defaults (700 steps of 4 crops of 128², 3 seeds) it
takes about 10 minutes on 2 cores.
"""

import argparse
import hashlib
import json
import os
import pathlib
import sys
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

ROOT = pathlib.Path(__file__).resolve().parents[4]
sys.path.insert(0, str(ROOT / "Testing" / "Python"))
from vdrr_png import read_png  # noqa: E402  (the one PNG reader of the repository's Python)

import vesseldrr  # noqa: E402
from vesseldrr.torch import grey_levels, image_and_mask  # noqa: E402  (the data-loader adapter's rules)


def read_grey(path):
    """A grey PNG (the suites' one reader, Testing/Python/vdrr_png.py) in [0, 1]."""
    return grey_levels(read_png(path))


def standardised(image):
    return (image - image.mean()) / max(float(image.std()), 1e-6)


def pixel_key(pixels):
    return hashlib.sha1(str(pixels.shape).encode() + np.ascontiguousarray(pixels).tobytes()).hexdigest()


def calibration_keys(folder):
    """The pixel keys of every PNG in a folder of calibration frames: a real frame with the same
    pixels is one the settings may have been tuned on, whatever its name in its own data set."""
    return {pixel_key(read_png(path)) for path in sorted(pathlib.Path(folder).glob("*.png"))}


def fill_polygon(mask, xs, ys):
    """Fill one polygon (pixel coordinates, even-odd rule, pixel centres) into a boolean mask."""
    rows, columns = mask.shape
    x1, y1 = np.roll(xs, -1), np.roll(ys, -1)
    inside = np.zeros_like(mask)
    for j in range(max(0, int(np.floor(ys.min()))), min(rows, int(np.ceil(ys.max())) + 1)):
        y = j + 0.5
        spans = ((ys <= y) & (y < y1)) | ((y1 <= y) & (y < ys))
        t = (y - ys[spans]) / (y1[spans] - ys[spans])
        crossings = np.sort(xs[spans] + t * (x1[spans] - xs[spans]))
        for a, b in zip(crossings[0::2], crossings[1::2]):
            first, last = max(0, int(np.ceil(a - 0.5))), min(columns - 1, int(np.floor(b - 0.5)))
            inside[j, first:last + 1] = last >= first
    mask |= inside


def polygon_mask(path, shape):
    """A mask from a YOLO segmentation label file: one polygon a line, `class x y x y ...`,
    coordinates as fractions of the width and height (ARCADE's layout in public copies)."""
    mask = np.zeros(shape, bool)
    for number, line in enumerate(pathlib.Path(path).read_text().splitlines(), 1):
        values = line.split()
        if not values:
            continue
        if len(values) < 7 or len(values) % 2 == 0:
            raise ValueError(f"{path}:{number}: expected a class and at least three x y pairs, got {len(values)} numbers")
        xy = np.array(values[1:], float).reshape(-1, 2)
        fill_polygon(mask, xy[:, 0] * shape[1], xy[:, 1] * shape[0])
    return mask


def real_candidates(folder):
    """(name, image, mask reader) of every frame with an expert mask under `folder`, by name:
    NAME.png beside NAME_gt.png (CIMAT), or images/NAME.png with labels/NAME.txt (YOLO polygons)."""
    folder = pathlib.Path(folder)
    found = []
    for mask in folder.rglob("*_gt.png"):
        image = mask.with_name(mask.name[:-len("_gt.png")] + ".png")
        if image.exists():
            found.append((image, lambda pixels, mask=mask: read_grey(mask) > 0.5))
    for label in folder.rglob("labels/*.txt"):
        image = label.parent.parent / "images" / (label.stem + ".png")
        if image.exists():
            found.append((image, lambda pixels, label=label: polygon_mask(label, pixels.shape)))
    return sorted((str(image.relative_to(folder)), image, mask) for image, mask in found)


def real_pairs(folder, excluded, limit=0):
    """The real frames and their masks, calibration frames (by pixels) left out, the first `limit`
    (0: all) by name. Returns the pairs and how many calibration frames were left out."""
    pairs, dropped = [], 0
    for name, image, mask in real_candidates(folder):
        pixels = read_png(image)
        if pixel_key(pixels) in excluded:
            dropped += 1
            continue
        pairs.append((name, standardised(grey_levels(pixels)), mask(pixels).astype(np.float32)))
        if len(pairs) == limit:
            break
    return pairs, dropped


def synthetic_pairs(manifests):
    pairs = []
    for manifest in manifests:
        for sample in vesseldrr.iterate_dataset(str(manifest)):
            image, mask = image_and_mask(sample)
            pairs.append((sample["path"], standardised(image[0].numpy()), mask[0].numpy()))
    return pairs


def block(inputs, outputs):
    return nn.Sequential(nn.Conv2d(inputs, outputs, 3, padding=1, bias=False), nn.BatchNorm2d(outputs), nn.ReLU(inplace=True),
                         nn.Conv2d(outputs, outputs, 3, padding=1, bias=False), nn.BatchNorm2d(outputs), nn.ReLU(inplace=True))


class UNet(nn.Module):
    """Four scales, widths 16-32-64-128, bilinear up-sampling: 0.49 M parameters."""

    def __init__(self, width=16):
        super().__init__()
        w = [width, 2 * width, 4 * width, 8 * width]
        self.down = nn.ModuleList([block(1, w[0]), block(w[0], w[1]), block(w[1], w[2]), block(w[2], w[3])])
        self.up = nn.ModuleList([block(w[3] + w[2], w[2]), block(w[2] + w[1], w[1]), block(w[1] + w[0], w[0])])
        self.head = nn.Conv2d(w[0], 1, 1)

    def forward(self, x):
        skips = []
        for level, layer in enumerate(self.down):
            x = layer(x if level == 0 else F.max_pool2d(x, 2))
            skips.append(x)
        for layer, skip in zip(self.up, reversed(skips[:-1])):
            x = F.interpolate(x, size=skip.shape[-2:], mode="bilinear", align_corners=False)
            x = layer(torch.cat([x, skip], dim=1))
        return self.head(x)


def training_batch(pairs, batch, crop, generator):
    images, masks = [], []
    for _ in range(batch):
        _, image, mask = pairs[int(generator.integers(len(pairs)))]
        scale = float(np.exp(generator.uniform(np.log(0.7), np.log(1.4))))
        size = [max(crop, int(round(s * scale))) for s in image.shape]
        pair = torch.from_numpy(np.stack([image, mask]))[None]
        pair = F.interpolate(pair, size=size, mode="bilinear", align_corners=False)[0]
        y = int(generator.integers(size[0] - crop + 1))
        x = int(generator.integers(size[1] - crop + 1))
        pair = pair[:, y:y + crop, x:x + crop]
        pair = torch.rot90(pair, int(generator.integers(4)), dims=(1, 2))
        if generator.integers(2):
            pair = torch.flip(pair, dims=(2,))
        images.append(pair[0:1])
        masks.append((pair[1:2] > 0.5).float())
    return torch.stack(images), torch.stack(masks)


def dice(logits, mask):
    predicted = (logits > 0).float()
    return float(2 * (predicted * mask).sum() / (predicted.sum() + mask.sum()).clamp(min=1))


def train(pairs, steps, batch, crop, seed):
    torch.manual_seed(seed)
    generator = np.random.default_rng(seed)
    model = UNet()
    optimiser = torch.optim.Adam(model.parameters(), lr=2e-3)
    schedule = torch.optim.lr_scheduler.OneCycleLR(optimiser, max_lr=2e-3, total_steps=steps)
    bce = nn.BCEWithLogitsLoss()
    for _ in range(steps):
        images, masks = training_batch(pairs, batch, crop, generator)
        logits = model(images)
        probability = torch.sigmoid(logits)
        soft_dice = 1 - (2 * (probability * masks).sum() + 1) / (probability.sum() + masks.sum() + 1)
        loss = bce(logits, masks) + soft_dice
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
        schedule.step()
    return model


def test(model, pairs):
    model.eval()
    with torch.no_grad():
        scores = [dice(model(torch.from_numpy(image)[None, None]), torch.from_numpy(mask)[None, None]) for _, image, mask in pairs]
    return float(np.mean(scores))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("manifests", nargs="*", type=pathlib.Path,
                        default=[ROOT / f"Data/Datasets/sim-to-real-300px-{preset}.dataset.json" for preset in ("lca", "rca")])
    parser.add_argument("--real", required=True, type=pathlib.Path,
                        help="folder of NAME.png with NAME_gt.png, or of images/NAME.png with labels/NAME.txt")
    parser.add_argument("--exclude", type=pathlib.Path, help="folder of calibration frames: real frames with their pixels are left out")
    parser.add_argument("--max-real", type=int, default=0, help="use the first N real frames by name (0: all)")
    parser.add_argument("--steps", type=int, default=700)
    parser.add_argument("--batch", type=int, default=4)
    parser.add_argument("--crop", type=int, default=128)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--json", type=pathlib.Path, help="write the figures here too")
    args = parser.parse_args()
    for name in ("steps", "batch", "crop", "seeds"):
        if getattr(args, name) < 1:
            sys.exit(f"--{name}: expected a positive number, got {getattr(args, name)}")
    if not args.real.is_dir():
        sys.exit(f"--real: no such folder: {args.real}")
    if args.max_real < 0:
        sys.exit(f"--max-real: expected 0 (all) or a positive number, got {args.max_real}")
    if args.exclude and not args.exclude.is_dir():
        sys.exit(f"--exclude: no such folder: {args.exclude}")
    excluded = calibration_keys(args.exclude) if args.exclude else set()
    real, dropped = real_pairs(args.real, excluded, args.max_real)
    if len(real) < 4:
        sys.exit(f"--real: {args.real} holds {len(real)} frames with masks (NAME.png with NAME_gt.png, or images/ with labels/); at least 4 are needed")
    start = time.perf_counter()
    synthetic = synthetic_pairs(args.manifests)
    print(f"{len(synthetic)} synthetic images rendered in {time.perf_counter() - start:.0f} s; "
          f"{len(real)} real pairs ({dropped} calibration frames left out)", flush=True)
    torch.set_num_threads(len(os.sched_getaffinity(0)))  # torch's default counts physical cores only
    rows = []
    for seed in range(args.seeds):
        order = np.random.default_rng(1000 + seed).permutation(len(real))
        half = len(real) // 2
        train_real = [real[i] for i in order[:half]]
        test_real = [real[i] for i in order[half:]]
        row = {"seed": seed, "test_frames": [name for name, _, _ in test_real]}
        for way, pairs in (("ours", synthetic), ("real", train_real)):
            start = time.perf_counter()
            model = train(pairs, args.steps, args.batch, args.crop, seed)
            row[way] = test(model, test_real)
            print(f"seed {seed}: trained on {way} ({len(pairs)} images, {args.steps} steps, "
                  f"{time.perf_counter() - start:.0f} s): Dice {row[way]:.3f} on {len(test_real)} real frames", flush=True)
        rows.append(row)
    ours = float(np.mean([r["ours"] for r in rows]))
    same_source = float(np.mean([r["real"] for r in rows]))
    print(f"\nmean Dice over {args.seeds} seeds: ours {ours:.3f}, real of the test source {same_source:.3f}, "
          f"ratio {ours / same_source:.2f}")
    if args.json:
        args.json.write_text(json.dumps({"steps": args.steps, "batch": args.batch, "crop": args.crop,
                                         "synthetic_images": len(synthetic), "real_pairs": len(real),
                                         "left_out": dropped, "seeds": rows, "ours": ours,
                                         "real_same_source": same_source}, indent=1))


if __name__ == "__main__":
    main()
