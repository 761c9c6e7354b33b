"""The two ways the program refuses to go on, each with its exit status (docs/scene-format.md: errors)."""


class InputError(Exception):
    """Bad scene, mesh, option or path: exit status 2 and one line on stderr.

    The message names the file, the key or value, and what is wrong.
    """

    exit_status = 2

    def __init__(self, where: str, what: str):
        self.where = where
        self.what = what
        # one line on stderr even when a file name or a value holds a line break
        super().__init__(f"{where}: {what}".replace("\r", "\\r").replace("\n", "\\n"))


class NoOpenGLError(Exception):
    """No usable OpenGL on this machine: exit status 3 and what to install."""

    exit_status = 3


def warn(where: str, what: str) -> None:
    """One warning line on stderr: something repaired, the file still renders."""
    import sys

    print(f"{where}: warning: {what}".replace("\r", " ").replace("\n", " "), file=sys.stderr)
