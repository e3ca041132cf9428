"""Makes this folder's helper modules (fcs_synthetic, fcs_scenarios) importable by its tests."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
