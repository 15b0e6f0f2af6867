"""jaxclass: active classification of moving targets with learned viewpoint policies, in JAX."""

__version__ = "0.1.0"
