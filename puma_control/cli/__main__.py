"""``python -m puma_control.cli``: the ``puma-control`` command."""

import sys

from puma_control.cli import main

sys.exit(main())
