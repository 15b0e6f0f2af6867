"""`python -m jaxclass.demo`: the command line lives in `jaxclass.cli.demo`."""

import sys

from jaxclass.cli.demo import main

if __name__ == "__main__":
    sys.exit(main())
