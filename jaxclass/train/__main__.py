"""`python -m jaxclass.train`: see `jaxclass.train`."""

import sys

from jaxclass.train.cli import main

sys.exit(main())
