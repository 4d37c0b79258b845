"""The ``svgfacets`` command: render a scene, or regenerate the gallery."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
import traceback
import warnings
from pathlib import Path

from . import __version__
from .writer import (FORMATS, OutputError, check_folder, check_output, check_raster, make_folder, write_atomic,
                     write_output)

# Each command imports the pipeline it runs (numpy, the shapes, svgwrite) when it runs:
# `svgfacets --version` and `--help` load none of it.

MAX_SCALE = 32.0


def parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(
        prog="svgfacets",
        description="Shaded 3D facet scenes as SVG (PNG/PDF through cairosvg).",
    )
    top.add_argument("--version", action="version", version=f"svgfacets {__version__}")
    commands = top.add_subparsers(dest="command", metavar="COMMAND")
    run = commands.add_parser("render", help="render TOML scenes (default: the seed's figure)",
                              description="Render SCENE.toml (default: the seed's sphere, ground "
                                          "and shadow) to SVG, PNG or PDF, chosen by extension. "
                                          "Several scenes and -o DIR/ render them in parallel, "
                                          "each to DIR/<stem>.svg (or --format's); a bad scene "
                                          "gets its one-line error (exit status 2) and the others "
                                          "are written.")
    run.add_argument("scene", nargs="*", help="TOML scene (or mesh) files (omit for the seed's figure)")
    run.add_argument("-o", "--output", default="-",
                     help="output .svg, .png or .pdf (default: SVG on stdout), or DIR/ for a batch")
    run.add_argument("--scale", type=float, default=1.0, help="PNG pixels per SVG px (default 1)")
    run.add_argument("--format", choices=[s[1:] for s in FORMATS], default=None,
                     help="a batch's output format (default svg)")
    run.add_argument("--workers", type=int, default=None, metavar="N",
                     help="a batch's processes (default: one per core)")
    run.add_argument("--allow-read", action="append", default=[], metavar="DIR",
                     help="let the scenes read files (file, data, values) from DIR and below too; "
                          "by default a scene reads only from its own folder (repeatable)")
    run.add_argument("-v", "--verbose", action="store_true", help="print what the render did")
    run.add_argument("--debug", action="store_true", help="show tracebacks")
    anim = commands.add_parser("animate", help="render a scene's [animation] as an animated SVG",
                               description="Render the frames of SCENE.toml's [animation] table in "
                                           "parallel, as one animated SVG (-o) and/or numbered SVG "
                                           "frames (--frames DIR).")
    anim.add_argument("scene", help="a TOML scene file with an [animation] table")
    anim.add_argument("-o", "--output", help="the animated SVG")
    anim.add_argument("--frames", metavar="DIR", help="also write frame-000.svg, frame-001.svg, ... here")
    anim.add_argument("--workers", type=int, default=None, help="processes (default: one per core)")
    anim.add_argument("--allow-read", action="append", default=[], metavar="DIR",
                      help="let the scene read files from DIR and below too (repeatable)")
    anim.add_argument("--debug", action="store_true", help="show tracebacks")
    gallery = commands.add_parser("gallery", help="regenerate every gallery figure",
                                  description="Render every gallery scene to SVG and a PNG preview.")
    gallery.add_argument("names", nargs="*", metavar="NAME",
                         help="only these figures (their file names, with or without .toml; default: all)")
    gallery.add_argument("-o", "--output", default="gallery", help="output directory (default: gallery)")
    gallery.add_argument("--debug", action="store_true", help="show tracebacks")
    comp = commands.add_parser("compare", help="compare two renders: silhouettes, shading, a diff image",
                               description="Compare picture B with picture A (SVG or 8-bit RGB/RGBA PNG "
                                           "files) and print the metrics. SVGs are rasterised at their "
                                           "own size, B at A's when the sizes differ. Exit status 1 when "
                                           "--tolerance is given and the worst metric exceeds it.")
    comp.add_argument("a", metavar="A", help="the reference picture (.svg or .png)")
    comp.add_argument("b", metavar="B", help="the picture compared with it (.svg or .png)")
    comp.add_argument("--diff", metavar="DIFF.png", help="write a diff image: A in grey, differing pixels in red")
    comp.add_argument("--tolerance", type=float, metavar="T",
                      help="fail (exit 1) when worst > T: the larger of the outlines' Hausdorff "
                           "distance in px and the 95th percentile of the shading difference in "
                           "percent of full scale")
    comp.add_argument("--background", metavar="COLOR",
                      help="the background colour (default: the most common border colour of each picture)")
    comp.add_argument("--json", action="store_true",
                      help="print the metrics as one JSON object instead of the table (same exit status)")
    comp.add_argument("--debug", action="store_true", help="show tracebacks")
    schema = commands.add_parser("schema", help="print the JSON Schema of scene files (for TOML editors)",
                                 description="Print the JSON Schema (draft 2020-12) of scene files, "
                                             "generated from the scene's definitions, for editors "
                                             "(Taplo, Even Better TOML) to validate and complete them.")
    schema.add_argument("-o", "--output", metavar="FILE.json", help="write it to this file instead")
    schema.add_argument("--debug", action="store_true", help="show tracebacks")
    bench = commands.add_parser("bench", help="measure speed against error; write a Markdown report and a plot",
                                description="Measure, in one run, render time (medians of interleaved "
                                            "runs), bytes, facets and errors against the exact picture: a "
                                            "tessellation sweep of a sphere and a torus, every gallery "
                                            "scene, the dot-grid against the polygon shadow, the painter "
                                            "against the exact order, and the coordinate precision. Writes "
                                            "DIR/speed_vs_error.md and, with matplotlib ('.[bench]'), "
                                            "DIR/speed_vs_error.png. About 2-3 minutes; --quick about 1.")
    bench.add_argument("-o", "--output", default=".", metavar="DIR", help="output directory (default: .)")
    bench.add_argument("--quick", action="store_true",
                       help="levels 8 to 256, 3 timing runs, no 800 x 800 tori")
    bench.add_argument("--levels", nargs="+", metavar="N",
                       help="the sweep's levels, 4 to 1024 (default: 8 16 32 64 128 256 512)")
    bench.add_argument("--runs", metavar="N", help="timed runs per measurement, 1 to 101 (default 5; 3 with --quick)")
    bench.add_argument("--debug", action="store_true", help="show tracebacks")
    return top


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    if args.command is None:
        parser().print_help()
        return 2
    from .validate import SceneError

    try:
        if args.command == "render":
            return render_command(args)
        if args.command == "animate":
            return animate_command(args)
        if args.command == "compare":
            return compare_command(args)
        if args.command == "bench":
            return bench_command(args)
        if args.command == "schema":
            return schema_command(args)
        return gallery_command(args)
    except (SceneError, OutputError) as error:
        if args.debug:
            traceback.print_exc()
        print(f"svgfacets: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:                  # the system's refusal not met by a check: still one line
        if args.debug:
            traceback.print_exc()
        where = f"{error.filename}: " if error.filename else ""
        print(f"svgfacets: error: {where}{error.strerror or error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("svgfacets: interrupted; no file written", file=sys.stderr)
        return 130


def render_command(args) -> int:
    from . import batch
    from .ordering import PairBudgetWarning
    from .render import Stats, render
    from .scene import seed_scene
    from .validate import SceneError

    if not (math.isfinite(args.scale) and 0 < args.scale <= MAX_SCALE):
        raise OutputError(f"--scale: must be a number > 0 and <= {MAX_SCALE}, got {args.scale}")
    if len(args.scene) > 1 or batch.is_folder_output(args.output):
        return batch_command(args)
    for option, value in (("--format", args.format), ("--workers", args.workers)):
        if value is not None:
            raise OutputError(f"{option}: only for a batch (several scenes, or -o DIR/); "
                              "one scene's format follows the extension of -o")
    args.scene = args.scene[0] if args.scene else None
    to_stdout = args.output == "-"
    if not to_stdout:
        check_output(args.output)
    # a scene file, or a model straight from its file on a default scene (as a batch reads it)
    scene = batch.load(args.scene, tuple(args.allow_read)) if args.scene else seed_scene()
    if not to_stdout and Path(args.output).suffix.lower() == ".png":
        check_raster(scene.canvas.width, scene.canvas.height, args.scale)
    stats = Stats()
    started = time.perf_counter()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", PairBudgetWarning)
            text = render(scene, None if to_stdout else args.output, stats=stats, scale=args.scale)
    except SceneError as error:               # found while rendering: name the file too
        raise SceneError(error.key, error.message, error.file or args.scene) from None
    for warning in caught:                    # the picture is written; say what it gave up
        if issubclass(warning.category, PairBudgetWarning):
            print(f"svgfacets: warning: {warning.message}", file=sys.stderr)
        else:
            warnings.warn_explicit(warning.message, warning.category, warning.filename, warning.lineno)
    if to_stdout:
        write_stdout(text)
    if args.verbose:
        clipped = f"{stats.clipped} behind the near plane, " if stats.clipped else ""
        print(f"svgfacets: {stats.facets} facets, {stats.dropped} zero-area dropped, {clipped}"
              f"{stats.culled} culled, {stats.hidden} hidden, {stats.drawn} drawn in {stats.paths} paths; "
              f"order: {stats.order}; {len(text.encode()):,} bytes of SVG; "
              f"{time.perf_counter() - started:.3f} s", file=sys.stderr)
        for i, shape in enumerate(scene.shapes):
            if hasattr(shape, "notes"):
                print(f"svgfacets: shape[{i}] mesh: {shape.notes()}", file=sys.stderr)
    return 0


def write_stdout(text: str) -> None:
    """``text`` on standard output, or one :class:`OutputError` line when it cannot
    be written (a full device, a closed pipe); the interpreter's own flush at
    exit then has nothing left to fail on."""
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except OSError as error:
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        raise OutputError(f"standard output: cannot be written ({error.strerror or 'an error'})") from None


def batch_command(args) -> int:
    """Several scenes (or -o DIR/): each to DIR/<stem>.<format>, in parallel; exit 2 if any failed."""
    from . import batch
    from .animation import is_terminal

    if not args.scene:
        raise OutputError(f"{args.output}: a folder output needs the scene files to render into it")
    if args.output == "-" or not batch.is_folder_output(args.output) and not Path(args.output).is_dir():
        raise OutputError(f"{args.output}: several scenes are written to a folder: give -o DIR/")
    if args.workers is not None and args.workers < 1:
        raise OutputError(f"--workers: must be >= 1, got {args.workers}")
    jobs = batch.plan(args.scene, args.output, f".{args.format or 'svg'}", args.scale, tuple(args.allow_read))
    make_folder(args.output)
    workers = batch.worker_count(args.workers, len(jobs))
    started = time.perf_counter()
    try:
        outcomes = batch.run(jobs, workers, batch.progress_bar(sys.stderr))
        interrupted = None
    except batch.Interrupted as stop:
        outcomes, interrupted = stop.outcomes, stop
        if is_terminal(sys.stderr):
            print(file=sys.stderr)            # end the progress bar's line
    for outcome in outcomes:                  # in the order given, whatever finished first
        for note in outcome.warnings:
            print(f"svgfacets: warning: {note}", file=sys.stderr)
        if outcome.error is not None:
            if args.debug and outcome.crash:
                print(outcome.crash, end="", file=sys.stderr)
            print(f"svgfacets: error: {outcome.error}", file=sys.stderr)
        elif args.verbose:
            print(f"svgfacets: {outcome.job.source} -> {outcome.job.target}: "
                  f"{outcome.size:,} bytes of SVG; {outcome.seconds:.3f} s", file=sys.stderr)
    seconds = time.perf_counter() - started
    if interrupted is not None:
        missing = ", ".join(job.source for job in interrupted.missing)
        print(f"svgfacets: interrupted: {len(interrupted.written)} of {len(jobs)} scenes written to "
              f"{args.output}; not written: {missing}", file=sys.stderr)
        return 130
    print(batch.summary(outcomes, args.output, workers, seconds), file=sys.stderr)
    if any(o.crash for o in outcomes):
        return 1
    return 2 if any(o.error for o in outcomes) else 0


def animate_command(args) -> int:
    from .animation import animate, is_terminal, progress_bar
    from .scene import load_scene
    from .validate import SceneError

    if args.output is None and args.frames is None:
        raise OutputError("animate: give -o OUT.svg and/or --frames DIR")
    if args.output is not None and Path(args.output).suffix.lower() != ".svg":
        raise OutputError(f"{args.output}: an animation is written as .svg")
    if args.workers is not None and args.workers < 1:
        raise OutputError(f"--workers: must be >= 1, got {args.workers}")
    if args.frames is not None:
        check_folder(args.frames)
    scene = load_scene(args.scene, tuple(args.allow_read))
    if scene.animation is None:
        raise SceneError("animation", "the scene has no [animation] table", args.scene)
    try:
        animate(scene, args.output, args.frames, workers=args.workers,
                progress=progress_bar if is_terminal(sys.stderr) else None)   # logs: no bar, no \r
    except SceneError as error:
        raise SceneError(error.key, error.message, error.file or args.scene) from None
    return 0


def gallery_command(args) -> int:
    from .animation import animate, strip
    from .render import render
    from .scene import gallery_scenes, load_scene

    scenes = gallery_scenes()
    if not scenes:
        raise OutputError("gallery: no gallery scenes found (is the package installed whole?)")
    if args.names:
        known = {path.stem: path for path in scenes}
        unknown = [name for name in args.names if name.removesuffix(".toml") not in known]
        if unknown:
            raise OutputError(f"gallery: no figure named {unknown[0]!r}; the figures are "
                              + ", ".join(sorted(known)))
        scenes = [known[name.removesuffix(".toml")] for name in dict.fromkeys(args.names)]
    folder = make_folder(args.output)
    for number, path in enumerate(scenes, 1):
        started = time.perf_counter()
        print(f"[{number}/{len(scenes)}] {path.stem} ...", end="", file=sys.stderr, flush=True)
        scene = load_scene(path)
        if scene.animation is not None:
            # An animation: the playing SVG, and a strip of frames as the preview.
            frames = []
            text = animate(scene, folder / f"{path.stem}.svg", frames_out=frames)
            write_output(strip(frames, title=scene.canvas.title), folder / f"{path.stem}.png")
        else:
            text = render(scene, folder / f"{path.stem}.svg")
            write_output(text, folder / f"{path.stem}.png")
        print(f" {len(text.encode()):,} bytes, {time.perf_counter() - started:.2f} s", file=sys.stderr)
    return 0


def compare_command(args) -> int:
    from .measure import metrics

    if args.tolerance is not None and not (math.isfinite(args.tolerance) and args.tolerance >= 0):
        raise OutputError(f"--tolerance: must be a number >= 0, got {args.tolerance}")
    if args.diff is not None:
        if Path(args.diff).suffix.lower() != ".png":
            raise OutputError(f"{args.diff}: the diff image is written as .png")
        check_output(args.diff)
    background = None
    if args.background is not None:
        try:
            background = metrics.background_rgba(args.background)
        except ValueError as error:
            raise OutputError(f"--background: {str(error).removeprefix('background: ')}") from None
    try:
        a, b = metrics.pair(Path(args.a), Path(args.b))
        result = metrics.compare(a, b, background=background, tolerance=args.tolerance)
        image = metrics.diff_image(a, b) if args.diff is not None else None
    except OSError as error:
        raise OutputError(f"{error.filename or args.a}: cannot be read ({error.strerror or error})") from None
    except ValueError as error:
        raise OutputError(str(error)) from None
    if image is not None:
        try:
            metrics.write_png(args.diff, image)
        except OSError as error:
            raise OutputError(f"{args.diff}: cannot be written ({error.strerror or error})") from None
    if args.json:
        print(comparison_json(result, args))
    else:
        print(result.table())
    return 1 if args.tolerance is not None and not result.ok() else 0


def comparison_json(result, args) -> str:
    """``compare --json``: the metrics of :meth:`Comparison.as_dict` (an
    infinite Hausdorff distance, one picture empty, as ``null``), the inputs
    and the diff image, as one line of strict JSON."""
    record = {name: (None if isinstance(value, float) and math.isinf(value) else value)
              for name, value in result.as_dict().items()}
    record.update(a=str(args.a), b=str(args.b), diff=args.diff)
    return json.dumps(record, sort_keys=True, allow_nan=False)


def schema_command(args) -> int:
    from .schema import schema_text

    text = schema_text()
    if args.output is None:
        sys.stdout.write(text)
        return 0
    target = Path(args.output)
    if target.is_dir():
        raise OutputError(f"{target}: is a directory")
    if not (target.parent if str(target.parent) else Path(".")).is_dir():
        raise OutputError(f"{target}: directory {str(target.parent)!r} does not exist")
    write_atomic(target, text.encode("utf-8"))
    return 0


def bench_command(args) -> int:
    """``svgfacets bench``: check the arguments, measure (progress on stderr), write the files."""
    from .measure import bench

    config = bench.config(args.quick, args.levels, args.runs)
    folder = bench.check_folder(args.output)
    report = bench.run(config)
    written = bench.write(report, folder)
    if report.png is None:
        print("svgfacets bench: matplotlib is not installed: plot skipped (pip install '.[bench]')",
              file=sys.stderr)
    print(f"svgfacets bench: wrote {', '.join(map(str, written))} in {report.seconds:.0f} s", file=sys.stderr)
    return 0
