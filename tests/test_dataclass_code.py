"""The bytecode cache for the methods @dataclass writes (tampcli/dataclass_code.py): classes come
out as they would without it, a warm table compiles nothing, and an edited, foreign or unreadable
entry is compiled as usual."""
import dataclasses
import json
import marshal
import os
import subprocess
import sys
import textwrap
import types
from pathlib import Path

import pytest

from tampcli import dataclass_code
from tampcli.dataclass_code import DataclassCode

GRIPPER = Path(__file__).parent / "data" / "gripper"

CLASSES = textwrap.dedent('''
    from dataclasses import dataclass, field

    @dataclass(frozen=True, slots=True)
    class Atom:
        """An atom."""
        predicate: str
        args: tuple = ()
        loc: object = field(default=None, compare=False, hash=False, repr=False)

    @dataclass(order=True)
    class Counter:
        count: int = 0
        seen: list = field(default_factory=list)
''')


def define(source: str, module_name: str, cache: DataclassCode | None):
    """Execute `source` as a module named `module_name`, with `cache` installed if given."""
    module = types.ModuleType(module_name)
    sys.modules[module_name] = module
    try:
        if cache is not None:
            cache.install()
        try:
            exec(compile(source, f"<{module_name}>", "exec"), module.__dict__)
        finally:
            if cache is not None:
                cache.uninstall()
    finally:
        del sys.modules[module_name]
    return module


def methods(cls) -> dict:
    return {name: getattr(cls, name).__code__.co_code for name in sorted(vars(cls))
            if isinstance(getattr(cls, name, None), types.FunctionType)}


@pytest.mark.parametrize("module_name", ["tampcli.probe", "someone_elses.module"])
def test_classes_are_the_same_with_the_cache(tmp_path, module_name):
    plain = define(CLASSES, module_name, None)
    for round_ in range(2):         # compiled, then from the table written in between
        cache = DataclassCode(str(tmp_path / "table.marshal"))
        cached = define(CLASSES, module_name, cache)
        assert cache.save()
        for name in ("Atom", "Counter"):
            assert methods(getattr(cached, name)) == methods(getattr(plain, name))
        atom = cached.Atom("at", ("a",), loc=1)
        assert atom == cached.Atom("at", ("a",), loc=2) and hash(atom) == hash(cached.Atom("at", ("a",)))
        assert repr(atom) == "Atom(predicate='at', args=('a',))"
        with pytest.raises(dataclasses.FrozenInstanceError):
            atom.predicate = "other"
        assert cached.Counter(1) < cached.Counter(2)
        assert cached.Counter().seen is not cached.Counter().seen
        # what exec compiles inherits no __future__ flags from tamp's modules: real types, not strings
        assert cached.Atom.__init__.__annotations__["predicate"] is str
    if module_name.startswith("tampcli."):
        assert cache.compiled == 0          # the second round found every method in the table
    else:
        assert cache.used == {}


def test_only_tamps_classes_are_kept(tmp_path):
    cache = DataclassCode(str(tmp_path / "table.marshal"))
    define(CLASSES, "someone_elses.module", cache)
    assert cache.used == {} and cache.compiled == 0
    define(CLASSES, "tampcli.probe", cache)
    assert set(cache.used) == {"tampcli.probe"} and cache.compiled == len(cache.used["tampcli.probe"]) > 5


def test_a_warm_table_compiles_nothing_and_an_edited_class_replaces_its_entry(tmp_path):
    path = str(tmp_path / "table.marshal")
    first = DataclassCode(path)
    define(CLASSES, "tampcli.probe", first)
    assert first.compiled > 0 and first.save()

    warm = DataclassCode(path)
    define(CLASSES, "tampcli.probe", warm)
    assert warm.compiled == 0

    edited = CLASSES.replace("count: int = 0", "count: int = 0\n    limit: int = 10")
    changed = DataclassCode(path)
    module = define(edited, "tampcli.probe", changed)
    assert changed.compiled > 0 and module.Counter().limit == 10
    assert changed.save()
    texts = _tables(path)["tampcli.probe"]
    assert len(texts) == len(changed.used["tampcli.probe"])     # the old Counter's methods are gone
    assert not any("limit" not in text for text in texts if "def __init__(self,count" in text)


def _tables(path) -> dict:
    """Each module's {source text: code} as the file holds it."""
    return {module: marshal.loads(codes) for module, codes in dataclass_code._read(str(path)).items()}


def _file(written_by: int, payloads: dict, extra: bytes = b"") -> bytes:
    index = marshal.dumps((written_by, [(module, len(p)) for module, p in payloads.items()]))
    return len(index).to_bytes(8, "little") + index + b"".join(payloads.values()) + extra


GOOD = {"tampcli.probe": marshal.dumps({"def f(): pass": compile("1", "<string>", "exec")})}


def test_the_file_format_is_read_back(tmp_path):
    path = tmp_path / "t.marshal"
    path.write_bytes(_file(sys.hexversion, GOOD))
    assert bytes(dataclass_code._read(str(path))["tampcli.probe"]) == GOOD["tampcli.probe"]
    cache = DataclassCode(str(path))
    define(CLASSES, "tampcli.probe", cache)
    assert cache.save()
    assert set(_tables(path)["tampcli.probe"]) == set(cache.used["tampcli.probe"])


@pytest.mark.parametrize("content", [b"", b"not marshal", b"\xff" * 8 + b"x", _file(0, GOOD), _file(sys.hexversion, GOOD, b"tail"),
                                     marshal.dumps([1, 2]), _file(sys.hexversion, {"tampcli.probe": b"\x00garbage"})])
def test_an_unreadable_table_is_ignored_and_rewritten(tmp_path, content):
    path = tmp_path / "table.marshal"
    path.write_bytes(content)
    cache = DataclassCode(str(path))
    module = define(CLASSES, "tampcli.probe", cache)
    assert cache.compiled > 0 and module.Atom("p") == module.Atom("p")
    assert cache.save()
    again = DataclassCode(str(path))
    define(CLASSES, "tampcli.probe", again)
    assert again.compiled == 0


def test_a_table_that_cannot_be_written_is_not_an_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    cache = DataclassCode(str(blocker / "table.marshal"))     # its folder is a file: cannot be made
    module = define(CLASSES, "tampcli.probe", cache)
    assert cache.save() is False and module.Atom("p").predicate == "p"
    assert [p.name for p in tmp_path.iterdir()] == ["file"] and blocker.read_text() == ""


def _plan_in_subprocess(table: Path, env_extra: dict) -> dict:
    script = textwrap.dedent(f"""
        import json, sys
        import tampcli.dataclass_code as table
        table.CACHE_FILE = {str(table)!r}
        from tampcli import startup
        seen = {{}}
        real_end = startup.end
        def end():
            seen['compiled'] = startup._dataclass_code.compiled
            real_end()
        startup.end = end
        sys.argv = ['tamp', 'plan', {str(GRIPPER / 'domain.pddl')!r}, {str(GRIPPER / 'p01.pddl')!r}]
        from tampcli.entry import main
        try:
            main()
        except SystemExit as exc:
            seen['code'] = exc.code
        print(json.dumps(seen))
    """)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env.update(env_extra)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, env=env)
    return json.loads(done.stdout.splitlines()[-1])


def test_tamp_plan_writes_the_table_once_and_then_compiles_nothing(tmp_path):
    table = tmp_path / "table.marshal"
    unwritten = _plan_in_subprocess(table, {"PYTHONDONTWRITEBYTECODE": "1"})
    assert unwritten["code"] == 0 and unwritten["compiled"] > 100
    assert not table.exists()           # PYTHONDONTWRITEBYTECODE: no table, as no .pyc
    first = _plan_in_subprocess(table, {})
    assert first["code"] == 0 and first["compiled"] > 100 and table.exists()
    second = _plan_in_subprocess(table, {})
    assert second == {"compiled": 0, "code": 0}


def test_warm_defines_every_module_s_classes(tmp_path):
    table = tmp_path / "table.marshal"
    script = ("import tampcli.dataclass_code as table\n"
              f"table.CACHE_FILE = {str(table)!r}\n"
              "print(table.warm())\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    modules = _tables(table)
    assert {"tampcli.lang.model", "tampcli.ground.task", "tampcli.validate.report", "tampcli.htn.task"} <= set(modules)
    assert int(done.stdout.split()[-1]) == sum(len(codes) for codes in modules.values()) > 300
