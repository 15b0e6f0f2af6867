"""`python -m jaxclass.evaluate`: the command line lives in `jaxclass.cli.evaluate`."""

import sys

from jaxclass.cli.evaluate import main

if __name__ == "__main__":
    sys.exit(main())
