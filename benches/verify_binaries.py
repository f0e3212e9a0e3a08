#!/usr/bin/env python3
"""`brdfkit verify MODEL` timed for several builds of brdfkit, alternating, in one run.

    python3 benches/verify_binaries.py '{"before": "/path/old/brdfkit", "now": "target/release/brdfkit"}' \
        '["data/models/lambertian.ron", "Microfacet(distribution: GGX, alpha: 0.3)"]' [ROUNDS] [DIR]

Each line: the model, the label, the wall-clock seconds and the CPU seconds (user + system of
the child), and the exit code (0 pass, 1 a failed verdict, 2 bad input). Models are run from DIR
(default: the current directory), so relative paths in them are read from there. The machine
is shared and noisy: compare the builds within one run, never across runs.
"""
import json
import resource
import subprocess
import sys
import time


def main() -> None:
    bins = json.loads(sys.argv[1])
    models = json.loads(sys.argv[2])
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 2
    cwd = sys.argv[4] if len(sys.argv) > 4 else "."
    for _ in range(rounds):
        for m in models:
            for label, b in bins.items():
                t0 = time.time()
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                p = subprocess.run([b, "verify", m], cwd=cwd, capture_output=True, text=True)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                wall = time.time() - t0
                cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
                print(f"{m[:60]:60s} {label:12s} wall {wall:6.2f} cpu {cpu:6.2f} rc {p.returncode}",
                      flush=True)


if __name__ == "__main__":
    main()
