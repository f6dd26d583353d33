"""The machine a benchmark ran on, as the results files record it: its cores and
load average at the start and end, and what that load means for the figures."""

import os


def state() -> dict:
    return {"cores": os.cpu_count(), "load": os.getloadavg()}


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
            f"{setting}; {ratios}.")
