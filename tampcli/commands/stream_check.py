"""What `tamp check` checks beyond PDDL: a stream file, a scene file, and the other files of a
PDDLStream or robot folder, found by the convention `tamp plan` follows (docs/streams.md).

Beside a domain, `stream.pddl` is parsed and checked against the domain and problem as `plan`
loads it (tampcli/streams/loading.py); the names of `streams.py` are matched against the
stream file's declarations by the rules `plan` binds with (tampcli/streams/stream_code.py),
and the `scene.json` beside the code is read as the robot streams read it.

The stream code is read, never run: its names come from Python's `ast` (top-level functions,
classes, assignments and imports, and the string keys of a literal dict STREAMS). A STREAMS
computed when the module runs (a robot folder's `GEOMETRY.streams()`) or a `from M import *`
hides the names: check then says that it could not match them, and `tamp plan` binds them.
"""
from __future__ import annotations

import ast
from dataclasses import dataclass, field
from pathlib import Path

from ..lang.errors import Diagnostic, Reporter, SourceError, TampError


@dataclass
class Companions:
    """The files beside a domain that `tamp plan` reads, and what checking them found."""
    stream_file: Path | None = None
    code: Path | None = None
    scene: Path | None = None
    streams: dict | None = None          # the stream file's summary
    scene_summary: dict | None = None
    code_note: str | None = None         # why the code's names were not matched, when they were not

    @property
    def checked(self) -> list[str]:
        return [str(p) for p in (self.stream_file, self.code, self.scene) if p is not None]


# --------------------------------------------------------------------------- summaries


def streams_summary(streams, path: str) -> dict:
    return {
        "file": path,
        "name": streams.name,
        "streams": [{"name": s.name, "inputs": list(s.input_names), "outputs": list(s.output_names)}
                    for s in streams.streams],
        "functions": [f.name for f in streams.functions],
        "predicates": [p.name for p in streams.predicates],
        "rules": len(streams.rules),
        "optimizers": [o.name for o in streams.optimizers],
    }


def scene_summary(scene, path: str) -> dict:
    return {
        "file": path,
        "name": scene.name,
        "robot": f"{scene.robot.name} ({Path(scene.robot.urdf).name})",
        **({"robots": [f"{r.name} ({Path(r.urdf).name})" for r in scene.robots]} if len(scene.robots) > 1 else {}),
        "fixed": [b.name for b in scene.fixed],
        "movable": [b.name for b in scene.movable],
        "surfaces": [s.name for s in scene.surfaces],
        "regions": [r.name for r in scene.regions],
    }


# --------------------------------------------------------------------------- single files


def parse_streams(path: str):
    from ..lang.parser import parse_file

    return parse_file(path, "stream")


def check_stream_file_alone(path: str, reporter: Reporter) -> dict:
    """A stream file without its domain: syntax, and what the file says of itself (outputs
    certified, inputs constrained, variables bound, arities used alike)."""
    from ..lang.stream_checks import check_streams

    streams = parse_streams(path)
    check_streams(None, streams, reporter)
    return streams_summary(streams, path)


def check_scene(path: str, reporter: Reporter, problem=None) -> dict | None:
    """The scene read as the robot streams read it (URDFs resolved; no physics started); with a
    problem, its robots' starts as the streams name them (`check_robot_starts`)."""
    from ..geometry.scene_file import load_scene

    try:
        scene = load_scene(path)
    except SourceError as exc:
        reporter.diagnostics.extend(exc.diagnostics)
        return None
    except TampError as exc:   # unreadable, or a URDF that needs the robot extra
        reporter.diagnostics.append(Diagnostic(None, f"{path}: {exc}"))
        return None
    if problem is not None:
        check_robot_starts(scene, problem, reporter)
    return scene_summary(scene, path)


def check_robot_starts(scene, problem, reporter: Reporter) -> None:
    """A scene of several robots starts each at `q0-<robot>` (geometry/streams.py `values`): a
    problem that names `q0`, the start of a one-robot scene, would get no value for it."""
    from ..geometry.streams import START_CONF

    if len(scene.robots) < 2:
        return
    for obj in problem.objects:
        if obj.name.lower() == START_CONF:
            starts = ", ".join(f"{START_CONF}-{r.name}" for r in scene.robots)
            reporter.error(obj.loc or problem.loc, f"the scene has {len(scene.robots)} robots: their start "
                                                   f"configurations are {starts}, not {START_CONF}",
                           hint=f"name each robot's start {START_CONF}-<robot>")


# --------------------------------------------------------------------------- a folder


def companions_of(domain_path: str) -> Companions:
    """The stream file, stream code and scene file `tamp plan` would read for this domain."""
    from ..streams.file_names import CODE_FILE_NAMES, STREAM_FILE_NAMES
    from ..streams.stream_code import _declared_stream_file

    folder = Path(domain_path).parent
    found = Companions()
    found.code = next((folder / n for n in CODE_FILE_NAMES if (folder / n).is_file()), None)
    declared = _declared_stream_file(str(found.code)) if found.code is not None else None
    if declared is not None:
        found.stream_file = folder / declared
    else:
        found.stream_file = next((folder / n for n in STREAM_FILE_NAMES if (folder / n).is_file()), None)
    if found.code is not None and found.stream_file is not None:
        from ..geometry.streams import SCENE_FILE_NAMES

        found.scene = next((folder / n for n in SCENE_FILE_NAMES if (folder / n).is_file()), None)
    return found


def check_with_companions(domain, problem, domain_path: str, reporter: Reporter) -> Companions:
    """Check a PDDL domain (and problem) as `tamp plan` reads them: with the stream file, its code's
    names and the scene beside the domain when they are there; diagnostics go to `reporter`."""
    from ..lang.checks import check_domain, check_problem
    from ..lang.stream_checks import check_streams
    from ..streams.loading import check_stream_task

    found = companions_of(domain_path)
    if found.stream_file is None or found.code is None:   # tamp plan plans without streams: PDDL's checks
        check_domain(domain, reporter)
        if problem is not None and not reporter.error_count:
            check_problem(domain, problem, reporter)
    streams = _parse_companion(found, reporter)
    if streams is None:
        return found
    if found.code is None:
        if not reporter.error_count:
            check_streams(domain, streams, reporter, problem)
        from ..streams.file_names import CODE_FILE_NAMES

        reporter.warn(streams.loc, f"no stream code beside {found.stream_file} ({' or '.join(CODE_FILE_NAMES)}): "
                                   "tamp plan plans this domain without its streams")
        return found
    check_stream_task(domain, streams, problem, reporter)
    found.code_note = check_code_names(streams, found.code, reporter)
    if found.scene is not None:
        found.scene_summary = check_scene(str(found.scene), reporter, problem)
    return found


def _parse_companion(found: Companions, reporter: Reporter):
    """The stream file beside the domain, parsed (None when there is none or it does not parse)."""
    if found.stream_file is None:
        return None
    path = str(found.stream_file)
    try:
        reporter.sources[path] = found.stream_file.read_text(encoding="utf-8", errors="replace")
        streams = parse_streams(path)
    except SourceError as exc:
        reporter.diagnostics.extend(exc.diagnostics)
        return None
    except OSError as exc:
        reporter.error(None, f"{path}: cannot read the stream file: {exc}")
        return None
    found.streams = streams_summary(streams, path)
    return streams


# --------------------------------------------------------------------------- the code's names


@dataclass
class _CodeNames:
    names: set[str] = field(default_factory=set)     # top-level names
    streams: set[str] | None = None                   # the keys of a literal STREAMS; None if computed
    streams_assigned: bool = False
    star_import: str | None = None


def _read_names(tree: ast.Module) -> _CodeNames:
    found = _CodeNames()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            found.names.add(node.name)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            for alias in node.names:
                if alias.name == "*":
                    found.star_import = getattr(node, "module", None) or "a module"
                else:
                    found.names.add((alias.asname or alias.name).split(".")[0])
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for target in targets:
                if isinstance(target, ast.Name):
                    found.names.add(target.id)
                    if target.id == "STREAMS":
                        found.streams_assigned = True
                        found.streams = _literal_keys(node.value)
                elif (isinstance(target, ast.Subscript) and isinstance(target.value, ast.Name)
                      and target.value.id == "STREAMS" and found.streams is not None):
                    key = target.slice
                    if isinstance(key, ast.Constant) and isinstance(key.value, str):
                        found.streams.add(key.value)
    return found


def _literal_keys(value) -> set[str] | None:
    if isinstance(value, ast.Dict) and all(isinstance(k, ast.Constant) and isinstance(k.value, str)
                                           for k in value.keys):
        return {k.value for k in value.keys}
    return None


def check_code_names(streams, code: Path, reporter: Reporter) -> str | None:
    """Every stream, function and external predicate must have code; the names are matched as
    `bind` matches them, on a stand-in module that holds the names read from the file. Returns
    why the names could not be matched, or None."""
    import types

    from ..streams.stream_code import bind

    try:
        tree = ast.parse(code.read_text(encoding="utf-8"), str(code))
    except SyntaxError as exc:
        reporter.error(None, f"{code}:{exc.lineno}:{exc.offset}: the stream code is not valid Python: {exc.msg}")
        return None
    except (OSError, UnicodeDecodeError) as exc:
        reporter.error(None, f"{code}: cannot read the stream code: {exc}")
        return None
    found = _read_names(tree)
    if found.star_import is not None:
        return f"names not matched: it imports * from {found.star_import}"
    if found.streams_assigned and found.streams is None:
        return "names not matched: its STREAMS is computed when it runs"

    def stand_in(*args, **kwargs):  # never called: bind only looks the names up
        raise AssertionError("tamp check does not run stream code")

    module = types.ModuleType(code.stem)
    module.__file__ = str(code)
    for name in found.names:
        setattr(module, name, stand_in)
    if found.streams is not None:
        module.STREAMS = {key: stand_in for key in found.streams}
    try:
        bind(streams, module)
    except SourceError as exc:
        reporter.diagnostics.extend(exc.diagnostics)
    return None
