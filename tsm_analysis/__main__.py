"""``python -m tsm_analysis``: the same as the ``tsm-analysis`` command."""

import sys

from tsm_analysis.cli import main

sys.exit(main())
