"""The console-script entry point (`tamp`, `python -m tampcli`)."""


def main():
    from .cli import main as cli_main

    cli_main()
