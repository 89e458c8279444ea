"""``python -m castorlab``: the same command line as the ``castorlab`` script."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
