"""`python -m jaxclass.render`: the command line lives in `jaxclass.cli.render`."""

import sys

from jaxclass.cli.render import main

if __name__ == "__main__":
    sys.exit(main())
