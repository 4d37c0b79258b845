"""Figures for documents, notebooks and test suites: :func:`figure`.

A :class:`Figure` holds one rendered picture (a scene rendered once, or any
SVG text, such as an animation) and shows itself in notebooks
(``_repr_svg_``, ``_repr_png_``, ``_repr_mimebundle_``). Its
:meth:`Figure.savefig` takes matplotlib's arguments, so that code written
for matplotlib figures, pytest-mpl's ``@pytest.mark.mpl_image_compare``
among them, saves an svgfacets figure unchanged.

>>> import svgfacets
>>> fig = svgfacets.figure(svgfacets.Scene([svgfacets.sphere(meridians=8, parallels=4)]))
>>> fig.svg.startswith("<?xml"), fig.size
(True, (800, 800))
"""

from __future__ import annotations

import io
import numbers
import os
import re
from pathlib import Path

from . import paint, svg
from .render import XML_HEADER, picture
from .scene import Scene
from .writer import OutputError, check_raster, encode, write_atomic

#: The formats :meth:`Figure.savefig` writes, by the name matplotlib uses.
SAVEFIG_FORMATS = ("png", "pdf", "svg")

#: Pixels per inch of an SVG px (CSS): ``savefig(dpi=96)`` is the figure's own size.
PX_PER_INCH = 96.0

#: matplotlib's ``savefig`` keywords that change nothing here: the figure
#: is already its own size with its own background, and its files carry no
#: date or software stamp (so ``metadata`` such as pytest-mpl's
#: ``{"Software": None}`` has nothing to remove).
IGNORED = ("bbox_inches", "pad_inches", "metadata", "facecolor", "edgecolor", "backend", "orientation",
           "papertype", "bbox_extra_artists", "pil_kwargs")

MIME_SVG, MIME_PNG = "image/svg+xml", "image/png"


class Figure:
    """One picture: the SVG text of a rendered scene (rendered once, when
    first needed; its PNG and PDF painted from the picture, :mod:`svgfacets.paint`)
    or SVG text given as is (converted by cairosvg).

    ``dpi``: raster pixels per inch of the PNG that notebooks are shown and
    :meth:`savefig` writes by default; 96 gives one PNG pixel per SVG px.
    """

    def __init__(self, source, *, dpi: float = PX_PER_INCH):
        self._picture = None
        if isinstance(source, Scene):
            self.scene, self._svg = source, None
        elif isinstance(source, (str, bytes)) and _looks_like_svg(source):
            self.scene = None
            self._svg = source.decode("utf-8") if isinstance(source, bytes) else source
        else:
            raise TypeError(f"figure: expected a Scene or SVG text, got {type(source).__name__}")
        self.dpi = _check_dpi(dpi)

    @property
    def svg(self) -> str:
        """The SVG text (the scene is rendered on first use, then kept)."""
        if self._svg is None:
            self._picture = picture(self.scene)
            self._svg = XML_HEADER + svg.to_svg(self._picture)
        return self._svg

    @property
    def size(self) -> tuple[int, int]:
        """``(width, height)`` in SVG px, from the root element."""
        head = self.svg[:4096]
        found = [re.search(rf'<svg\b[^>]*?\b{key}="([0-9.]+)(?:px)?"', head, re.S) for key in ("width", "height")]
        if None in found:
            raise ValueError("figure: the SVG's root gives no width and height in px")
        return tuple(int(round(float(match.group(1)))) for match in found)

    def to_bytes(self, format: str = "svg", dpi: float | None = None) -> bytes:
        """The figure as SVG, PNG (at ``dpi``, by default the figure's) or PDF bytes."""
        fmt = _check_format(format)
        scale = _check_dpi(self.dpi if dpi is None else dpi) / PX_PER_INCH
        text = self.svg
        if self._picture is None or fmt == "svg":         # SVG text given as is: cairosvg converts it
            return encode(text, f".{fmt}", scale)
        if fmt == "png":
            check_raster(*self.size, scale)
        return paint.encode(self._picture, f".{fmt}", scale)      # a scene's picture, painted

    def savefig(self, fname, *, transparent=None, dpi="figure", format=None, **kwargs) -> None:
        """Save the figure, as matplotlib's ``Figure.savefig`` does.

        ``fname``: a path or a file object (binary; SVG also to a text
        stream). ``format``: ``"svg"``, ``"png"`` or ``"pdf"``; without it
        the path's extension, or PNG (then ``.png`` is added to a path that
        has no extension, as matplotlib does; a file object gets PNG).
        ``dpi``: raster pixels per inch of a PNG (``"figure"`` or ``None``:
        the figure's ``dpi``; 96 is one pixel per SVG px); ignored for the
        vector formats. ``transparent=True`` is refused (the figure paints
        its own background, ``Canvas.background``). The other keywords of
        matplotlib's signature (:data:`IGNORED`: ``bbox_inches``,
        ``pad_inches``, ``metadata``, ...) are accepted and change nothing;
        any other keyword is a ``TypeError``. Paths are written atomically.
        """
        unknown = sorted(set(kwargs) - set(IGNORED))
        if unknown:
            raise TypeError(f"savefig: unexpected keyword {unknown[0]!r} "
                            f"(accepted: transparent, dpi, format, {', '.join(IGNORED)})")
        if transparent:
            raise ValueError("savefig: transparent=True is not supported (the figure paints its own "
                             "background: set Canvas.background)")
        resolution = self.dpi if dpi in (None, "figure") else _check_dpi(dpi)
        is_path = isinstance(fname, (str, os.PathLike))
        if format is None:
            suffix = Path(os.fspath(fname)).suffix.lower().lstrip(".") if is_path else ""
            if suffix:
                format = suffix
            else:
                format = "png"
                if is_path:
                    fname = f"{os.fspath(fname)}.png"
        fmt = _check_format(format)
        payload = self.to_bytes(fmt, resolution)
        if not is_path:
            _write_stream(fname, payload, fmt)
            return
        target = Path(os.fspath(fname))
        folder = target.parent if str(target.parent) else Path(".")
        if target.is_dir():
            raise OutputError(f"{target}: is a directory")
        if not folder.is_dir():
            raise OutputError(f"{target}: directory {str(folder)!r} does not exist")
        try:
            write_atomic(target, payload)
        except OSError as error:
            raise OutputError(f"{target}: cannot be written ({error.strerror or error})") from None

    # Notebook hooks (IPython / Jupyter)

    def _repr_svg_(self) -> str:
        return self.svg

    def _repr_png_(self):
        data = self.to_bytes("png")
        if self.dpi == PX_PER_INCH:
            return data
        width, height = self.size                  # shown at the figure's size, sharper
        return data, {"width": width, "height": height}

    def _repr_mimebundle_(self, include=None, exclude=None):
        """SVG and PNG (for untrusted notebooks and previews that strip SVG),
        only those ``include`` names (when given) and ``exclude`` does not;
        the PNG is rasterised only when it is asked for."""
        wanted = [mime for mime in (MIME_SVG, MIME_PNG)
                  if (not include or mime in include) and not (exclude and mime in exclude)]
        data, metadata = {}, {}
        for mime in wanted:
            if mime == MIME_SVG:
                data[mime] = self.svg
            else:
                png = self._repr_png_()
                if isinstance(png, tuple):
                    png, metadata[mime] = png
                data[mime] = png
        return (data, metadata) if metadata else data

    def __repr__(self) -> str:
        what = "scene" if self.scene is not None else "SVG"
        return f"<svgfacets.Figure of a {what}, dpi {self.dpi:g}>"


def figure(source, *, dpi: float = PX_PER_INCH) -> Figure:
    """A :class:`Figure` of a :class:`~svgfacets.scene.Scene` or of SVG text
    (for example an animation from :func:`svgfacets.animation.animate`)."""
    return Figure(source, dpi=dpi)


def _looks_like_svg(source) -> bool:
    head = source[:512].lstrip()
    return head.startswith(b"<" if isinstance(source, bytes) else "<")


def _check_format(format) -> str:
    fmt = str(format).lower().lstrip(".")
    if fmt not in SAVEFIG_FORMATS:
        raise ValueError(f"savefig: format {format!r} is not supported (supported formats: "
                         f"{', '.join(SAVEFIG_FORMATS)})")
    return fmt


def _check_dpi(dpi) -> float:
    if isinstance(dpi, bool) or not isinstance(dpi, numbers.Real) or not 0 < dpi <= 32 * PX_PER_INCH:
        raise ValueError(f"dpi: must be a number > 0 and <= {32 * PX_PER_INCH:g}, got {dpi!r}")
    return float(dpi)


def _write_stream(stream, payload: bytes, fmt: str) -> None:
    if not hasattr(stream, "write"):
        raise TypeError(f"savefig: fname must be a path or a file object, got {type(stream).__name__}")
    if isinstance(stream, io.TextIOBase):
        if fmt != "svg":
            raise ValueError(f"savefig: {fmt} needs a binary file object, got a text stream")
        stream.write(payload.decode("utf-8"))
    else:
        stream.write(payload)
