"""``python -m zonetraj.cli``: the ``zonetraj`` command."""

import sys

from zonetraj.cli import main

sys.exit(main())
