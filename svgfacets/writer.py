"""Writing output files atomically: SVG as is, PNG and PDF through cairosvg.

The bytes go to a temporary file in the target directory, which is then
renamed over the target: a failed or interrupted render never leaves a
partial file and never destroys the previous one.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

FORMATS = (".svg", ".png", ".pdf")


class OutputError(ValueError):
    """An output path that cannot be written: names the path and the reason."""


def check_output(path) -> Path:
    """Refuse an unknown extension or a missing directory before any work."""
    target = Path(path)
    if target.suffix.lower() not in FORMATS:
        raise OutputError(f"{target}: unknown output extension {target.suffix or '(none)'!r} "
                          f"(allowed: {', '.join(FORMATS)})")
    if target.is_dir():
        raise OutputError(f"{target}: is a directory")
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise OutputError(f"{target}: directory {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK):
        raise OutputError(f"{target}: directory {str(folder)!r} is not writable")
    return target


def encode(svg_text: str, suffix: str, scale: float = 1.0) -> bytes:
    """The bytes of ``svg_text`` in the format named by ``suffix``."""
    data = svg_text.encode("utf-8")
    if suffix == ".svg":
        return data
    import cairosvg  # lazily: only PNG/PDF export and rasterised checks need it
    if suffix == ".png":
        return cairosvg.svg2png(bytestring=data, scale=scale)
    return cairosvg.svg2pdf(bytestring=data)


def write_output(svg_text: str, path, scale: float = 1.0) -> Path:
    """Write ``svg_text`` to ``path`` as SVG, PNG or PDF, atomically."""
    target = check_output(path)
    payload = encode(svg_text, target.suffix.lower(), scale)
    try:
        write_atomic(target, payload)
    except OSError as error:
        raise OutputError(f"{target}: cannot be written ({error.strerror or error})") from None
    return target


def write_atomic(target: Path, payload: bytes) -> None:
    folder = target.parent if str(target.parent) else Path(".")
    handle, temporary = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=folder)
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(payload)
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temporary, 0o644 & ~_umask())
        os.replace(temporary, target)
    except BaseException:
        try:
            os.unlink(temporary)
        except FileNotFoundError:
            pass
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
