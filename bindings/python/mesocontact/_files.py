"""Files written whole: to a temporary name beside the target, then renamed onto it, so that an
interruption (Ctrl-C, a kill, a full disk) never leaves a truncated file, only the old one or none.

    >>> with written("table.csv") as f:      # text; written("x.bin", "wb") for bytes
    ...     f.write("a,b\\n")
    >>> save_figure(fig, "summary.png", dpi=80)
"""
import contextlib
import os


def _temporary(path):
    base, ext = os.path.splitext(os.fspath(path))
    return f"{base}.part{os.getpid()}{ext}"  # the extension kept: writers that read it (matplotlib, xarray) still can


@contextlib.contextmanager
def written_path(path):
    """A temporary path to write the file to; renamed onto ``path`` when the block ends without an
    exception, removed when it raises (KeyboardInterrupt included)."""
    tmp = _temporary(path)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.remove(tmp)
        raise


@contextlib.contextmanager
def written(path, mode="w", **kw):
    """``open(path, mode)`` for writing, the file appearing under its name only once complete."""
    with written_path(path) as tmp:
        with open(tmp, mode, **kw) as f:
            yield f


def save_figure(fig, path, **kw):
    """``fig.savefig(path, **kw)``, written whole."""
    with written_path(path) as tmp:
        fig.savefig(tmp, **kw)
