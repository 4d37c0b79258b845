"""Writing output files atomically: SVG as is, PNG and PDF through cairosvg.

The bytes go to a temporary file in the target directory, which is then
renamed over the target: a failed or interrupted render never leaves a
partial file and never destroys the previous one. A file that is replaced
keeps its permissions; a read-only file, a device and a pipe are refused.
"""

from __future__ import annotations

import os
import re
import stat
import tempfile
from pathlib import Path

FORMATS = (".svg", ".png", ".pdf")


class OutputError(ValueError):
    """An output path that cannot be written: names the path and the reason."""


def check_output(path) -> Path:
    """Refuse, before any work, an output that cannot be written: an unknown
    extension, a folder, a missing or unwritable folder, or an existing file
    that is read-only or not a regular file (a device, a pipe). The checks
    follow a symlink to the file it names, which is the file written."""
    target = Path(path)
    if target.suffix.lower() not in FORMATS:
        raise OutputError(f"{target}: unknown output extension {target.suffix or '(none)'!r} "
                          f"(allowed: {', '.join(FORMATS)})")
    if target.is_dir():
        raise OutputError(f"{target}: is a directory")
    real = Path(os.path.realpath(target))
    folder = real.parent
    if not folder.is_dir():
        raise OutputError(f"{target}: directory {str(_folder(target))!r} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{target}: directory {str(_folder(target))!r} is not writable")
    _check_existing(target, real)
    return target


def check_folder(path) -> Path:
    """Refuse, before any work, a folder that files cannot be written into: a file in its
    place, or a folder (or the nearest existing parent it would be made in) that is not writable."""
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder}: exists and is not a directory")
    parent = next((p for p in (folder, *folder.parents) if p.exists()), Path("."))
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{folder}: directory {str(parent)!r} is not writable")
    return folder


def make_folder(path) -> Path:
    """:func:`check_folder`, then the folder made (with its parents) if missing."""
    folder = check_folder(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(f"{folder}: cannot be made ({error.strerror or 'an error'})") from None
    return folder


#: cairo's largest image, in pixels a side.
MAX_RASTER_SIDE = 32767


def check_raster(width: float, height: float, scale: float = 1.0) -> None:
    """Refuse a PNG larger than cairo can make, before anything is drawn."""
    side = max(width, height) * scale
    if side > MAX_RASTER_SIDE:
        raise OutputError(f"a PNG of {width:g} x {height:g} px at --scale {scale:g} is {side:,.0f} px a side; "
                          f"cairo makes PNGs of at most {MAX_RASTER_SIDE:,} px a side (write SVG or PDF, "
                          "or lower the canvas size or --scale)")


_SVG_SIZE = re.compile(r'<svg\b[^>]*?\bheight="([\d.]+)"[^>]*?\bwidth="([\d.]+)"')


def _check_png_of(svg_text: str, scale: float) -> None:
    """:func:`check_raster` for the size the SVG's root gives (svgfacets writes height, then width)."""
    size = _SVG_SIZE.search(svg_text[:4096])
    if size:
        check_raster(float(size.group(2)), float(size.group(1)), scale)


def encode(svg_text: str, suffix: str, scale: float = 1.0) -> bytes:
    """The bytes of ``svg_text`` in the format named by ``suffix``."""
    data = svg_text.encode("utf-8")
    if suffix == ".svg":
        return data
    import cairosvg  # lazily: only PNG/PDF export and rasterised checks need it
    if suffix == ".png":
        _check_png_of(svg_text, scale)
        return cairosvg.svg2png(bytestring=data, scale=scale)
    return cairosvg.svg2pdf(bytestring=data)


def write_output(svg_text: str, path, scale: float = 1.0, painter=None) -> Path:
    """Write ``svg_text`` to ``path`` as SVG, PNG or PDF, atomically.

    ``painter(suffix)``, when given, makes the PNG or PDF bytes itself (the
    render paints its picture: :mod:`svgfacets.paint`); else cairosvg
    converts ``svg_text``.
    """
    target = check_output(path)
    suffix = target.suffix.lower()
    if painter is None or suffix == ".svg":
        payload = encode(svg_text, suffix, scale)
    else:
        if suffix == ".png":
            _check_png_of(svg_text, scale)
        payload = painter(suffix)
    write_atomic(target, payload)
    return target


def write_atomic(target, payload: bytes) -> None:
    """Write ``payload`` to ``target`` so that no failure leaves half a file or the old one harmed.

    The bytes go to a temporary file beside the file written (a symlink's
    target: the link stays), which is renamed over it. An existing file
    keeps its permissions, and its owner and group where this process may
    set them (a group that cannot be kept loses the group's permissions, so
    a private file never becomes readable by others); a new file gets the
    usual ``0o666`` less the umask. A read-only file, a device or a pipe is
    refused. Any failure (a full disk, a folder that cannot be written)
    removes the temporary file and raises one :class:`OutputError` line.
    """
    target = Path(target)
    real = Path(os.path.realpath(target))
    existing = _check_existing(target, real)
    try:
        handle, temporary = tempfile.mkstemp(prefix=f".{real.name}.", suffix=".part", dir=real.parent)
    except OSError as error:
        raise OutputError(f"{target}: cannot be written ({error.strerror or 'an error'})") from None
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(payload)
            stream.flush()
            os.fsync(stream.fileno())
        if existing is None:
            os.chmod(temporary, 0o666 & ~_umask())
        else:
            os.chmod(temporary, _kept_owner(temporary, existing))
        os.replace(temporary, real)
    except BaseException as error:
        try:
            os.unlink(temporary)
        except FileNotFoundError:
            pass
        if isinstance(error, OSError):
            raise OutputError(f"{target}: cannot be written ({error.strerror or 'an error'}); "
                              "nothing was changed") from None
        raise


def _check_existing(target: Path, real: Path):
    """The ``os.stat`` of the file ``target`` names, or ``None`` when there is none;
    an :class:`OutputError` if it is not a regular file or is read-only."""
    try:
        info = os.stat(real)
    except FileNotFoundError:
        return None
    except OSError as error:
        raise OutputError(f"{target}: cannot be written ({error.strerror or 'an error'})") from None
    if not stat.S_ISREG(info.st_mode):
        raise OutputError(f"{target}: is not a regular file (a device or a pipe is never replaced; "
                          "write to standard output with -o -)")
    if not info.st_mode & 0o222 or not os.access(real, os.W_OK):
        raise OutputError(f"{target}: is read-only (mode {stat.S_IMODE(info.st_mode):04o}); nothing written "
                          "(make it writable, or remove it, to replace it)")
    return info


def _kept_owner(temporary: str, existing) -> int:
    """Give ``temporary`` the owner and group of the file it replaces where allowed;
    the mode to set: the old one, less the group's bits if the group could not be kept."""
    mode = stat.S_IMODE(existing.st_mode)
    if (existing.st_uid, existing.st_gid) == (os.geteuid(), os.getegid()):
        return mode
    try:
        os.chown(temporary, existing.st_uid, existing.st_gid)
        return mode
    except OSError:
        pass
    try:
        os.chown(temporary, -1, existing.st_gid)
        return mode
    except OSError:
        return mode & ~0o070


def _folder(target: Path) -> Path:
    return target.parent if str(target.parent) else Path(".")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
