"""`python -m generator` is the same as the `mulinex-gen` console script."""

import sys

from generator.cli.main import main

sys.exit(main())
