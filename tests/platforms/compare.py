"""Run one FMU's linux64 and win64 binaries with the same independent C
driver (fmi2_driver.c: native, and the mingw build under Wine) and compare
every output after initialization and after each of STEPS co-simulation
steps: bit for bit, or within REL_TOL relative where the platforms' math
libraries round differently (each such output is named in the report).

    python compare.py FMU WORK_DIR LINUX_DRIVER WINDOWS_DRIVER [STEPS]

Exit 0 when the runs agree, 1 when they do not, 2 on a setup error.
Every Real input with a nonzero start is moved off its start value first
(by a few per mille, deterministically), so the runs integrate transients
rather than hold an equilibrium.
"""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

REL_TOL = 1e-12


def read_outputs(lines):
    rows = []
    for line in lines.splitlines():
        parts = line.split()
        rows.append((int(parts[0]), parts[2:]))
    return rows


def as_float(bits):
    import struct

    return struct.unpack("<d", bytes.fromhex(bits)[::-1])[0]


def main():
    if len(sys.argv) < 5:
        print(__doc__, file=sys.stderr)
        return 2
    fmu, work, linux_driver, windows_driver = sys.argv[1:5]
    steps = int(sys.argv[5]) if len(sys.argv) > 5 else 1000
    name = os.path.splitext(os.path.basename(fmu))[0]
    root = os.path.abspath(os.path.join(work, name))
    shutil.rmtree(root, ignore_errors=True)
    with zipfile.ZipFile(fmu) as z:
        z.extractall(root)
    md = ET.parse(os.path.join(root, "modelDescription.xml")).getroot()
    guid = md.get("guid")
    cs = md.find("CoSimulation")
    if cs is None:
        print(f"{name}: no CoSimulation element", file=sys.stderr)
        return 2
    model_id = cs.get("modelIdentifier")
    step = float(md.find("DefaultExperiment").get("stepSize", "1e-3"))
    args, outputs = [], []
    real_inputs = 0
    for v in md.find("ModelVariables"):
        vr, causality = v.get("valueReference"), v.get("causality")
        real, boolean = v.find("Real"), v.find("Boolean")
        if causality == "input" and real is not None and real.get("start") not in (None, "0", "0.0"):
            x = float(real.get("start")) * (1.0 + 0.002 * (real_inputs % 7 - 3))
            lo, hi = real.get("min"), real.get("max")
            if (lo is None or x >= float(lo)) and (hi is None or x <= float(hi)):
                args.append(f"r{vr}={x!r}")
            real_inputs += 1
        if causality == "output":
            if real is not None:
                outputs.append((v.get("name"), f"+r{vr}"))
            elif boolean is not None:
                outputs.append((v.get("name"), f"+b{vr}"))
    # Reals first, then Booleans: the order the driver prints them in.
    outputs.sort(key=lambda o: o[1][1] != "r")
    args += [o[1] for o in outputs]
    common = [str(steps), repr(step), "1"]

    so = os.path.join(root, "binaries", "linux64", model_id + ".so")
    dll = os.path.join(root, "binaries", "win64", model_id + ".dll")
    linux_uri = "file://" + os.path.join(root, "resources")
    # Wine maps the Unix root to drive Z:, so the DLL sees a Windows URI.
    windows_uri = "file:///Z:" + os.path.join(root, "resources")
    runs = {}
    for platform, cmd in [
        ("linux64", [linux_driver, so, guid, linux_uri]),
        ("win64", ["wine", windows_driver, "Z:" + dll.replace("/", "\\"), guid, windows_uri]),
    ]:
        done = subprocess.run(cmd + common + args, capture_output=True, text=True)
        if done.returncode != 0:
            print(f"{name} {platform}: driver exit {done.returncode}\n{done.stderr[-4000:]}", file=sys.stderr)
            return 1
        runs[platform] = read_outputs(done.stdout)
    linux, windows = runs["linux64"], runs["win64"]
    if len(linux) != steps + 1 or len(windows) != steps + 1:
        print(f"{name}: {len(linux)} and {len(windows)} rows, expected {steps + 1}", file=sys.stderr)
        return 1
    differing = {}
    worst = 0.0
    for (k, a), (_, b) in zip(linux, windows):
        for col, (x, y) in enumerate(zip(a, b)):
            if x == y:
                continue
            label = outputs[col][0]
            if outputs[col][1][1] == "b":
                print(f"{name}: {label} differs at step {k}: {x} vs {y}", file=sys.stderr)
                return 1
            fx, fy = as_float(x), as_float(y)
            rel = abs(fx - fy) / max(abs(fx), abs(fy), 1e-300)
            worst = max(worst, rel)
            differing.setdefault(label, k)
            if rel > REL_TOL:
                print(f"{name}: {label} at step {k}: {fx!r} (linux64) vs {fy!r} (win64), relative {rel:.3g}",
                      file=sys.stderr)
                return 1
    n = len(outputs)
    if not differing:
        print(f"{name}: linux64 and win64 agree bit for bit: {n} outputs, {steps} steps, {len(args) - n} inputs moved")
    else:
        first = ", ".join(f"{label} (from step {k})" for label, k in sorted(differing.items(), key=lambda e: e[1])[:8])
        print(f"{name}: linux64 and win64 agree within {REL_TOL:g} relative (worst {worst:.3g}); "
              f"{len(differing)} of {n} outputs not bit for bit: {first}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
