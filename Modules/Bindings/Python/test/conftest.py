"""Shared fixtures of the vesseldrr tests: where the repository and vdrr-render are, a work folder,
and a reader of vdrr-render's raw MetaImage stacks (the test must not rely on our own reader)."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

# The one PNG reader of the test suites (Testing/Python/vdrr_png.py), re-exported for the tests here.
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[4] / "Testing" / "Python"))
from vdrr_png import read_png  # noqa: E402,F401


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("VDRR_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[4]))


def application(variable):
    """The application whose path ctest puts in `variable`, or a skip outside ctest."""
    path = os.environ.get(variable)
    if not path:
        pytest.skip(f"{variable} is not set: run the suite through ctest")
    return path


@pytest.fixture(scope="session")
def render_binary():
    return application("VDRR_RENDER")


@pytest.fixture()
def work(tmp_path):
    return tmp_path


def read_mha(path):
    """A MetaImage as the applications write it: header lines, then the voxels, raw or zlib."""
    data = pathlib.Path(path).read_bytes()
    header_end = data.index(b"ElementDataFile = LOCAL\n") + len(b"ElementDataFile = LOCAL\n")
    header = dict(
        line.split(" = ", 1) for line in data[:header_end].decode().splitlines() if " = " in line
    )
    body = data[header_end:]
    if header.get("CompressedData", "False") == "True":
        import zlib

        body = zlib.decompress(body)
    size = [int(n) for n in header["DimSize"].split()]
    dtype = {"MET_FLOAT": np.float32, "MET_INT": np.int32}[header["ElementType"]]
    voxels = np.frombuffer(body, dtype=dtype)
    return voxels.reshape(size[::-1]), header


def run_application(binary, *arguments):
    """Run one of the applications (vdrr-render, vdrr-angiogram, ...); a failure fails the test."""
    subprocess.run([binary, *map(str, arguments)], check=True, capture_output=True)


@pytest.fixture(scope="session")
def angiogram_binary():
    return application("VDRR_ANGIOGRAM")


