"""``python -m ttr_core.cli``: the ``ttr`` command line."""

import sys

from ttr_core.cli.main import main

sys.exit(main())
