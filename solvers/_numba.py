"""The one place that imports numba: points its cache at a writable directory first.

Compiled kernels use ``cache=True``; numba writes the cache beside the source
file, which an installed, read-only package (the Docker image) cannot. Then
the cache goes to ``$TMPDIR/waypath-numba-cache`` (``NUMBA_CACHE_DIR`` wins
when set).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

if "NUMBA_CACHE_DIR" not in os.environ and not os.access(Path(__file__).parent, os.W_OK):
    os.environ["NUMBA_CACHE_DIR"] = str(Path(tempfile.gettempdir()) / "waypath-numba-cache")

import numba  # reads NUMBA_CACHE_DIR when first imported

__all__ = ["numba"]
