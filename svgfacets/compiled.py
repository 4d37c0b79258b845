"""Which code runs a stage: the numpy functions, or their compiled kernels (numba).

:func:`kernels` is the one switch (``SVGFACETS_KERNELS``) for every
compiled stage: the subtraction of :mod:`svgfacets.hidden`
(``hidden_kernels``), the pair constraints of :mod:`svgfacets.visibility`
(``visibility_kernels``) and the separating-axis test of
:func:`svgfacets.pairs.overlap_pairs` (``pairs_kernels``). It lives apart
from those stages so that the lowest of them (``pairs``, which ``hidden``
imports) can ask it too; ``hidden.kernels`` is the same function.
"""

from __future__ import annotations

import os
import sys

#: With ``SVGFACETS_KERNELS=auto`` (the default), the subtraction runs
#: compiled (:mod:`svgfacets.hidden_kernels`, numba) from this many
#: occluding pairs on, where it saves more than loading numba costs (about
#: 1 s in a fresh process: benchmarks/kernels.md) ...
KERNEL_PAIRS = 50_000
#: ... or from this many once an earlier stage of the process has loaded it.
KERNEL_PAIRS_LOADED = 1_000


def kernels(size, name="hidden_kernels"):
    """The compiled kernels for a stage of ``size`` pairs, or None for the numpy code.

    ``name`` is the kernels' module: ``hidden_kernels`` (the subtraction of
    :mod:`svgfacets.hidden`, ``size`` its occluding pairs), ``visibility_kernels`` (the pair
    constraints of :mod:`svgfacets.visibility`) or ``pairs_kernels`` (the
    separating-axis test of :func:`svgfacets.pairs.overlap_pairs`, ``size``
    its candidates over :data:`svgfacets.pairs.CANDIDATES_PER_PAIR`).

    ``SVGFACETS_KERNELS`` chooses: ``numpy``, ``numba`` (an error if numba is
    missing), or ``auto`` (the default): numba when it is installed and
    ``size`` is at least :data:`KERNEL_PAIRS` (:data:`KERNEL_PAIRS_LOADED`
    when the kernels are loaded already). Both give the same bytes; the
    numpy functions are the reference.
    """
    choice = os.environ.get("SVGFACETS_KERNELS", "auto").strip().lower() or "auto"
    if choice not in ("numpy", "numba", "auto"):
        raise ValueError(f"SVGFACETS_KERNELS is numpy, numba or auto, not {choice!r}")
    loaded = sys.modules.get(__name__.rpartition(".")[0] + ".hidden_kernels")
    if choice == "numpy" or (choice == "auto" and size < (KERNEL_PAIRS_LOADED if loaded else KERNEL_PAIRS)):
        return None
    try:
        if name == "visibility_kernels":
            from . import visibility_kernels as module
        elif name == "pairs_kernels":
            from . import pairs_kernels as module
        else:
            from . import hidden_kernels as module
    except ImportError as error:
        if choice == "numba":
            raise ImportError(f"SVGFACETS_KERNELS=numba needs numba ({error}): pip install 'svgfacets[fast]'") from None
        return None
    return module
