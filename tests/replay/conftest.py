import sys
from pathlib import Path

# run_fixtures (making run files from the FD plans) is shared with tests/record
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "record"))
