"""Cold start of `softridge theta`: wall time of fresh processes, and where the import time goes.

Runs, N times each and interleaved (so that load from other processes hits both alike):
  * the installed console script  ``<venv>/bin/softridge theta``
  * ``python -m softridge theta`` and ``python -m softridge --help``
  * with ``--compare DIR``: the same two from the source tree DIR (``PYTHONPATH=DIR``), side by side
  * ``python -c pass`` (the interpreter's own floor)
and prints min / median / max wall time, then the heaviest imports of one ``python -X importtime -m softridge
theta`` run (cumulative microseconds, top --top entries) and which heavy modules got imported at all.

With ``--callgrind`` it also counts the instructions of one run of each (``valgrind --tool=callgrind``, ~50x
slower but deterministic: the comparison to use on a loaded machine, where wall times scatter by tens of ms).

The tree under test is the one holding this file (run from its root with ``PYTHONPATH`` set to it; ``python -m``
puts the working directory first on sys.path, so every command runs from its own tree's root).

Usage:  .venv/bin/python benchmarks/cli_cold_start.py [-n 15] [--top 15] [--compare DIR] [--callgrind]
        [-- extra theta args]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]  # the source tree under test


def wall(cmd: list[str], env: dict | None = None, cwd: Path = ROOT) -> float:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, cwd=cwd)
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed: {proc.stderr.decode().strip()}")
    return dt


def importtime(args: list[str], top: int) -> list[tuple[int, int, str]]:
    proc = subprocess.run([sys.executable, "-X", "importtime", "-m", "softridge", "theta", *args],
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=ROOT,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    rows = []
    for line in proc.stderr.splitlines():
        if not line.startswith("import time:") or "cumulative" in line:
            continue
        self_us, cum_us, name = (x.strip() for x in line[len("import time:"):].split("|"))
        rows.append((int(cum_us), int(self_us), name))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-n", type=int, default=15, help="runs per command (default 15)")
    ap.add_argument("--top", type=int, default=15, help="heaviest imports to list (default 15)")
    ap.add_argument("--compare", metavar="DIR", help="another source tree to time side by side (PYTHONPATH=DIR)")
    ap.add_argument("--callgrind", action="store_true", help="also count instructions with valgrind (deterministic)")
    ap.add_argument("theta_args", nargs="*", help="extra arguments for `softridge theta` (after --)")
    opts = ap.parse_args()

    script = Path(sys.executable).with_name("softridge")
    if not script.exists():
        found = shutil.which("softridge")
        script = Path(found) if found else None
    commands = {}
    if script is not None:
        commands["console script: softridge theta"] = [str(script), "theta", *opts.theta_args]
    commands["python -m softridge theta"] = [sys.executable, "-m", "softridge", "theta", *opts.theta_args]
    commands["python -m softridge --help"] = [sys.executable, "-m", "softridge", "--help"]
    here = {**os.environ, "PYTHONPATH": str(ROOT)}
    runs = {name: (here, ROOT) for name in commands}
    if opts.compare:
        other = Path(opts.compare).resolve()
        env = {**os.environ, "PYTHONPATH": str(other)}
        for what in ("theta", "--help"):
            name = f"[{other.name}] python -m softridge {what}"
            commands[name] = [sys.executable, "-m", "softridge", what, *(opts.theta_args if what == "theta" else [])]
            runs[name] = (env, other)
    commands["python -c pass (floor)"] = [sys.executable, "-c", "pass"]
    runs["python -c pass (floor)"] = (here, ROOT)

    for name, cmd in commands.items():  # warm the OS file cache and the .pyc files
        wall(cmd, *runs[name])
    times = {name: [] for name in commands}
    for _ in range(opts.n):
        for name, cmd in commands.items():
            times[name].append(wall(cmd, *runs[name]))

    width = max(map(len, commands))
    print(f"cold start, {opts.n} fresh processes each (interleaved), wall time [s]")
    print(f"{'command':<{width}}  {'min':>7}  {'median':>7}  {'max':>7}")
    for name, ts in times.items():
        print(f"{name:<{width}}  {min(ts):7.3f}  {statistics.median(ts):7.3f}  {max(ts):7.3f}")

    if opts.callgrind:
        print("\ninstructions of one run (valgrind --tool=callgrind, Ir)")
        for name, cmd in commands.items():
            if name.startswith("console script"):
                continue
            env, cwd = runs[name]
            proc = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *cmd], env=env,
                                  cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            ir = [ln.split()[-1] for ln in proc.stderr.splitlines() if "Collected" in ln]
            print(f"{name:<{width}}  {int(ir[0]) / 1e6:9.1f} M" if ir else f"{name:<{width}}  (valgrind failed)")

    rows = importtime(opts.theta_args, opts.top)
    print(f"\nheaviest imports of `python -X importtime -m softridge theta` (cumulative, top {opts.top})")
    print(f"{'cumulative [ms]':>15}  {'self [ms]':>9}  module")
    for cum, self_us, name in sorted(rows, reverse=True)[: opts.top]:
        print(f"{cum / 1e3:15.1f}  {self_us / 1e3:9.1f}  {name}")
    imported = {name.strip() for _, _, name in rows}
    heavy = ["numba", "scipy", "scipy.sparse", "matplotlib", "pydantic", "rich", "softridge.fem", "softridge.kernels"]
    print("\nheavy modules imported:", ", ".join(m for m in heavy if m in imported) or "none")


if __name__ == "__main__":
    main()
