"""`pyrender-app view SCENE`: the interactive window (pyrender_app/viewer/window.py).

--frames N draws N frames and exits; with no display, into moderngl-window's
headless window, so scripted captures need no X server.
"""

from __future__ import annotations

import sys

from ..viewer import logic as logic
from ..atomic import check_writable
from ..errors import InputError, NoOpenGLError
from ..shading.options import Options
from ..scene.scene import load_scene
from ..viewer.window import Viewer, open_headless_window, open_window


def run(args) -> int:
    options = Options(args.method, args.vectors, args.highlight, engine=args.engine,
                      precision=args.precision).validate()
    if args.screenshot is not None:
        if args.frames is None:
            raise InputError("--screenshot", "needs --frames N (the frame to capture)")
        if not str(args.screenshot).lower().endswith(".png"):
            raise InputError(args.screenshot, "--screenshot must name a .png file")
        check_writable(args.screenshot, "--screenshot")
    for name in args.keys or "":
        if name not in logic.KEYS or name in ("p", "q", "escape"):
            raise InputError("--keys", f"{name!r} is not a mode key (use {''.join(sorted(k for k in logic.KEYS if len(k) == 1 and k not in 'pq'))})")
    scene = load_scene(args.scene).with_size(args.width, args.height)
    # [camera] frame places the camera once, at this size; from there orbit, zoom and resize move it
    scene = scene.with_camera(frame=False)
    try:
        wnd = open_window(scene.camera.width, scene.camera.height, vsync=args.frames is None)
    except NoOpenGLError:
        if args.frames is None:
            raise  # an interactive session needs a real window
        # A scripted capture needs no screen: draw the same frames into the headless
        # window's framebuffer, which is then "what the window shows".
        wnd = open_headless_window(scene.camera.width, scene.camera.height)
        print(f"pyrender-app view: no window could open; drawing {args.frames} frame(s) "
              "in moderngl-window's headless window instead", file=sys.stderr)
    try:
        viewer = Viewer(wnd, scene, options)
        for name in args.keys or "":
            viewer.press(name)
            viewer.state.release(name)
        if args.frames is None:
            print("pyrender-app view: press h for the keys", flush=True)
        drawn = 0
        while not wnd.is_closing:
            viewer.frame()
            drawn += 1
            if args.frames is not None and drawn >= args.frames:
                if args.screenshot is not None:
                    viewer.save_screenshot(args.screenshot)  # the back buffer, before the swap
                break
            wnd.swap_buffers()
        for p in viewer.saved:
            print(f"saved {p}")
        print(viewer.status)
    finally:
        wnd.close()
    return 0
