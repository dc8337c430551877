"""``python -m dhlcs_edu``: the ``dhlcs`` command line."""

import sys

from dhlcs_edu.cli import main

if __name__ == "__main__":
    sys.exit(main())
