"""Start-up: fresh interpreters importing numpy, svgfacets, and running ``--version``.

    python benchmarks/startup.py            # 15 interleaved rounds; prints a Markdown table
    python benchmarks/startup.py --rounds 31

Each round starts one process per command, in turn, so that the machine's
load hits them alike; the table gives the medians and the ratios to
``python -c "import numpy"`` (issue 23's targets: ``import svgfacets`` adds
at most 0.05 s to numpy's import, ``--version`` takes at most 1.5x it). The
bytecode is cached as an install leaves it: a warm-up round writes it
(``PYTHONDONTWRITEBYTECODE`` is dropped from the children's environment).
Run it against an installed copy (``pip install .``) or the checkout; the
first line says which was imported.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

COMMANDS = {
    "python -c pass": ["-c", "pass"],
    "import numpy": ["-c", "import numpy"],
    "import svgfacets": ["-c", "import svgfacets"],
    "svgfacets --version": ["-c", "import sys; sys.argv = ['svgfacets', '--version']; "
                                  "from svgfacets.cli import main; main()"],
    "import svgfacets; svgfacets.Scene": ["-c", "import svgfacets; svgfacets.Scene"],
    "render the seed figure (to memory)": ["-c", "import svgfacets; svgfacets.render(svgfacets.seed_scene())"],
}


def main() -> None:
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--rounds", type=int, default=15)
    rounds = options.parse_args().rounds
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    where = subprocess.run([sys.executable, "-c", "import svgfacets; print(svgfacets.__file__)"], env=env,
                           capture_output=True, text=True, check=True).stdout.strip()
    times = {name: [] for name in COMMANDS}
    for round_ in range(rounds + 1):                    # round 0: the warm-up that writes the bytecode
        for name, argv in COMMANDS.items():
            started = time.perf_counter()
            subprocess.run([sys.executable, *argv], env=env, check=True, stdout=subprocess.DEVNULL)
            if round_:
                times[name].append(time.perf_counter() - started)
    medians = {name: statistics.median(values) for name, values in times.items()}
    base, bare = medians["import numpy"], medians["python -c pass"]
    print(f"svgfacets from {where}; {rounds} rounds, medians; Python {sys.version.split()[0]}\n")
    print("| process | median | / `import numpy` | beyond `import numpy` |")
    print("|---|---|---|---|")
    for name, value in medians.items():
        print(f"| `{name}` | {value * 1000:.0f} ms | {value / base:.2f}x | {(value - base) * 1000:+.0f} ms |")
    print(f"\n(an empty interpreter: {bare * 1000:.0f} ms)")


if __name__ == "__main__":
    main()
