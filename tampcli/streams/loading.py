"""From files (or a module's `problem()`) to the `StreamTask` the algorithms work on.

Parse and check the domain, the problem and the stream file, bind the stream code, give the
problem's objects their values, and complete the domain the way PDDLStream's users expect:
predicates that only the stream file or the initial state use are declared (arity from
their first use), stream functions and `total-cost` are declared as functions. The checker's
warnings about those leniencies and about requirements left out are dropped: every shared
PDDLStream domain would print them.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from types import ModuleType

from ..lang import Reporter, parse_text, read_source, strip_bom
from ..lang.checks import check_domain, check_problem
from ..lang.errors import Diagnostic, SourceError, TampError
from ..lang.model import Atom, Domain, FunctionDef, PredicateDef, Problem, TypedName, is_variable
from ..lang.stream_checks import changed_predicates, check_streams, stream_problem_options
from ..lang.stream_model import StreamFile
from .stream_code import CodeBindings, StreamFiles, StreamProblem, bind, load_module, module_problem, problem_values
from .facts import FactIndex
from .values import ValueTable

_LENIENT = ("used without the requirement", "is used but not declared in :functions")


@dataclass
class StreamTask:
    domain: Domain                  # completed: every predicate and function the run uses is declared
    problem: Problem
    streams: StreamFile
    code: CodeBindings
    values: ValueTable
    init: FactIndex                 # the problem's facts, as tuples of object names
    fluent_predicates: frozenset[str]   # predicates actions change
    derived_predicates: frozenset[str]
    stream_predicates: frozenset[str]   # predicates streams, rules or code make true
    object_types: dict[str, tuple[str, ...]] = field(default_factory=dict)   # declared objects and constants
    files: StreamFiles | None = None
    sources: dict[str, str] = field(default_factory=dict)
    warnings: list[Diagnostic] = field(default_factory=list)

    @property
    def initial_objects(self) -> list[str]:
        return list(self.values.by_name)


def load(files: StreamFiles, module: ModuleType | None = None, strict: bool = False) -> StreamTask:
    """Parse, check and bind; a SourceError listing every error found."""
    module = module or load_module(files.code)
    texts = {"domain": (str(files.domain), _text(files.domain)), "stream": (str(files.stream), _text(files.stream))}
    if files.problem is not None:
        texts["problem"] = (str(files.problem), _text(files.problem))
    return load_texts(texts, module, files, strict)


def load_texts(texts: dict[str, tuple[str, str]], module: ModuleType, files: StreamFiles | None = None,
               strict: bool = False) -> StreamTask:
    """The same from texts: role ('domain', 'problem', 'stream') -> (name for messages, text).

    Without a 'problem', the module's `problem()` builds it."""
    sources = {name: text for name, text in texts.values()}
    domain = _parse(texts["domain"], Domain, "domain")
    streams = _parse(texts["stream"], StreamFile, "stream", grammar="stream")
    values: dict = {}
    if "problem" in texts:
        problem = _parse(texts["problem"], Problem, "problem")
    else:
        problem, values = _problem_from_python(module_problem(module), domain)
    reporter = Reporter(sources=sources, strict=strict)
    check_stream_task(domain, streams, problem, reporter)
    reporter.raise_if_errors()
    warnings = reporter.warnings
    code = bind(streams, module)
    return build_task(domain, problem, streams, code, {**problem_values(module, problem), **values}, files,
                      sources, warnings)


def check_stream_task(domain: Domain, streams: StreamFile, problem: Problem | None, reporter: Reporter) -> None:
    """The checks of a PDDLStream task (the domain completed as PDDLStream lets one be, the problem,
    the stream file); the warnings about those leniencies are dropped: every shared PDDLStream
    domain would print them."""
    completed = complete_domain(domain, streams, problem)
    check_domain(completed, reporter)
    if not reporter.error_count:
        if problem is not None:
            check_problem(completed, problem, reporter, **stream_problem_options(streams))
        check_streams(domain, streams, reporter, problem)
    reporter.diagnostics[:] = [d for d in reporter.diagnostics
                               if d.severity != "warning" or not any(text in d.message for text in _LENIENT)]


def _parse(named: tuple[str, str], kind, role: str, grammar: str = "pddl"):
    name, text = named
    parsed = parse_text(text, name, grammar)
    if not isinstance(parsed, kind):
        raise TampError(f"{name}: this is not a {role} file")
    return parsed


def _text(path: Path) -> str:
    return strip_bom(read_source(path))


def build_task(domain: Domain, problem: Problem, streams: StreamFile, code: CodeBindings, values: dict,
               files: StreamFiles | None = None, sources=None, warnings=()) -> StreamTask:
    table = ValueTable()
    for c in domain.constants:
        table.add_initial(c.name, values.get(c.name))
    for o in problem.objects:
        table.add_initial(o.name, values.get(o.name))
    init = FactIndex()
    for atom in problem.init:
        for arg in atom.args:
            if table.get(arg) is None:
                table.add_initial(arg, values.get(arg))
        init.add((atom.predicate, *atom.args))
    return StreamTask(
        domain=complete_domain(domain, streams, problem), problem=problem, streams=streams, code=code, values=table,
        init=init, fluent_predicates=changed_predicates(domain),
        derived_predicates=frozenset(a.predicate for a in domain.axioms),
        stream_predicates=streams.certified_predicates(),
        object_types={o.name: o.types for o in (*domain.constants, *problem.objects)}, files=files,
        sources=dict(sources or {}), warnings=list(warnings))


def complete_domain(domain: Domain, streams: StreamFile, problem: Problem | None) -> Domain:
    """The domain with what PDDLStream lets a domain leave out: the predicates only the stream file
    or the initial state use, the stream file's functions, `total-cost`."""
    declared = {p.name for p in domain.predicates}
    arities = dict(streams.predicate_arities())
    for atom in problem.init if problem is not None else ():
        arities.setdefault(atom.predicate, len(atom.args))
    extra = [PredicateDef(name, tuple(TypedName(f"?x{i}") for i in range(arity)))
             for name, arity in sorted(arities.items()) if name not in declared]
    functions = {f.name for f in domain.functions}
    new_functions = [FunctionDef(f.name, f.params) for f in streams.functions if f.name not in functions]
    functions.update(f.name for f in new_functions)
    if _increases_total_cost(domain) and "total-cost" not in functions:
        new_functions.append(FunctionDef("total-cost", ()))
    if not extra and not new_functions:
        return domain
    return replace(domain, predicates=domain.predicates + tuple(extra),
                   functions=domain.functions + tuple(new_functions))


def _increases_total_cost(domain: Domain) -> bool:
    from ..lang.model import AndEffect, NumericEffect

    def visit(e) -> bool:
        if isinstance(e, NumericEffect):
            return e.fluent.name == "total-cost"
        if isinstance(e, AndEffect):
            return any(visit(p) for p in e.parts)
        return False

    return any(visit(a.effect) for a in domain.actions)


def _problem_from_python(made: StreamProblem, domain: Domain) -> tuple[Problem, dict]:
    """A Problem model from `problem()`: unnamed Python values in `init` get names (v1, v2 ...)."""
    table = ValueTable()
    for name in made.values:
        table.add_initial(str(name).lower(), made.values[name])
    atoms = []
    for item in made.init:
        if not isinstance(item, (tuple, list)) or not item or not isinstance(item[0], str):
            raise TampError(f"problem(): every init fact must be a tuple (predicate, arg, ...), not {item!r}")
        args = []
        for arg in item[1:]:
            if isinstance(arg, str) and not is_variable(arg):
                args.append(arg.lower())
            else:
                args.append(table.named_value(arg).name)
        atoms.append(Atom(item[0].lower(), tuple(args)))
    goal_text = f"(define (problem {made.name}) (:domain {domain.name}) (:goal {made.goal}))"
    try:
        parsed = parse_text(goal_text, "<problem() goal>")
    except SourceError as exc:
        raise TampError(f"problem(): the goal {made.goal!r} is not a PDDL formula:\n{exc.render()}") from None
    values = {name: obj.value for name, obj in table.by_name.items()}
    return Problem(made.name, domain.name, init=tuple(atoms), goal=parsed.goal), values

