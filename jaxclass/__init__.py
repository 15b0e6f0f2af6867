"""jaxclass: active classification of moving targets with learned viewpoint policies, in JAX."""

__version__ = "0.2.0"

# The simulator's observation models are plug-ins (jaxclass.sim.observation_model); the package
# wires in the one it ships outside the simulator: the CNN of jaxclass.perception ("cnn").
from jaxclass import perception as _perception  # noqa: E402,F401
