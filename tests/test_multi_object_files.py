"""Multi-part mesh files and multi-object scenes at their edges: the merged mesh drawn alone,
vertex colours turned off on a file of one vertex colour, and a node that flattens its part."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

import pyrender_app as pa

LIGHT = pa.DirectionalLight(direction=(0.0, -0.5, -1.0))
CAM = pa.Camera(width=40, height=30, frame=True)


def _coloured_ball():
    s = trimesh.creation.icosphere(1)
    return pa.Mesh.from_trimesh(s), np.c_[s.vertices * 0.5 + 0.5]


def test_the_merged_mesh_of_objects_draws_alone_as_the_objects_do():
    """scene.mesh of a scene where one object has vertex colours and one has not: the rows of the
    one without are its material's colour (they were NaN, and NaN pixels when drawn alone)."""
    ball, colours = _coloured_ball()
    painted = pa.Mesh(ball.positions + [1.5, 0, 0], ball.faces, ball.normals, colors=colours)
    plain = pa.Mesh(ball.positions - [1.5, 0, 0], ball.faces, ball.normals)
    green = pa.Material(color=(0.1, 0.7, 0.2))
    scene = pa.Scene(objects=[pa.Object(painted), pa.Object(plain, green)], lights=[LIGHT], camera=CAM)
    rows = scene.mesh.colors
    assert np.isfinite(rows).all()
    np.testing.assert_array_equal(rows[len(ball.positions):], np.broadcast_to(green.color, (len(ball.positions), 3)))
    alone = pa.Scene(mesh=scene.mesh, lights=[LIGHT], camera=CAM)
    with pa.OffscreenRenderer() as r:
        for engine in ("gl", "scanline"):
            a, b = r.render(scene, engine=engine), r.render(alone, engine=engine)
            assert np.isfinite(b).all() and (b[..., 3] > 0).sum() > 100, engine
            # the same colours per vertex, one material (the objects': default ka, kd, ks, n)
            np.testing.assert_allclose(a, b, atol=1e-6, err_msg=engine)


def _one_colour_box(path):
    box = trimesh.creation.box()
    box.visual.vertex_colors = np.tile([200, 30, 30, 255], (len(box.vertices), 1)).astype(np.uint8)
    box.export(str(path))


@pytest.mark.parametrize("ext", ["ply", "glb"])
def test_vertex_colours_off_leaves_no_colour_of_a_file_with_one(tmp_path, ext):
    """A file whose vertex colours are all one colour reads it as the part's base colour;
    vertex_colors = false drops it as it drops colours that vary (the default material's white)."""
    path = tmp_path / f"red.{ext}"
    _one_colour_box(path)
    (on,) = pa.load_objects(path)
    np.testing.assert_allclose(on.material.color, (200 / 255, 30 / 255, 30 / 255), atol=1e-6)
    (off,) = pa.load_objects(path, vertex_colors=False)
    assert off.material is None and off.mesh.colors is None
    toml = f'[mesh]\npath = "{path.name}"\nvertex_colors = false\n[[lights]]\ntype = "directional"\ndirection = [0.0, 0.0, -1.0]\n'
    scene = pa.parse_scene(toml, str(tmp_path / "s.toml"))
    assert scene.materials == (pa.Material(),)


def _flattened(tmp_path, z: float):
    """A glTF of two boxes with their normals; the node "flat" scales its box by z along z."""
    keep, flat = trimesh.creation.box(), trimesh.creation.box()
    flat.apply_translation([3.0, 0.0, 0.0])
    flat.unmerge_vertices()              # face normals per corner: the sides' normals lie in z = 0
    flat.vertex_normals
    s = trimesh.Scene()
    s.add_geometry(keep, node_name="keep")
    s.add_geometry(flat, node_name="flat", transform=np.diag([1.0, 1.0, z, 1.0]))
    path = tmp_path / f"flat{z:g}.glb"
    path.write_bytes(s.export(file_type="glb", include_normals=True))
    return path


def test_a_node_scaled_to_zero_on_an_axis_keeps_every_part(tmp_path):
    """scale [1, 1, 0] has no inverse transpose for the normals (the file was refused with
    `Singular matrix`): its normals are their limit as the scale goes to 0, those of a node
    scaled by 1e-9, and the other part is as the file gives it."""
    flat = {o.mesh.source.split("#")[1]: o.mesh for o in pa.load_objects(_flattened(tmp_path, 0.0))}
    thin = {o.mesh.source.split("#")[1]: o.mesh for o in pa.load_objects(_flattened(tmp_path, 1e-9))}
    assert set(flat) == {"keep", "flat"}
    assert np.ptp(flat["flat"].positions[:, 2]) == 0.0
    np.testing.assert_allclose(flat["flat"].normals, thin["flat"].normals, atol=1e-8)
    np.testing.assert_array_equal(flat["keep"].normals, thin["keep"].normals)
    scene = pa.load_scene(_flattened(tmp_path, 0.0))      # and it draws
    with pa.OffscreenRenderer() as r:
        img = r.render(scene.with_size(40, 30))
    assert np.isfinite(img).all() and (img[..., 3] > 0).sum() > 50
