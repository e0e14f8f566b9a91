"""One PNG reader for the test suites: an 8- or 16-bit grey, non-interlaced PNG (what the
applications write), decoded with the standard library's zlib and NumPy, so that a check of our
images never goes through the library that wrote them."""

import pathlib
import struct
import zlib

import numpy as np


def read_png(path):
    """An 8- or 16-bit grey PNG, decoded with the standard library (zlib), every filter type."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    position, chunks = 8, {}
    idat = b""
    while position < len(data):
        length, kind = struct.unpack(">I4s", data[position:position + 8])
        body = data[position + 8:position + 8 + length]
        if kind == b"IDAT":
            idat += body
        else:
            chunks.setdefault(kind, body)
        position += 12 + length
    width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunks[b"IHDR"][:13])
    assert colour == 0, "expected a grey image"
    assert interlace == 0 and depth in (8, 16), "expected a non-interlaced 8- or 16-bit image"
    bpp = depth // 8
    stride = width * bpp
    raw = zlib.decompress(idat)
    out = bytearray(height * stride)
    previous = bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = previous[x]
            c = previous[x - bpp] if x >= bpp else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out[y * stride:(y + 1) * stride] = line
        previous = line
    dtype = np.uint8 if depth == 8 else np.dtype(">u2")
    return np.frombuffer(bytes(out), dtype=dtype).reshape(height, width).astype(dtype if depth == 8 else np.uint16)

