"""Removed when branch cmds lands: the commands still call `loaded()`, which does nothing now."""


def loaded() -> None:
    pass
