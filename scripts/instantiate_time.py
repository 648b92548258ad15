#!/usr/bin/env python3
"""Instantiate + initialize time of FMI 2.0 co-simulation FMUs, through FMPy.

    python scripts/instantiate_time.py FMU... [--repeat N]

For each FMU: fmi2Instantiate, fmi2SetupExperiment, fmi2EnterInitializationMode,
fmi2ExitInitializationMode, then fmi2FreeInstance; best and median of N
repetitions in one process (the library stays loaded, as in a master that
instantiates a model again). Unpacking is not counted. Prints one line per FMU.
The same script measures any tool's FMU, so figures before and after a change
of ours are comparable.
"""
import argparse
import shutil
import statistics
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def measure(path, repeat):
    md = read_model_description(path)
    unzipdir = extract(path)
    try:
        times = []
        for k in range(repeat):
            fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                            modelIdentifier=md.coSimulation.modelIdentifier,
                            instanceName=f"i{k}")
            t0 = time.perf_counter()
            fmu.instantiate()
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            times.append(time.perf_counter() - t0)
            fmu.freeInstance()
        return min(times), statistics.median(times)
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("fmus", nargs="+")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    for path in args.fmus:
        best, median = measure(path, args.repeat)
        print(f"{path}: instantiate + initialize best {best * 1e3:.2f} ms, median {median * 1e3:.2f} ms ({args.repeat} runs)")


if __name__ == "__main__":
    main()
