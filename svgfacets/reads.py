"""What a scene file may read: its own folder and below, or folders the caller allows.

A scene's ``file =`` (a mesh), ``data =`` (a grid's heights) and ``values =``
(colour by value) name files relative to the scene file's folder. A scene
may come from anybody (a contributed documentation page, a pull request, a
folder of files), so these names are confined: after every symlink is
resolved, the file must lie in one of the allowed folders, by default the
scene file's own folder (the working directory for a scene given as a
dictionary without a file). A name outside is refused with one line naming
the key and the rule, before the file is opened, so a scene cannot tell
whether a file outside exists. The caller widens the rule by naming more
folders: ``svgfacets render --allow-read DIR`` or ``load_scene(path,
allow_read=[DIR])``; the Sphinx directive allows the documentation's source
folder. Python code that passes arrays, or calls ``svgfacets.grid(data=...)``
itself, is not confined: it is the caller's own code.
"""

from __future__ import annotations

import os
from pathlib import Path

from .validate import SceneError


def allowed_roots(scene_file, allow_read=()) -> tuple[Path, ...]:
    """The folders a scene may read from: the scene file's folder (or the working
    directory without a file) and the folders in ``allow_read``, symlinks resolved."""
    if isinstance(allow_read, (str, os.PathLike)):
        allow_read = (allow_read,)
    base = Path(scene_file).parent if scene_file is not None else Path(".")
    return tuple(dict.fromkeys(Path(os.path.realpath(folder)) for folder in (base, *allow_read)))


def confined(name: str, key: str, scene_file, roots: tuple[Path, ...], place: str | None = None) -> Path:
    """``name`` (as the scene wrote it) resolved against the scene file's folder, if it lies
    within ``roots``; else a :class:`SceneError` at ``key`` naming the rule.

    The path is resolved through every symlink (``os.path.realpath``) before
    it is compared, so a link inside the folder to a file outside is refused
    too. The resolved path is returned: the file read is the file checked.
    ``place`` names the allowed folder in the message (default: the scene
    file's folder, or the working directory).
    """
    base = Path(scene_file).parent if scene_file is not None else Path(".")
    resolved = Path(os.path.realpath(base / name))
    if any(resolved == root or resolved.is_relative_to(root) for root in roots):
        return resolved
    if place is not None:
        raise SceneError(key, f"{name}: is outside {place} (symlinks resolved)")
    where = "the scene file's folder" if scene_file is not None else "the working directory"
    widen = " or the allowed folders" if len(roots) > 1 else ""
    raise SceneError(key, f"{name}: is outside {where}{widen}: a scene reads files only from its own "
                          "folder and below (symlinks resolved); allow more with --allow-read DIR "
                          "or load_scene(path, allow_read=[DIR])")


class Named(os.PathLike):
    """A confined file's resolved path that prints as the name the scene wrote
    (``str``), so that errors name the file as the user knows it."""

    def __init__(self, path: Path, shown: str):
        self.path, self.shown = path, shown

    def __fspath__(self) -> str:
        return str(self.path)

    def __str__(self) -> str:
        return self.shown

    def __repr__(self) -> str:
        return repr(self.shown)
