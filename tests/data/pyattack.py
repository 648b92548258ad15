# A pythonfmu attack FMU that follows docs/attack-ports.md (tx[j].* in,
# rx[i,j].* out, for the reference ring), for tests/master_python.rs: it adds
# `bias` to rx[1,4].omega (what DG1 receives from DG4) from `t_start` on and
# passes everything else through. Outputs after do_step(t, h) are the values
# at t + h from the inputs of t, as the convention says.
from pythonfmu import Fmi2Slave, Fmi2Causality, Fmi2Variability, Real

LINKS = [(1, 2), (1, 4), (2, 1), (2, 3), (3, 2), (3, 4), (4, 1), (4, 3)]


class PyAttack(Fmi2Slave):
    author = "mgfmu tests"
    description = "attack FMU written with pythonfmu: adds bias to rx[1,4].omega from t_start on"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.tx = {}
        self.t = 0.0
        self.bias = -2.0
        self.t_start = 0.3
        for j in range(1, 5):
            for sig, start in (("omega", 314.0), ("mP_P", 0.0)):
                key = (j, sig)
                self.tx[key] = start
                self.register_variable(Real(f"tx[{j}].{sig}", causality=Fmi2Causality.input,
                                            variability=Fmi2Variability.continuous, start=start,
                                            getter=(lambda k=key: self.tx[k]),
                                            setter=(lambda v, k=key: self.tx.__setitem__(k, v))))
        for (i, j) in LINKS:
            for sig in ("omega", "mP_P"):
                self.register_variable(Real(f"rx[{i},{j}].{sig}", causality=Fmi2Causality.output,
                                            variability=Fmi2Variability.continuous,
                                            getter=(lambda i=i, j=j, sig=sig: self.rx(i, j, sig))))
        self.register_variable(Real("bias", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable,
                                    getter=lambda: self.bias, setter=lambda v: setattr(self, "bias", v)))
        self.register_variable(Real("t_start", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable,
                                    getter=lambda: self.t_start, setter=lambda v: setattr(self, "t_start", v)))

    def rx(self, i, j, sig):
        value = self.tx[(j, sig)]
        if (i, j) == (1, 4) and sig == "omega" and self.t >= self.t_start - 1e-9:
            value = value + self.bias
        return value

    def do_step(self, current_time, step_size):
        self.t = current_time + step_size
        return True
