"""docs/dataset.md's example runs as written on a textured GLB made here with trimesh: 12 views,
each a PNG, a depth and an ids array, consistent with one another and showing the texture."""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np

from helpers import REPO


def _textured_sphere(path) -> np.ndarray:
    """An icosphere with longitude-latitude uvs and an orange / blue checker; the two colours."""
    import trimesh
    from PIL import Image
    from trimesh.visual.material import PBRMaterial

    m = trimesh.creation.icosphere(subdivisions=4)
    v = m.vertices
    uv = np.stack([0.5 + np.arctan2(v[:, 0], v[:, 2]) / (2 * np.pi),
                   0.5 + np.arcsin(np.clip(v[:, 1], -1, 1)) / np.pi], 1)
    jj, ii = np.mgrid[0:256, 0:256]
    colours = np.array([[230, 120, 40], [40, 90, 200]], np.uint8)
    img = colours[((ii // 32) + (jj // 32)) % 2]
    m.visual = trimesh.visual.TextureVisuals(uv=uv, material=PBRMaterial(name="skin",
                                                                         baseColorTexture=Image.fromarray(img)))
    m.export(str(path))
    return colours


def test_the_dataset_example_runs(tmp_path):
    from PIL import Image

    code = re.search(r"```python\n(.*?)```", (REPO / "docs" / "dataset.md").read_text(), re.S).group(1)
    _textured_sphere(tmp_path / "model.glb")
    (tmp_path / "example.py").write_text(code)
    done = subprocess.run([sys.executable, "example.py"], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    for k in range(12):
        rgba = np.asarray(Image.open(tmp_path / "out" / f"{k:02d}.png"))
        depth = np.load(tmp_path / "out" / f"{k:02d}.depth.npy")
        ids = np.load(tmp_path / "out" / f"{k:02d}.ids.npy")
        assert rgba.shape == (480, 640, 4) and depth.shape == ids.shape == (480, 640)
        assert np.array_equal(ids >= 0, rgba[..., 3] > 0) and np.array_equal(np.isfinite(depth), ids >= 0)
        assert set(np.unique(ids)) == {-1, 0} and (ids == 0).sum() > 20000
        # the texture shows: lit orange (red > blue) and lit blue (blue > red) pixels both cover a good part
        lit = rgba[ids == 0].astype(int)
        assert (lit[:, 0] > lit[:, 2] + 30).mean() > 0.2 and (lit[:, 2] > lit[:, 0] + 30).mean() > 0.2
