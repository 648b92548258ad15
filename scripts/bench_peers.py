#!/usr/bin/env python3
"""Time another master on an .ssp for `mgfmu bench` (table 1).

    bench_peers.py fmpy|libcosim|fmpy-whole SSP STOP STEP

Prints one JSON line: {"tool", "version", "wall_s", "steps"} or {"tool", "error"}.
wall_s is the stepping time alone: libcosim loads first (load_s) and then
simulates; FMPy's simulate_ssp unpacks and instantiates inside its one call,
so it is run to STOP and to STOP/5 and wall_s is the difference, scaled back
to STOP's step count. libcosim's times are integer nanoseconds.
fmpy-whole runs simulate_ssp once to STOP (table 5 times the whole process).
"""
import json
import math
import sys
import time


def fmpy_run(ssp, stop, step):
    import fmpy
    from fmpy.ssp.simulation import simulate_ssp

    def timed(until):
        t = time.perf_counter()
        simulate_ssp(ssp, start_time=0.0, stop_time=until, step_size=step)
        return time.perf_counter() - t

    short = timed(stop / 5)
    full = timed(stop)
    wall = (full - short) * 5 / 4
    return {"version": fmpy.__version__, "wall_s": wall, "load_s": max(full - wall, 0.0)}


def fmpy_whole(ssp, stop, step):
    import fmpy
    from fmpy.ssp.simulation import simulate_ssp

    t = time.perf_counter()
    simulate_ssp(ssp, start_time=0.0, stop_time=stop, step_size=step)
    return {"version": fmpy.__version__, "wall_s": time.perf_counter() - t}


def libcosim_run(ssp, stop, step):
    import libcosimpy
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.ERROR)
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy._internal import get_last_error_message

    t = time.perf_counter()
    try:
        ex = CosimExecution.from_ssp_file(ssp, step_size=int(round(step * 1e9)))
    except AssertionError:
        raise RuntimeError("cannot load the SSP: " + get_last_error_message())
    load = time.perf_counter() - t
    t = time.perf_counter()
    if not ex.simulate_until(int(round(stop * 1e9))):
        raise RuntimeError("simulate_until failed: " + get_last_error_message())
    wall = time.perf_counter() - t
    from importlib.metadata import version as dist_version

    version = dist_version("libcosimpy")
    return {"version": version, "wall_s": wall, "load_s": load}


def main():
    tool, ssp, stop, step = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    steps = int(math.ceil(stop / step - 1e-9))
    try:
        out = {"fmpy": fmpy_run, "libcosim": libcosim_run, "fmpy-whole": fmpy_whole}[tool](ssp, stop, step)
        out.update({"tool": tool, "steps": steps})
    except Exception as e:  # reported in the table, not fatal to the bench
        out = {"tool": tool, "error": f"{type(e).__name__}: {e}"}
    print(json.dumps(out))


if __name__ == "__main__":
    main()
