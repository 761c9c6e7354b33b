"""Fixtures shared by the tests: a session-wide GL context, scene files in tmp_path, the
shared real mesh. Plain shared code is in helpers.py."""

from __future__ import annotations

import pytest

from helpers import load_toml


@pytest.fixture(scope="session")
def ctx():
    """The process-wide headless moderngl context (EGL, else OSMesa)."""
    from pyrender_app.gl.platforms import create_context
    return create_context()


@pytest.fixture
def scene_from(tmp_path):
    """scene_from(text, name="scene.toml") -> Scene, written into this test's tmp_path."""
    return lambda text, name="scene.toml": load_toml(tmp_path, text, name)


@pytest.fixture
def shared_spot():
    """spot.obj, the real test mesh the checkout ships in tests/meshes/."""
    from optional import require_shared, shared_mesh
    path = shared_mesh("spot.obj")
    require_shared(path)
    return path
