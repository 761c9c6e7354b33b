"""EGL: a surfaceless standalone context through moderngl/glcontext."""

import os

import moderngl


def create(require: int):
    # Mesa's libEGL prints multi-line warnings when a driver is missing; our own
    # one-line message (exit 3) says what failed and what to install.
    os.environ.setdefault("EGL_LOG_LEVEL", "fatal")
    return moderngl.create_standalone_context(backend="egl", require=require)
