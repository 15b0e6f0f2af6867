"""What the camera sees and a learned classifier reading it (issue 15, paper §VII; docs/perception.md).

- `digits`: the 8x8 handwritten digits on the targets' fronts (held-out images per class).
- `crop`: the jittable renderer of each target's crop from the drone's pinhole camera.
- `cnn`: the small CNN (plain JAX) and its shipped weights.
- `reading`: the observation model `EnvParams(observation_model="cnn")` built from both,
  registered as a plug-in of the simulator (`jaxclass.sim.observation_model`) on import; the
  package `jaxclass` imports this one, so "cnn" is there whenever jaxclass is.
"""

from jaxclass.perception.cnn import CNNConfig, cnn_logits, init_cnn, load_cnn
from jaxclass.perception.crop import render_crops
from jaxclass.perception.digits import test_images, train_set
from jaxclass.perception import reading  # noqa: F401  registers the "cnn" observation model

__all__ = ["CNNConfig", "cnn_logits", "init_cnn", "load_cnn", "render_crops", "test_images", "train_set"]
