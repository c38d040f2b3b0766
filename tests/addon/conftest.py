"""Tests of the add-on without Blender: its layering (read from the source) and its core/ logic,
imported as the package `addon` from this checkout with rotkit from the built wheel."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ADDON = ROOT / "addon"
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

