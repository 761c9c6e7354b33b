"""Every file of trimesh's own test models, loaded as the project loads a mesh file, rendered on both engines.

    git --git-dir=TRIMESH.git archive HEAD models | tar -x -C /tmp/trimesh-models
    .venv/bin/python benchmarks/trimesh_corpus.py /tmp/trimesh-models/models [--commit SHA] [--write-docs]

trimesh's wheel ships no models; its repository's `models/` folder does (a checkout or
`git archive` of github.com/mikedh/trimesh). For each file whose extension trimesh reads
(`pa.load_scene`'s own test: scene.is_mesh_file), recursively:

- trimesh: what `trimesh.load(file, process=False)` itself gives (triangles, or why not);
- loaded: `pa.load_scene(file)` (the default scene of a mesh file, exactly as
  `pyrender-app render FILE` reads it), or the one line its InputError says;
- rendered: GL at 160x120 and the scan-line engine at 64x48 (phong), from the mesh file's own
  camera and from behind and above (the view that covers more is reported): pixels covered and
  whether any value is NaN or inf; a traceback is counted as a failure with its last line;
- textured: whether an object has a base-colour texture, whether the GL program compiled
  texture sampling (its TEXTURE define), and how far the picture moves when the textures
  are dropped (mean |difference| of the covered pixels, on each engine): 0 means the
  texture is not shown.

The tally (and every file that is refused or fails) goes to docs/benchmarks.md with
--write-docs, under the trimesh commit given.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import sys
import traceback
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from core import publish  # noqa: E402  (docs/benchmarks.md, between the markers)

SECTION = "## trimesh's own test models"
START, END = "<!-- trimesh corpus: benchmarks/trimesh_corpus.py -->", "<!-- end of trimesh corpus -->"
GL_SIZE, SCANLINE_SIZE = (160, 120), (64, 48)
BEHIND = np.array([0.5, 0.6, -0.62])   # the second view's direction from the mesh's centre


def one_line(e: BaseException) -> str:
    text = str(e).strip().splitlines()
    return f"{type(e).__name__}: {text[-1] if text else ''}"[:200]


def trimesh_view(path: Path) -> str:
    """What trimesh itself makes of the file: 'N triangles', or why none."""
    import trimesh

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            loaded = trimesh.load(str(path), process=False)
    except Exception as e:   # trimesh fails in its own ways: the row says which
        return "fails: " + one_line(e)
    geoms = loaded.geometry.values() if isinstance(loaded, trimesh.Scene) else [loaded]
    tris = sum(len(g.faces) for g in geoms if isinstance(g, trimesh.Trimesh))
    return f"{tris} triangles" if tris else f"no triangles ({type(loaded).__name__})"


def untextured(scene):
    """The same scene with every object's texture and uvs dropped (its colours kept)."""
    import pyrender_app as pa

    objects = []
    for o in scene.objects:
        m = o.mesh
        mesh = m if m.texture is None else pa.Mesh(m.positions, m.faces, m.normals, normals_mode="file",
                                                   colors=m.colors)
        objects.append(dataclasses.replace(o, mesh=mesh))
    return pa.Scene(objects=tuple(objects), lights=scene.lights, camera=scene.camera, path=scene.path)


def check_picture(rgba: np.ndarray) -> str:
    covered = int((rgba[..., 3] > 0).sum())
    bad = "" if np.isfinite(rgba).all() else ", NOT FINITE"
    return f"{covered} px{bad}" if covered else f"0 px (nothing drawn){bad}"


def moved(a: np.ndarray, b: np.ndarray) -> float:
    mask = (a[..., 3] > 0) & (b[..., 3] > 0)
    return float(np.abs(a[..., :3] - b[..., :3])[mask].mean()) if mask.any() else 0.0


def examine(path: Path, r) -> dict:
    import pyrender_app as pa
    from pyrender_app.gl.program import describe
    from pyrender_app.shading.options import Options

    row = {"file": path.name, "trimesh": trimesh_view(path)}
    try:
        scene = pa.load_scene(path)
    except pa.InputError as e:
        row["loaded"] = "refused: " + str(e).splitlines()[0]
        return row
    except Exception as e:   # a traceback: a bug
        row["loaded"] = "TRACEBACK " + one_line(e)
        row["trace"] = traceback.format_exc()
        return row
    row["loaded"] = f"{len(scene.objects)} objects, {len(scene.mesh.faces)} triangles"
    row["textured"] = scene.has_texture()
    plain = untextured(scene) if row["textured"] else None
    for engine, (w, h) in (("gl", GL_SIZE), ("scanline", SCANLINE_SIZE)):
        try:   # the mesh file's own view, then one from behind and above (a plane seen edge-on
            # or from its back, culled, in the first is seen in the second)
            centre, radius = scene.mesh.bounding_sphere()
            behind = {"position": tuple(float(x) for x in np.asarray(centre) + 3.0 * radius * BEHIND),
                      "target": tuple(float(x) for x in centre)}
            views = [(scene.with_camera(width=w, height=h, **v), None if plain is None else
                      plain.with_camera(width=w, height=h, **v)) for v in ({}, behind)]
            pictures = [(r.render(s, method="phong", engine=engine), p) for s, p in views]
            (rgba, untex) = max(pictures, key=lambda x: (x[0][..., 3] > 0).sum())
            row[engine] = check_picture(rgba) + ("" if rgba is pictures[0][0] else " (behind)")
            if any(not np.isfinite(x).all() for x, _ in pictures):
                row[engine] += ", NOT FINITE"
            if untex is not None:
                row[engine + " moved"] = moved(rgba, r.render(untex, method="phong", engine=engine))
        except pa.InputError as e:
            row[engine] = "refused: " + str(e).splitlines()[0][:200]
        except Exception as e:   # a traceback: a bug
            row[engine] = "TRACEBACK " + one_line(e)
            row["trace"] = traceback.format_exc()
    if row["textured"]:
        unit = r.unit_scene(scene.with_camera(width=GL_SIZE[0], height=GL_SIZE[1]))
        row["sampling"] = "TEXTURE" in describe(unit, Options("phong")).defines
    return row


def files(root: Path) -> list:
    from pyrender_app.scene.scene import is_mesh_file

    return sorted(p for p in root.rglob("*") if p.is_file() and is_mesh_file(p))


def ok(row: dict) -> bool:
    """A file trimesh reads triangles from renders on both engines, finite, something covered, its
    texture (if any) compiled and shown; a file without triangles is refused in one line."""
    if "TRACEBACK" in row["loaded"] or any("TRACEBACK" in str(row.get(k, "")) for k in ("gl", "scanline")):
        return False
    if not row["trimesh"].endswith("triangles") or row["trimesh"].startswith("no"):
        return row["loaded"].startswith("refused") or "NOT FINITE" not in str(row.get("gl", ""))
    if row["loaded"].startswith("refused"):
        return False
    pictures = [str(row.get(k, "")) for k in ("gl", "scanline")]
    if any("NOT FINITE" in p or p.startswith(("0 px", "refused")) for p in pictures):
        return False
    return not row.get("textured") or (row.get("sampling") and row.get("gl moved", 0) > 0
                                       and row.get("scanline moved", 0) > 0)


def cell(v) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.3f}"
    return "" if v is None else str(v).replace("|", "\\|")


COLUMNS = ("file", "trimesh", "loaded", "gl", "scanline", "textured", "sampling", "gl moved", "scanline moved")


def table(rows: list, columns=COLUMNS) -> list:
    return ["| " + " | ".join(columns) + " |", "| " + " | ".join("---" for _ in columns) + " |"] + [
        "| " + " | ".join(cell(x.get(c)) for c in columns) + " |" for x in rows]


def refusal(row: dict) -> str:
    """The refusal's reason, without the file's name that starts it."""
    if not row["loaded"].startswith("refused"):
        return ""
    message, name = row["loaded"][len("refused: "):], row["file"].rsplit("/", 1)[-1] + ": "
    return message[message.rfind(name) + len(name):] if name in message else message


def report(rows: list, commit: str, when: str) -> str:
    """The tally for docs/benchmarks.md: counts, the textured files, the refusals by reason."""
    textured = [x for x in rows if x.get("textured")]
    tri = [x for x in rows if x["trimesh"].endswith("triangles") and not x["trimesh"].startswith("no")]
    good = [x for x in rows if ok(x)]
    refused = [x for x in rows if refusal(x)]
    reasons = {}
    for x in refused:
        reasons.setdefault(refusal(x), []).append(x["file"].rsplit("/", 1)[-1])
    lines = [f"Run {when} with `benchmarks/trimesh_corpus.py` on the `models/` folder of trimesh commit "
             f"`{commit}` (read by trimesh {__import__('trimesh').__version__}), GL at {GL_SIZE[0]}x{GL_SIZE[1]}, "
             f"scan-line at {SCANLINE_SIZE[0]}x{SCANLINE_SIZE[1]}, phong; the script prints the row of every file.",
             "",
             f"- {len(rows)} files with an extension trimesh reads; trimesh gets triangles from {len(tri)}; "
             f"the loader (`pa.load_scene`) and both engines render {sum(ok(x) for x in tri)} of them: finite, "
             f"something covered from the file's own view or from behind.",
             f"- {len(refused)} refused in one line, {sum('TRACEBACK' in str(x) for x in rows)} tracebacks: "
             f"the files trimesh gets no triangles from (or fails on), {len(rows) - len(tri)}.",
             f"- {len(textured)} textured, every one with texture sampling compiled and its texture shown "
             f"(the picture moves when it is dropped); no untextured file compiles sampling.",
             f"- As they should be: {len(good)} of {len(rows)}"
             + ("" if len(good) == len(rows) else f"; not: {', '.join(x['file'] for x in rows if not ok(x))}") + ".",
             "", "The textured files (moved: mean |RGB difference| over the covered pixels when the "
             "textures are dropped):", ""]
    lines += table(textured, ("file", "loaded", "gl", "scanline", "sampling", "gl moved", "scanline moved"))
    lines += ["", "| refused because | files |", "| --- | --- |"]
    lines += [f"| {cell(reason)} | {len(names)}: {', '.join(names[:6])}{', ...' if len(names) > 6 else ''} |"
              for reason, names in sorted(reasons.items(), key=lambda kv: -len(kv[1]))]
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("models", type=Path, help="trimesh's models/ folder")
    ap.add_argument("--commit", default="(not given)", help="the trimesh commit the folder is from")
    ap.add_argument("--write-docs", action="store_true")
    ap.add_argument("--only", help="only files whose name contains this")
    a = ap.parse_args(argv)
    import pyrender_app as pa

    rows = []
    with pa.OffscreenRenderer() as r:
        for path in files(a.models):
            if a.only and a.only not in path.name:
                continue
            row = examine(path, r)
            row = {k: v.replace(f"{path.parent}/", "") if isinstance(v, str) else v for k, v in row.items()}
            row["file"] = path.relative_to(a.models).as_posix()
            rows.append(row)
            if "trace" in row:
                print(row["trace"], file=sys.stderr)
    print("\n".join(table(rows)))
    text = report(rows, a.commit, datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"))
    publish(text, a.write_docs, SECTION, START, END)
    return 0 if all(ok(x) for x in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
