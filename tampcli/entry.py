"""The console-script entry point: answers `tamp --version` before importing anything heavy."""
import sys


def main():
    if sys.argv[1:] == ["--version"]:
        from . import __version__

        print(f"tamp, version {__version__}")
        sys.exit(0)
    from . import startup

    startup.begin()
    try:
        from .cli import main as cli_main

        cli_main()
    finally:
        startup.loaded()    # where a command ended before loading anything
        startup.end()
