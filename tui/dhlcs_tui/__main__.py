"""``python -m dhlcs_tui``: the ``dhlcs-tui`` command line."""

import sys

from dhlcs_tui.app import main

if __name__ == "__main__":
    sys.exit(main())
