"""Peak memory of renders, each in a fresh process (ru_maxrss).

Run from the repository root: ``python benchmarks/bench_memory.py``. The
scenes: the 300 x 300 sphere, the largest gallery scene (by facets), and
a sphere at the default facet budget (2,000,000 facets), which must stay
within 2 GB. Writes benchmarks/memory.md too.
"""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

CHILD = r"""
import json, resource, sys, time
import svgfacets
kind, value = sys.argv[1], sys.argv[2]
if kind == "sphere":
    m, p = (int(v) for v in value.split("x"))
    scene = svgfacets.seed_scene().replace(shapes=(svgfacets.sphere(meridians=m, parallels=p),))
else:
    scene = svgfacets.load_scene(value)
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
stats = svgfacets.Stats()
started = time.perf_counter()
text = svgfacets.render(scene, stats=stats)
seconds = time.perf_counter() - started
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"facets": stats.facets, "peak_mb": peak / 1024, "import_mb": before / 1024,
                  "seconds": seconds, "bytes": len(text.encode())}))
"""


def measure(kind, value):
    out = subprocess.run([sys.executable, "-c", CHILD, kind, value], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def main():
    gallery = sorted((ROOT / "gallery").glob("*.toml"))
    import svgfacets
    # Facets as made (tolerances resolved): a shape's own facet_count() is that of its
    # default counts in tolerance mode.
    largest = max(gallery, key=lambda p: svgfacets.prepare(svgfacets.load_scene(p)).made)
    cases = [("sphere 150 x 150 (default)", "sphere", "150x150"),
             ("sphere 300 x 300", "sphere", "300x300"),
             (f"largest gallery scene ({largest.stem})", "file", str(largest)),
             ("sphere at the facet budget (1414 x 1412)", "sphere", "1414x1412")]
    lines = ["# Peak memory", "", "Each render in a fresh process; peak resident memory (ru_maxrss), "
             "including about the interpreter and numpy's own share (the import line).", "",
             "| scene | facets | peak MB | after imports MB | seconds | SVG bytes |",
             "|---|---:|---:|---:|---:|---:|"]
    for name, kind, value in cases:
        result = measure(kind, value)
        lines.append(f"| {name} | {result['facets']:,} | {result['peak_mb']:.0f} | {result['import_mb']:.0f} | "
                     f"{result['seconds']:.2f} | {result['bytes']:,} |")
        print(lines[-1], flush=True)
    (ROOT / "benchmarks" / "memory.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
