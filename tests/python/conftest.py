"""Shared fixtures of the Python tests: a generated scene written by the handseg tool."""

import os
import pathlib
import subprocess

import cv2
import numpy as np
import pytest


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("HANDSEG_CLI")
    if not path or not pathlib.Path(path).exists():
        pytest.skip(
            "the handseg tool is not built (HANDSEG_CLI): "
            "set it to run the tests that compare with it"
        )
    return path


@pytest.fixture(scope="session")
def scene(cli, tmp_path_factory):
    """One generated 160x120 frame: (color BGR uint8, depth uint16 mm, focal length px, paths)."""
    folder = tmp_path_factory.mktemp("scene")
    subprocess.run(
        [
            cli,
            "generate",
            str(folder),
            "--sessions",
            "1",
            "--frames",
            "1",
            "--size",
            "160x120",
            "--seed",
            "5",
            "--quiet",
        ],
        check=True,
    )
    color_path = next(folder.rglob("000000_color.png"))
    depth_path = color_path.with_name("000000_depth.png")
    color = cv2.imread(str(color_path), cv2.IMREAD_COLOR)
    depth = cv2.imread(str(depth_path), cv2.IMREAD_UNCHANGED)
    assert color is not None and depth is not None and depth.dtype == np.uint16
    return color, depth, 525.0 * 160 / 640, color_path, depth_path
