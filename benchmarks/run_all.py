"""Run every benchmark script ``benchmarks/bench_*.py`` in turn (``make bench``), each in a
process of its own, so that one's state (a pinned core, numba's compiled code, a cluster)
does not reach the next."""

import subprocess
import sys
from pathlib import Path

if __name__ == "__main__":
    here = Path(__file__).resolve().parent
    for script in sorted(here.glob("bench_*.py")):
        print(f"== {script.name}", flush=True)
        subprocess.run([sys.executable, str(script)], check=True)
