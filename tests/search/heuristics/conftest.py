import sys
from pathlib import Path

# the hand-built tasks and brute-force references are shared with tests/search
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
