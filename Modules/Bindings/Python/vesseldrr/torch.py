"""A PyTorch IterableDataset over a vesseldrr dataset manifest, rendered on the fly.

    from vesseldrr.torch import AngiogramDataset
    loader = torch.utils.data.DataLoader(AngiogramDataset("lca.dataset.json"), batch_size=8, num_workers=2)

Each data-loader worker renders its own share of the trees (vesseldrr.iterate_dataset), so the
workers together give every image of the manifest once, with the seeds vdrr-dataset uses. An item
is (image, mask): float32 tensors (1, rows, columns), the image scaled to [0, 1] and the mask 0/1;
`transform` maps the iterator's dict to something else instead.
"""

import numpy as np
import torch
from torch.utils.data import IterableDataset, get_worker_info

from . import Dataset, iterate_dataset


def grey_levels(pixels):
    """8- or 16-bit grey levels (a displayed image, or a real frame read from PNG) as float32 in [0, 1]."""
    return pixels.astype(np.float32) / (65535.0 if pixels.dtype == np.uint16 else 255.0)


def image_and_mask(sample):
    mask = (sample["mask"] > 0).astype(np.float32)
    return torch.from_numpy(grey_levels(sample["image"]))[None], torch.from_numpy(mask)[None]


class AngiogramDataset(IterableDataset):
    def __init__(self, manifest, transform=image_and_mask):
        super().__init__()
        self.manifest = str(manifest)
        self.transform = transform
        self._length = len(Dataset(self.manifest))

    def __len__(self):
        return self._length

    def __iter__(self):
        info = get_worker_info()
        worker, workers = (info.id, info.num_workers) if info is not None else (0, 1)
        for sample in iterate_dataset(self.manifest, worker, workers):
            yield self.transform(sample)
