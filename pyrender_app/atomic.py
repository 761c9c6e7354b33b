"""Write outputs whole or not at all: a temp file in the same folder, then rename."""

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

from .errors import InputError


def check_writable(path, option: str) -> Path:
    """Fail early (before any rendering) when `path` cannot be written."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        raise InputError(str(path), f"{option} names a folder, not a file")
    if not parent.is_dir():
        raise InputError(str(path), f"{option}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise InputError(str(path), f"{option}: folder {parent} is not writable")
    if path.exists() and not os.access(path, os.W_OK):
        raise InputError(str(path), f"{option}: file is not writable")
    return path


def check_out_dir(path, option: str = "--out") -> Path:
    """An output folder: created if missing, must be writable."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise InputError(str(path), f"{option} names a file, not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise InputError(str(path), f"{option}: cannot create folder ({e.strerror})") from None
    if not os.access(path, os.W_OK):
        raise InputError(str(path), f"{option}: folder is not writable")
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def atomic_path(path):
    """Yield a temp path beside `path`; on success rename it over `path`."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix="." + path.name + ".", suffix=".tmp" + path.suffix,
                               dir=path.parent if str(path.parent) else ".")
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; outputs get the usual mode
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_bytes(path, data: bytes) -> None:
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)


def write_text(path, text: str) -> None:
    write_bytes(path, text.encode("utf-8"))
