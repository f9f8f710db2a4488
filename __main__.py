"""``python -m urban_ground``: the command-line interface."""
import sys

from .cli import main

sys.exit(main())
