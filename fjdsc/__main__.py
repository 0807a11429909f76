"""``python -m fjdsc``: the ``fjdsc`` command."""

import sys

from fjdsc.cli.main import main

sys.exit(main())
