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


def _subject(path, what: str, where: str) -> str:
    """The file as a message names it: its key and path, the path left out where `where` is it."""
    return what if where == str(path) else f"{what} {path}"


def _open_failed(e: OSError, path, what: str, where: str) -> InputError:
    """The one message for a file that cannot be stat'ed or opened."""
    subject = _subject(path, what, where)
    if isinstance(e, FileNotFoundError):
        return InputError(where, f"{subject} not found")
    if isinstance(e, IsADirectoryError):
        return InputError(where, f"{subject} is a folder, not a regular file")
    return InputError(where, f"cannot read {subject} ({e.strerror})")


def _check_stat(st: os.stat_result, path, what: str, where: str, limit: int | None) -> int:
    """The one check of file kind and size, for os.stat and os.fstat alike; the size if it passes."""
    subject = _subject(path, what, where)
    kind = file_kind(st.st_mode)
    if kind:
        raise InputError(where, f"{subject} is {kind}, not a regular file")
    if limit is not None and st.st_size > limit:
        raise InputError(where, f"{subject} is {st.st_size} bytes, over the limit of {limit}")
    return st.st_size


def check_regular(path, what: str, where: str | None = None, limit: int | None = None) -> int:
    """Size of `path` if it is a readable regular file within `limit`; InputError naming it otherwise.

    `what` names the key ("[mesh].path: mesh file"), `where` the file the message starts with
    (the scene file; the path itself by default)."""
    where = str(path) if where is None else where
    try:
        st = os.stat(path)
    except OSError as e:
        raise _open_failed(e, path, what, where) from None
    return _check_stat(st, path, what, where, limit)


def read_bounded(path, what: str, limit: int, where: str | None = None) -> bytes:
    """The bytes of a regular file of at most `limit` bytes; refused as check_regular refuses."""
    where = str(path) if where is None else where
    try:
        # O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as e:
        raise _open_failed(e, path, what, where) from None
    try:
        # fstat of the open file, not a second stat of the name; before fdopen, which refuses
        # a folder with "3: Is a directory"
        _check_stat(os.fstat(fd), path, what, where, limit)
    except InputError:
        os.close(fd)
        raise
    with os.fdopen(fd, "rb") as f:
        data = f.read(limit + 1)   # a file that grew since fstat is still bounded
    if len(data) > limit:
        raise InputError(where, f"{_subject(path, what, where)} grew past the limit of {limit} bytes "
                                f"while being read")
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
