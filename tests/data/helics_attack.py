# The attack layer of the reference system as someone else's HELICS federate,
# written with the `helics` Python API (tests/federation.rs): it stands in
# for the `attack` component of reference.ssp in a federation of
# `mgfmu federate` processes. It subscribes to what the plant transmits
# (plant.dg[j].omega, plant.dg[j].mP_P), publishes what each controller
# receives (attack.rx[i,j].*, the names `mgfmu federate` subscribes to), and
# adds `--bias` to rx[1,4].omega (what DG1 receives from DG4) from
# `--t-start` on.
#
# It follows the exchange of docs/federation.md, as the attack FMU does:
# * initialization: one forced iteration per component of the system
#   (`--rounds`); in each it publishes its outputs, and after the iteration
#   of its own round (`--my-round`, its place in the system's connection
#   order) it takes its inputs;
# * steps: at the grant of t_k it reads the inputs (the plant's outputs at
#   t_k) and publishes its outputs at t_k+1 (an FMU's outputs after
#   doStep(t_k, h)), then requests t_k+1.
import argparse
import math
import sys

import helics as h

LINKS = [(1, 2), (1, 4), (2, 1), (2, 3), (3, 2), (3, 4), (4, 1), (4, 3)]
SIGNALS = ("omega", "mP_P")
START = {"omega": 314.0, "mP_P": 0.0}  # the attack FMU's tx[j].* start values


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--broker", required=True)
    p.add_argument("--name", default="pyattack")
    p.add_argument("--stop", type=float, required=True)
    p.add_argument("--step", type=float, required=True)
    p.add_argument("--rounds", type=int, required=True)
    p.add_argument("--my-round", type=int, required=True)
    p.add_argument("--bias", type=float, default=-2.0)
    p.add_argument("--t-start", type=float, default=0.3)
    a = p.parse_args()

    fi = h.helicsCreateFederateInfo()
    h.helicsFederateInfoSetCoreTypeFromString(fi, "zmq")
    h.helicsFederateInfoSetCoreInitString(fi, "--federates=1")
    h.helicsFederateInfoSetBroker(fi, a.broker)
    h.helicsFederateInfoSetTimeProperty(fi, h.HELICS_PROPERTY_TIME_PERIOD, a.step)
    h.helicsFederateInfoSetFlagOption(fi, h.HELICS_FLAG_UNINTERRUPTIBLE, True)
    h.helicsFederateInfoSetIntegerProperty(fi, h.HELICS_PROPERTY_INT_LOG_LEVEL, h.HELICS_LOG_LEVEL_ERROR)
    fed = h.helicsCreateValueFederate(a.name, fi)

    subs = {}
    for j in range(1, 5):
        for s in SIGNALS:
            subs[(j, s)] = h.helicsFederateRegisterSubscription(fed, f"plant.dg[{j}].{s}", "")
    pubs = {}
    for (i, j) in LINKS:
        for s in SIGNALS:
            pubs[(i, j, s)] = h.helicsFederateRegisterGlobalPublication(
                fed, f"attack.rx[{i},{j}].{s}", h.HELICS_DATA_TYPE_DOUBLE, ""
            )

    tx = {(j, s): START[s] for j in range(1, 5) for s in SIGNALS}

    def read():
        for key, sub in subs.items():
            v = h.helicsInputGetDouble(sub)
            if not math.isnan(v):
                tx[key] = v

    def publish(t):
        """The outputs at simulation time t."""
        for (i, j, s), pub in pubs.items():
            v = tx[(j, s)]
            if (i, j) == (1, 4) and s == "omega" and t >= a.t_start - 1e-9:
                v += a.bias
            h.helicsPublicationPublishDouble(pub, v)

    for sub in subs.values():
        h.helicsInputSetDefaultDouble(sub, float("nan"))
    h.helicsFederateEnterInitializingMode(fed)
    for r in range(a.rounds):
        publish(0.0)
        h.helicsFederateEnterExecutingModeIterative(fed, h.HELICS_ITERATION_REQUEST_FORCE_ITERATION)
        if r == a.my_round:
            read()
    publish(0.0)
    h.helicsFederateEnterExecutingMode(fed)

    steps = round(a.stop / a.step)
    for k in range(steps):
        if k > 0:
            granted = h.helicsFederateRequestTime(fed, k * a.step)
            if abs(granted - k * a.step) > 1e-9:
                sys.exit(f"{a.name}: requested t = {k * a.step} s, granted {granted} s")
        read()
        publish((k + 1) * a.step)
    h.helicsFederateDisconnect(fed)
    h.helicsFederateFree(fed)
    h.helicsCloseLibrary()
    print(f"{a.name}: {steps} steps of {a.step} s, bias {a.bias} on rx[1,4].omega from {a.t_start} s")


if __name__ == "__main__":
    main()
