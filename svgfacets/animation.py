"""Animations: a scene whose parameters vary from frame to frame.

The frames render in parallel, one process per core, and come out as
numbered SVG files, as one animated SVG (SMIL: each frame is a group whose
``display`` switches on for its share of the duration; only the first is
shown where SMIL is not played), or both.
"""

from __future__ import annotations

import hashlib
import os
import re
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from .render import render
from .scene import Animation
from .svg import number_text
from .validate import SceneError
from .writer import check_folder, check_output, make_folder, write_atomic, write_output


def frame_scenes(scene, animation: Animation) -> list:
    """One scene per frame, with the varied parameters set."""
    users = {name: [i for i, s in enumerate(scene.shapes) if name in (getattr(s, "params", None) or {})]
             for name in animation.vary}
    for name, shapes in users.items():
        if not shapes:
            raise SceneError(f"animation.vary.{name}", "no shape has a parameter of that name "
                             "(give it in a surface's or revolution's params)")
    scenes = []
    for values in animation.values():
        shapes = list(scene.shapes)
        for name, value in values.items():
            for i in users[name]:
                shapes[i] = replace(shapes[i], params={**shapes[i].params, name: value})
        scenes.append(replace(scene, shapes=tuple(shapes)))
    return scenes


def render_frames(scenes, workers: int | None = None, progress=None) -> list[str]:
    """SVG text of each scene, rendered in parallel (in order)."""
    workers = workers or os.cpu_count() or 1
    texts = []
    if workers > 1 and len(scenes) > 1:
        try:
            with ProcessPoolExecutor(max_workers=min(workers, len(scenes))) as pool:
                for text in pool.map(render, scenes):
                    texts.append(text)
                    if progress:
                        progress(len(texts), len(scenes))
            return texts
        except (TypeError, AttributeError, ImportError) as error:   # e.g. a lambda that cannot be pickled
            if "pickle" not in str(error).lower():
                raise
            texts = []
    for scene in scenes:
        texts.append(render(scene))
        if progress:
            progress(len(texts), len(scenes))
    return texts


_ID = re.compile(r'\bid="([^"]+)"')
_REF = re.compile(r'(url\(#|href="#)([^")]+)')
_FIGURE = re.compile(r"^sf[0-9a-f]{8}-")
_OPENING = re.compile(r"<svg\b[^>]*>")


def animation_prefix(texts: list[str], *settings) -> str:
    """The animation's own id prefix, from a hash of its frames and settings (as ``svg.figure_prefix``)."""
    digest = hashlib.sha256()
    for part in (*texts, repr(settings)):
        digest.update(part.encode("utf-8"))
        digest.update(b"\0")
    return f"sf{digest.hexdigest()[:8]}-"


def animated_svg(texts: list[str], animation: Animation, title: str = "svgfacets animation") -> str:
    """One SVG that plays the frames: SMIL switches each frame group's ``display``.

    Every frame but the first is ``display="none"`` until its ``<animate>``
    shows it, so renderers that do not play SMIL (cairosvg, Inkscape, rsvg)
    show frame 0 alone. Ids are ``{prefix}f{k}-...``, the prefix made from
    the whole animation.
    """
    opening = _OPENING.search(texts[0]).group(0)
    count = len(texts)
    prefix = animation_prefix(texts, animation.frames, animation.duration, animation.loop, title)
    repeat = 'repeatCount="indefinite"' if animation.loop else 'repeatCount="1" fill="freeze"'
    parts = ['<?xml version="1.0" encoding="utf-8"?>\n', opening,
             f"<title>{escape(title)}</title>",
             f"<desc>{count} frames, {number_text(animation.duration)}s, "
             f"{'looping' if animation.loop else 'once'}</desc>"]
    for k, text in enumerate(texts):
        _, body = _frame_body(text, f"{prefix}f{k}-")
        hidden = "" if k == 0 else ' display="none"'
        parts.append(f'<g id="{prefix}frame{k}"{hidden}>')
        if count > 1:
            parts.append(_switch(k, count, animation.duration, repeat))
        parts.append(body + "</g>")
    parts.append("</svg>")
    return "".join(parts)


def _frame_body(text: str, prefix: str) -> tuple[str, str]:
    """A frame's SVG opening tag and its content, its ids given ``prefix`` instead of the figure's own."""
    opening = _OPENING.search(text).group(0)
    body = text[text.index(opening) + len(opening): text.rindex("</svg>")]
    body = re.sub(r"<title>.*?</title>|<desc>.*?</desc>", "", body, flags=re.S)
    body = _ID.sub(lambda m: f'id="{prefix}{_FIGURE.sub("", m.group(1))}"', body)
    return opening, _REF.sub(lambda m: f"{m.group(1)}{prefix}{_FIGURE.sub('', m.group(2))}", body)


def strip(texts: list[str], count: int = 6, columns: int = 3, title: str = "frames") -> str:
    """``count`` frames, evenly chosen, side by side in one static SVG."""
    chosen = np.unique(np.linspace(0, len(texts) - 1, min(count, len(texts))).round().astype(int))
    opening = _OPENING.search(texts[0]).group(0)
    width = int(re.search(r'\bwidth="(\d+)"', opening).group(1))
    height = int(re.search(r'\bheight="(\d+)"', opening).group(1))
    view = [float(v) for v in re.split(r"[ ,]+", re.search(r'viewBox="([^"]+)"', opening).group(1))]
    cell_w, cell_h = view[2], view[3]
    rows = -(-len(chosen) // columns)
    prefix = animation_prefix([texts[k] for k in chosen.tolist()], "strip", columns, title)
    parts = [f'<?xml version="1.0" encoding="utf-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" '
             f'xmlns:xlink="http://www.w3.org/1999/xlink" width="{width * columns}" '
             f'height="{height * rows}" viewBox="0 0 {number_text(cell_w * columns)} {number_text(cell_h * rows)}">'
             f'<title>{escape(title)}</title><defs><clipPath id="{prefix}cell">'
             f'<rect {_at(view)}width="{number_text(cell_w)}" height="{number_text(cell_h)}"/></clipPath></defs>']
    for slot, k in enumerate(chosen.tolist()):
        _, body = _frame_body(texts[k], f"{prefix}f{k}-")
        # A frame's viewBox starts left of or above 0 with a colour bar there.
        x, y = cell_w * (slot % columns) - view[0], cell_h * (slot // columns) - view[1]
        # Groups moved into place (cairosvg is slow with nested <svg> elements).
        parts.append(f'<g transform="translate({number_text(x)},{number_text(y)})"><g clip-path="url(#{prefix}cell)">'
                     f'{body}</g></g>')
    parts.append("</svg>")
    return "".join(parts)


def _at(view) -> str:
    """The clip rectangle's ``x`` and ``y`` where the frames' viewBox does not start at 0, 0."""
    return "" if view[0] == 0 and view[1] == 0 else f'x="{number_text(view[0])}" y="{number_text(view[1])}" '


def _switch(k: int, count: int, duration: float, repeat: str) -> str:
    """A discrete SMIL animation showing frame k during [k/n, (k+1)/n) of each cycle."""
    start, end = k / count, (k + 1) / count
    if k == 0:
        values, times = "inline;none", f"0;{number_text(end, 6)}"
    elif k == count - 1:
        values, times = "none;inline", f"0;{number_text(start, 6)}"
    else:
        values, times = "none;inline;none", f"0;{number_text(start, 6)};{number_text(end, 6)}"
    return (f'<animate attributeName="display" calcMode="discrete" values="{values}" '
            f'keyTimes="{times}" dur="{number_text(duration)}s" {repeat}/>')


def progress_bar(done: int, total: int, stream=None, noun: str = "frames") -> None:
    """``[#####.....] 12/24 frames`` on stderr: redrawn in place on a terminal;
    elsewhere (a log, a pipe) plain lines, at each quarter of the work and at the end."""
    stream = stream or sys.stderr
    if not is_terminal(stream):
        if done == total or 4 * done // total > 4 * (done - 1) // total:
            stream.write(f"svgfacets: {done}/{total} {noun}\n")
            stream.flush()
        return
    width = 30
    filled = int(width * done / total)
    stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} {noun}")
    if done == total:
        stream.write("\n")
    stream.flush()


def is_terminal(stream) -> bool:
    """Whether ``stream`` is a terminal (a stream without ``isatty``, or closed, is not)."""
    try:
        return stream.isatty()
    except (AttributeError, ValueError):       # no isatty, or a closed stream
        return False


def animate(scene, path=None, frames_dir=None, *, workers: int | None = None, progress=None,
            frames_out: list | None = None) -> str:
    """Render ``scene.animation``: the animated SVG text, written to ``path``
    and/or as numbered frames in ``frames_dir`` if given (``frames_out``, a
    list, receives each frame's SVG text)."""
    animation = scene.animation or Animation(frames=1)
    if path is not None:
        check_output(path)
    if frames_dir is not None:
        folder = check_folder(frames_dir)
    texts = render_frames(frame_scenes(scene, animation), workers, progress)
    text = animated_svg(texts, animation, scene.canvas.title)
    if frames_out is not None:
        frames_out.extend(texts)
    if frames_dir is not None:
        make_folder(folder)
        digits = max(3, len(str(len(texts) - 1)))
        for k, frame in enumerate(texts):
            write_atomic(folder / f"frame-{k:0{digits}d}.svg", frame.encode("utf-8"))
    if path is not None:
        write_output(text, path)
    return text
