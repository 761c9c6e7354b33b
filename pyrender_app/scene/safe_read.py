"""Bounded reading of input files: a regular file, within a size cap, never a hang.

`Path.read_bytes` on /dev/zero reads without end and on a FIFO blocks until a
writer comes; both are refused from `os.fstat` of a non-blocking open, before
any byte is read. The scene text is then checked for the one TOML shape whose
parse cost is quadratic (a dotted key of very many parts) before tomllib sees it.
"""

from __future__ import annotations

import os
import re
import stat

from ..constants import MAX_KEY_PARTS, MAX_SCENE_BYTES
from ..errors import InputError

BOM = b"\xef\xbb\xbf"


def file_kind(mode: int) -> str | None:
    """What a non-regular file is, in words; None for a regular file."""
    for test, name in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return None if stat.S_ISREG(mode) else "not a regular file"


def check_regular(path, what: str, where: str | None = None, limit: int | None = None) -> int:
    """Size of `path` if it is a readable regular file within `limit`; InputError naming it otherwise."""
    where = str(path) if where is None else where
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputError(where, f"{what} {path} not found") from None
    except OSError as e:
        raise InputError(where, f"cannot read {what} {path} ({e.strerror})") from None
    kind = file_kind(st.st_mode)
    if kind:
        raise InputError(where, f"{what} {path} is {kind}, not a file")
    if limit is not None and st.st_size > limit:
        raise InputError(where, f"{what} {path} is {st.st_size} bytes, over the limit of {limit}")
    return st.st_size


def read_bounded(path, what: str, limit: int) -> bytes:
    """The bytes of a regular file of at most `limit` bytes."""
    try:
        # O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise InputError(str(path), f"{what} not found") from None
    except IsADirectoryError:
        raise InputError(str(path), f"is a folder, not a {what}") from None
    except OSError as e:
        raise InputError(str(path), f"cannot read {what} ({e.strerror})") from None
    st = os.fstat(fd)   # before fdopen, which refuses a folder with "3: Is a directory"
    kind = file_kind(st.st_mode)
    if kind:
        os.close(fd)
        raise InputError(str(path), f"is {kind}, not a {what}")
    with os.fdopen(fd, "rb") as f:
        if st.st_size > limit:
            raise InputError(str(path), f"{what} is {st.st_size} bytes, over the limit of {limit}")
        data = f.read(limit + 1)   # a file that grew since fstat is still bounded
    if len(data) > limit:
        raise InputError(str(path), f"{what} is over the limit of {limit} bytes")
    return data


# a run of dotted key parts: bare, "basic" or 'literal'
_PART = r'(?:[A-Za-z0-9_-]+|"[^"\n]*"|\'[^\'\n]*\')'
# where a key may start: a line, a table header, an inline table's entry
_LONG_KEY = re.compile(rf"(?:^|[{{,\[])[ \t]*(?:{_PART}[ \t]*\.[ \t]*){{{MAX_KEY_PARTS},}}{_PART}", re.M)


def check_toml_shape(text: str, file: str) -> None:
    """Refuse a dotted key of more than MAX_KEY_PARTS parts (tomllib is quadratic in them)."""
    m = _LONG_KEY.search(text)
    if m:
        line = text.count("\n", 0, m.start()) + 1
        raise InputError(file, f"line {line}: a dotted key of more than {MAX_KEY_PARTS} parts "
                               f"(no scene key has more than 3)")


def read_scene_text(path) -> str:
    """The scene file as text: bounded, UTF-8, a leading byte-order mark dropped."""
    raw = read_bounded(path, "scene file", MAX_SCENE_BYTES)
    if raw.startswith(BOM):
        raw = raw[len(BOM):]
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise InputError(str(path), f"scene file is not UTF-8 text (byte {e.start})") from None
