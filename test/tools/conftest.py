"""Makes the tools area's reader helpers (tools_readers.py) importable by its tests."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
