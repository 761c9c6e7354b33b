"""EGL: a surfaceless standalone context through moderngl/glcontext."""

import moderngl


def create(require: int):
    return moderngl.create_standalone_context(backend="egl", require=require)
