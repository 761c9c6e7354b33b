"""GLObjects: every GL object one owner (a Renderer, a ProgramCache) makes, freed together.

Each object is made through `make`, so `release` frees all of them, programs
included: a context outlives its renderers (OffscreenRenderer hands contexts
back to a pool), so what a renderer leaves behind would stay for the life of
the process (1500 renderers made and closed once held ~900 MB of programs).
"""

from __future__ import annotations


class GLObjects:
    """The GL objects made through it, in a list freed by `release` (or one by one by `free`)."""

    def __init__(self, ctx):
        self.ctx = ctx
        self._made = []

    def make(self, factory: str, *args, **kwargs):
        """ctx.<factory>(*args, **kwargs) (buffer, texture, program, framebuffer, ...), kept."""
        obj = getattr(self.ctx, factory)(*args, **kwargs)
        self._made.append(obj)
        return obj

    def free(self, *objs) -> None:
        """Free these objects now (None is skipped)."""
        gone = {id(o) for o in objs if o is not None}
        for o in objs:
            if o is not None:
                o.release()
        self._made = [o for o in self._made if id(o) not in gone]

    def release(self) -> None:
        """Free every object still held, newest first (a VAO before its buffers)."""
        made, self._made = self._made, []
        for o in reversed(made):
            o.release()

    def __len__(self) -> int:
        return len(self._made)
