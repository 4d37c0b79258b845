"""Colours and colour ramps.

A ramp is a ``(256, 3) uint8`` table indexed by the shading index, built the
seed's way: dark to the full colour at index 205, then towards white.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Annotated, Literal

import numpy as np

from .validate import Meaning, SceneError

#: Full colours of the named ramps (the colour reached at index 255 before
#: whitening; index 205 shows 205/255 of it).
RAMPS = {
    "red": (255, 0, 0),
    "green": (0, 255, 0),
    "blue": (40, 90, 255),
    "gray": (255, 255, 255),
    "gold": (255, 190, 40),
}

#: A colour in a field annotation.
Color = Annotated[str, Meaning("a CSS colour: a name such as 'green', '#rgb', '#rrggbb', "
                               "'rgb(r, g, b)', 'hsl(h, s%, l%)'")]

#: A ramp: one of the names of RAMPS, colours spread evenly over 0 to 255,
#: or [index, colour] stops from 0 to 255 (:func:`ramp`).
Ramp = Literal[tuple(RAMPS)] | tuple[Color, ...] | tuple[tuple[float, Color], ...]

#: The colour spaces whose colours tinycss2 converts to sRGB.
SRGB_SPACES = ("srgb", "hsl", "hwb")

_FORMS = "a CSS colour such as 'green', '#20a020', 'rgb(32, 160, 32)' or 'hsl(120, 67%, 38%)'"


def parse_color(value, key: str = "color") -> tuple[int, int, int]:
    """Any opaque CSS colour in sRGB -> (r, g, b), read by tinycss2's CSS Color 4 parser.

    That is: the 148 named colours (case-insensitive), ``#rgb``, ``#rrggbb``
    (and ``#rgba``, ``#rrggbbaa`` with a full alpha), ``rgb()`` and
    ``rgba()`` with numbers or percentages, commas or spaces, ``hsl()``,
    ``hsla()``, ``hwb()`` and ``color(srgb r g b)``. Refused, in one line
    naming ``key``: anything else, a colour with transparency (svgfacets
    paints opaque facets), one outside sRGB (``rgb(256, 0, 0)``, which CSS
    would clip), ``currentcolor``, and spaces tinycss2 does not convert to
    sRGB (``lab()``, ``oklch()``, ``color(display-p3 ...)``). Channels are
    rounded to the nearest integer, halves up, as browsers do.

    >>> parse_color("#f80"), parse_color("hsl(120, 100%, 25%)")
    ((255, 136, 0), (0, 128, 0))
    """
    if not isinstance(value, str):
        raise SceneError(key, f"must be a colour string such as '#20a020', got {value!r}")
    result = _parse(value)
    if isinstance(result, str):
        raise SceneError(key, f"{result}, got {value!r}")
    return result


@lru_cache(maxsize=4096)
def _parse(text: str):
    """(r, g, b), or the reason ``text`` is refused (cached: ramps ask again and again)."""
    import tinycss2.color4      # on the first colour read, not at `import svgfacets`

    color = tinycss2.color4.parse_color(text)
    if color is None:
        return f"must be a colour ({_FORMS})"
    if isinstance(color, str):                   # currentcolor
        return f"must be a colour ({_FORMS}); {color} has no meaning in a scene"
    if color.space not in SRGB_SPACES:
        return (f"must be a colour in sRGB ({_FORMS}); the space {color.space} is not supported")
    if color.alpha != 1 or not _alpha_token_is_one(text):
        return "must be a colour without transparency (alpha 1: svgfacets paints opaque facets)"
    channels = color.to("srgb").coordinates
    if any(not -1e-9 <= c <= 1 + 1e-9 for c in channels):
        return ("must be a colour within sRGB, channels from 0 to 255 or 0% to 100% "
                "(CSS would clip it; svgfacets refuses it as a likely typo)")
    return tuple(min(255, max(0, math.floor(c * 255 + 0.5))) for c in channels)


def _alpha_token_is_one(text: str) -> bool:
    """tinycss2 clips an alpha such as ``rgba(1, 2, 3, 4)`` to 1: read the alpha token itself,
    the one after ``/`` (``rgb(1 2 3 / 0.5)``) or the fourth of the commas (``rgba(1, 2, 3, 0.5)``)."""
    import tinycss2

    token = tinycss2.parse_one_component_value(text)
    if token.type != "function":
        return True                                # names and hex: color.alpha says it all
    parts = [t for t in token.arguments if t.type not in ("whitespace", "comment")]
    slash = [i for i, t in enumerate(parts) if t.type == "literal" and t.value == "/"]
    if slash:
        alpha = parts[slash[0] + 1:]
    else:
        groups = [[]]
        for t in parts:
            if t.type == "literal" and t.value == ",":
                groups.append([])
            else:
                groups[-1].append(t)
        alpha = groups[3] if len(groups) == 4 else []
    if not alpha:
        return True
    (alpha,) = alpha
    return (alpha.type == "number" and alpha.value == 1) or (alpha.type == "percentage" and alpha.value == 100)


def hex_color(rgb) -> str:
    return "#%02x%02x%02x" % tuple(int(c) for c in rgb)


def css_color(value: str, key: str = "color") -> str:
    """Any accepted colour written as '#rrggbb'."""
    return hex_color(parse_color(value, key))


def hex_table(ramp: np.ndarray) -> np.ndarray:
    """``(256,)`` array of '#rrggbb' strings for a ramp, formatted once."""
    return np.array(["#%02x%02x%02x" % tuple(c) for c in ramp.tolist()])


def named_ramp(full) -> np.ndarray:
    """The seed's ramp for a full colour: ``i * full / 255`` below 205, then whitening.

    For red, ``(255, 0, 0)``, this is the seed's ``rgb(i, 0, 0)`` and, from
    205 on, the intended ``rgb(i, 5*(i-205), 5*(i-205))`` (the listing's
    ``5*i`` overflows a byte), ending at ``rgb(255, 250, 250)``.
    """
    full = np.asarray(full, dtype=float)
    index = np.arange(256, dtype=float)[:, None]
    base = index * full / 255.0
    whiten = np.clip(index - 205, 0, None) * (255.0 - full) / 51.0
    return np.clip(np.rint(base + whiten), 0, 255).astype(np.uint8)


def ramp(spec, key: str = "ramp") -> np.ndarray:
    """A ``(256, 3) uint8`` ramp from a name or a list of colour stops.

    ``spec`` is one of the names in :data:`RAMPS`, a list of colours spread
    evenly over 0..255, or a list of ``[index, colour]`` pairs (indices
    increasing from 0 to 255); colours in between are interpolated linearly.
    """
    if isinstance(spec, str):
        if spec not in RAMPS:
            raise SceneError(key, f"must be one of {', '.join(map(repr, RAMPS))} or a list of colour stops, got {spec!r}")
        return named_ramp(RAMPS[spec])
    if isinstance(spec, (list, tuple)) and len(spec) >= 2:
        if all(isinstance(s, str) for s in spec):
            at = np.linspace(0, 255, len(spec))
            colors = [parse_color(s, f"{key}[{i}]") for i, s in enumerate(spec)]
        elif all(isinstance(s, (list, tuple)) and len(s) == 2 for s in spec):
            at = []
            for i, (where, _) in enumerate(spec):
                if isinstance(where, bool) or not isinstance(where, (int, float)) or not 0 <= where <= 255:
                    raise SceneError(f"{key}[{i}][0]", f"must be an index from 0 to 255, got {where!r}")
                at.append(float(where))
            at = np.asarray(at)
            if at[0] != 0 or at[-1] != 255 or np.any(np.diff(at) <= 0):
                raise SceneError(key, "stop indices must increase from 0 to 255")
            colors = [parse_color(c, f"{key}[{i}][1]") for i, (_, c) in enumerate(spec)]
        else:
            raise SceneError(key, "must be a list of colours or of [index, colour] pairs")
        colors = np.asarray(colors, dtype=float)
        index = np.arange(256)
        table = np.stack([np.interp(index, at, colors[:, c]) for c in range(3)], axis=1)
        return np.rint(table).astype(np.uint8)
    raise SceneError(key, f"must be a ramp name or a list of at least two colour stops, got {spec!r}")
