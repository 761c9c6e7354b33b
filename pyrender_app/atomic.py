"""Write outputs whole or not at all: a temp file in the same folder, then rename."""

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

from .errors import InputError


def check_writable(path, option: str, inputs=()) -> Path:
    """Fail early (before any rendering) when `path` cannot be written, or is one of `inputs`."""
    path = Path(path)
    for src in inputs:
        if path.exists() and os.path.exists(src) and os.path.samefile(path, src):
            raise InputError(str(path), f"{option} is the input file {src}: it would be overwritten")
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
    fd = tmp = None
    try:
        # signals are held while the file is made: one arriving between mkstemp's return and
        # the try below would leave the file behind; held, it is raised here and removes it
        with deferred_interrupts():
            fd, tmp = tempfile.mkstemp(prefix="." + path.name + ".", suffix=".tmp" + path.suffix,
                                       dir=path.parent if str(path.parent) else ".")
    except OSError as e:   # a name too long, a folder that cannot be entered: name the output
        e.filename = str(path)
        raise
    except BaseException:   # the held signal, after the file was made
        if tmp is not None:
            os.close(fd)
            os.unlink(tmp)
        raise
    try:   # from here a signal (SIGTERM while the file is set up) still removes it
        os.close(fd)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; outputs get the usual mode
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException as e:
        if isinstance(e, OSError) and e.filename in (None, tmp):
            e.filename = str(path)   # a full disk names the output, not the temp file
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


# --- signals: every catchable termination unwinds like Ctrl-C ----------------

class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised where the program is, so every `atomic_path`
    and staging folder removes its temp files as it does on Ctrl-C."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


TERMINATING_SIGNALS = ("SIGTERM", "SIGHUP")


def _raise_terminated(signum, frame):
    raise Terminated(signum)


def install_signal_handlers() -> None:
    """SIGTERM and SIGHUP raise Terminated (a KeyboardInterrupt) in the main thread."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return   # signal.signal works only there; main() called from a thread keeps the defaults
    for name in TERMINATING_SIGNALS:
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), _raise_terminated)
    if hasattr(signal, "SIGXFSZ"):   # past a file-size limit, write() fails with EFBIG instead of killing
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)


def interrupt_status(e: KeyboardInterrupt) -> int:
    """128 + the signal's number: 130 for Ctrl-C, 143 for SIGTERM, 129 for SIGHUP."""
    import signal

    return 128 + (e.signum if isinstance(e, Terminated) else int(signal.SIGINT))


@contextmanager
def deferred_interrupts():
    """Hold SIGINT/SIGTERM/SIGHUP while code that catches BaseException runs
    (trimesh's optional imports), then raise what arrived: it is not swallowed."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    names = ("SIGINT",) + TERMINATING_SIGNALS
    sigs = [getattr(signal, n) for n in names if hasattr(signal, n)]
    old = {s: signal.signal(s, lambda signum, frame: caught.append(signum)) for s in sigs}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    caught = [s for s in caught if old[s] is not signal.SIG_IGN]   # an ignored signal stays ignored
    if caught:
        raise KeyboardInterrupt() if caught[0] == signal.SIGINT else Terminated(caught[0])


# --- staged folders: an output folder holds the old set or the new set -------

def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths in one step (Linux renameat2 RENAME_EXCHANGE); False where unsupported."""
    import ctypes

    try:
        renameat2 = ctypes.CDLL(None, use_errno=True).renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    return renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0


@contextmanager
def staged_folder(out, names, previous=()):
    """Yield a staging folder beside `out` for the files `names`; on success they
    replace `out`'s, so `out` holds the old complete set or the new one, never a mix.

    Where `out` holds nothing but files of this set or of the `previous` one
    (what an earlier run wrote there), the two folders are swapped
    in one rename (RENAME_EXCHANGE). Otherwise (other files live there, or the
    swap is unsupported) each file is renamed in, the last of `names` (the
    report) last. On any failure or signal the staging folder is removed.
    """
    import shutil

    out = Path(out)
    stage = Path(tempfile.mkdtemp(prefix="." + out.name + ".", suffix=".staging",
                                  dir=out.resolve().parent))
    try:
        try:
            yield stage
        except OSError as e:   # name the output, not the staging folder the user never sees
            if isinstance(e.filename, str) and e.filename.startswith(str(stage)):
                e.filename = str(out) + e.filename[len(str(stage)):]
            raise
        os.chmod(stage, os.stat(out).st_mode & 0o7777)
        ours = set(names) | set(previous)
        if not all(p.name in ours for p in out.iterdir()) or not _exchange(stage, out):
            for n in names:
                if (stage / n).is_dir() and (out / n).is_dir():
                    shutil.rmtree(out / n)   # a folder of the set (stress's img/) goes whole
                os.replace(stage / n, out / n)
    finally:
        shutil.rmtree(stage, ignore_errors=True)


# --- OS faults -> one line ----------------------------------------------------

def silence_stdout() -> None:
    """Send stdout to /dev/null (after it failed), so the exit's own flush cannot fail again."""
    import sys

    try:
        sys.stdout.flush()
    except (OSError, ValueError):
        pass
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):
        pass


def flush_stdout() -> None:
    """Flush stdout; if that fails (stdout on a full disk, /dev/full), raise the
    OSError naming <stdout>, with stdout silenced."""
    import sys

    try:
        sys.stdout.flush()
    except OSError as e:
        silence_stdout()
        e.filename = "<stdout>"
        raise


def os_error_line(e: OSError) -> str:
    """`PATH: OS error text` for an OSError that reached the top (full disk, long name...).
    Every output names its file (atomic_path, staged_folder): one without a name came
    from a print to stdout."""
    where = e.filename if e.filename is not None else "<stdout>"
    if getattr(e, "filename2", None):
        where = f"{where} -> {e.filename2}"
    what = e.strerror or str(e) or type(e).__name__
    return f"{where}: {what}".replace("\r", "\\r").replace("\n", "\\n")
