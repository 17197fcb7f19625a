"""One module per `tamp` subcommand; `cli.py` loads them lazily so start-up stays fast."""
