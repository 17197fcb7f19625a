import sys
from pathlib import Path

# run files are made the way tests/record makes them
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "record"))
