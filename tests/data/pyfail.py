# A pythonfmu FMU whose do_step raises from t >= 0.2 s, for
# tests/master_python.rs: a crash inside fmi2DoStep mid-run.
from pythonfmu import Fmi2Slave, Fmi2Causality, Fmi2Variability, Real


class PyFail(Fmi2Slave):
    author = "mgfmu tests"
    description = "y = t; do_step raises from t >= 0.2 s"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.y = 0.0
        self.register_variable(Real("y", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous))

    def do_step(self, current_time, step_size):
        if current_time >= 0.2 - 1e-9:
            raise RuntimeError("pyfail: deliberate failure at t = %g s" % current_time)
        self.y = current_time + step_size
        return True
