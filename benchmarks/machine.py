"""The machine a benchmark ran on, as the results files record it: its cores,
load average and memory speed at the start and end, and what that load means
for the figures."""

import os
import time

import numpy as np


def memory_probe_ms() -> float:
    """Median time of a random gather (2^22 float64 reads from a 32 MB array):
    the load average cannot show a virtual machine's host being busy, which
    slows memory for every process on it."""
    rng = np.random.default_rng(0)
    values = rng.random(1 << 22)
    index = rng.integers(0, len(values), len(values))
    times = []
    for _ in range(7):
        start = time.perf_counter()
        np.take(values, index)
        times.append(time.perf_counter() - start)
    return 1e3 * sorted(times)[3]


def state() -> dict:
    return {"cores": os.cpu_count(), "load": os.getloadavg(), "probe_ms": memory_probe_ms()}


def load_text(start: dict, end: dict, ratios: str) -> str:
    """The load sentence of a results file; ``ratios`` says how the figures
    compare under that load."""
    loads = " / ".join(f"{x:.1f}" for x in start["load"]), \
        " / ".join(f"{x:.1f}" for x in end["load"])
    # the benchmark's own process is one core's worth of load
    busy = max(start["load"][0], end["load"][0]) > start["cores"]
    setting = ("the machine was shared with other runs, so absolute times are inflated and "
               "noisy" if busy else "the machine ran nothing else")
    return (f"Load average (1 / 5 / 15 min) at the start {loads[0]}, at the end {loads[1]}: "
            f"{setting}; {ratios}. A memory probe (`machine.memory_probe_ms`, compare it "
            f"between results files: a slower one inflates every time) took "
            f"{start['probe_ms']:.1f} ms at the start and {end['probe_ms']:.1f} at the end.")
