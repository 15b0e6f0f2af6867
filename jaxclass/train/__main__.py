"""`python -m jaxclass.train`: see `jaxclass.train`."""

import sys

from jaxclass.cli.train import main

sys.exit(main())
