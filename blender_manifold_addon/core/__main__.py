"""``python -m blender_manifold_addon.core``: the command line of ``cli``."""

import sys

from .cli import main

sys.exit(main())
