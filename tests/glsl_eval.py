"""Evaluate GLSL functions from glsl/ on a batch of inputs (transform feedback).

The chunks are the real ones, preprocessed by pyrender_app.gl.shaders.preprocess
exactly as the renderer's programs are, so a property test of, say, Eq. 27
tests the code the fragment shader runs, in float32 on this GL.

    ev = GlslEval(ctx, ["equations/reflection_shading.glsl"],
                  inputs={"H": "vec3", "n": "vec3"},
                  outputs={"Np": ("vec3", "eq27_wrap_normal(H, n, eq27_wrap_factor(H, n))")})
    ev(H=array_k3, n=array_k3)["Np"]  -> float32 (k, 3)

Each input is a vertex attribute (`in`), each output a captured `out`.
"""

from __future__ import annotations

import moderngl
import numpy as np

from pyrender_app.gl.shaders import GLSL_VERSION, preprocess

_WIDTH = {"float": 1, "vec2": 2, "vec3": 3, "vec4": 4}


def chunk_source(name: str, defines: dict | None = None) -> str:
    """A chunk's preprocessed text without its #version line (so chunks can be joined)."""
    text = preprocess(name, defines or {})
    return "\n".join(line for line in text.splitlines() if not line.startswith("#version"))


class GlslEval:
    def __init__(self, ctx, chunks, inputs: dict, outputs: dict, defines: dict | None = None):
        self.ctx = ctx
        self.inputs = dict(inputs)
        self.outputs = dict(outputs)
        body = [GLSL_VERSION, chunk_source("common/guards.glsl", defines)]
        body += [chunk_source(c, defines) for c in chunks]
        body += [f"in {t} in_{k};" for k, t in self.inputs.items()]
        body += [f"out {t} out_{k};" for k, (t, _) in self.outputs.items()]
        body.append("void main() {")
        body += [f"    {t} {k} = in_{k};" for k, t in self.inputs.items()]
        body += [f"    out_{k} = {expr};" for k, (_, expr) in self.outputs.items()]
        body.append("}")
        self.source = "\n".join(body) + "\n"
        self.program = ctx.program(vertex_shader=self.source,
                                   varyings=[f"out_{k}" for k in self.outputs])
        # A surfaceless EGL context has no complete default framebuffer, and
        # Mesa then drops the draw, transform feedback included: bind one.
        self._fbo = ctx.simple_framebuffer((1, 1))

    def __call__(self, **arrays) -> dict:
        count = None
        content, buffers = [], []
        for k, t in self.inputs.items():
            a = np.ascontiguousarray(np.asarray(arrays[k], np.float32).reshape(-1, _WIDTH[t]))
            count = len(a) if count is None else count
            if len(a) != count:
                raise ValueError(f"input {k} has {len(a)} rows, expected {count}")
            name = f"in_{k}"
            if name not in self.program:   # optimized away: the expression does not use it
                continue
            buf = self.ctx.buffer(a.tobytes())
            buffers.append(buf)
            content.append((buf, f"{_WIDTH[t]}f", name))
        widths = [_WIDTH[t] for t, _ in self.outputs.values()]
        out = self.ctx.buffer(reserve=count * 4 * sum(widths))
        vao = self.ctx.vertex_array(self.program, content)
        try:
            self._fbo.use()
            vao.transform(out, mode=moderngl.POINTS, vertices=count)
            flat = np.frombuffer(out.read(), np.float32).reshape(count, sum(widths))
        finally:
            vao.release()
            out.release()
            for b in buffers:
                b.release()
        result, col = {}, 0
        for (k, (t, _)), w in zip(self.outputs.items(), widths):
            v = flat[:, col:col + w].copy()
            result[k] = v[:, 0] if t == "float" else v
            col += w
        return result
