"""``python -m blender_manifold_addon.sweep SCULPTURE …``: many variants of a
sculpture built by the batch on a Dask cluster (``headless.sweep``)."""

import sys

from .headless.sweep import main

if __name__ == "__main__":
    sys.exit(main())
