"""The binding and adaptive algorithms: a queue of skeletons whose bindings share samples.

A *binding node* is a skeleton with its first k stream-plan entries bound to real values.
Expanding it takes the next value of entry k's instance - one already made (for this or
another skeleton: instances and their outputs are shared), or a new sample - and adds a
child node with entry k bound; the node stays in the queue for the values after that. A
node whose call certifies nothing, or whose subtree dies (a test fails below it), counts a
failure; failures climb to every ancestor, halved at each level, so a placement that no
test accepts loses priority as a whole, and more slowly than the entry failing below it.
A child with every entry bound is checked against the real facts: a plan.

* binding: expand the fresh nodes (not failed since they were made or refreshed), deepest
  first; when none is fresh, plan again with the instances called since the last plan
  disabled (as the focused algorithm does). A skeleton found again refreshes its nodes and
  is sampled anew the focused way (one call per instance of its stream plan): the planner
  found it for values not made yet, which its queued bindings cannot hand out.
* adaptive: each step, every live node volunteers with probability exp(-failures / tau)
  (the run's seeded generator decides); one volunteer, chosen with that weight, is expanded;
  when none volunteers - every binding has failed often - or when the CPU time spent sampling
  (the stream calls, and bringing the closure up to date with their values as they are made)
  has outgrown the CPU time spent planning (grounding and search), it plans again. Small tau
  gives up on failing bindings fast; large tau insists on them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from .engine import Run
from .focused import sample_skeleton
from .result import UNSOLVABLE
from .skeleton import Skeleton


FAILURE_DECAY = 0.5


@dataclass(eq=False)
class Node:
    skeleton: Skeleton
    index: int                       # the next entry to bind
    mapping: dict
    parent: Node | None = None
    used: int = 0                    # values of the entry's instance this node has handed out
    failures: float = 0.0            # failures below it, each counted less the farther down it was
    fresh: bool = True
    dead: bool = False
    children: list = field(default_factory=list)

    def weight(self, tau: float) -> float:
        return math.exp(-min(self.failures / tau, 700.0))    # never 0.0: a weight of zero cannot be drawn

    @property
    def waiting(self) -> bool:
        """A value it handed out is still being bound below it, and nothing there has failed yet:
        another value now would be a sample no binding needs yet."""
        return self.failures == 0 and any(not c.dead for c in self.children)


@dataclass
class SkeletonQueue:
    run: Run
    nodes: list[Node] = field(default_factory=list)
    by_signature: dict[tuple, Skeleton] = field(default_factory=dict)
    called: set[int] = field(default_factory=set)     # instances called since the last plan

    @property
    def live(self) -> list[Node]:
        self.nodes = [n for n in self.nodes if not n.dead]
        return self.nodes

    @property
    def ready(self) -> list[Node]:
        """The live nodes worth expanding now (not waiting on a value they handed out)."""
        return [n for n in self.live if not n.waiting]

    def add(self, skeleton: Skeleton):
        """Queue a skeleton (a known one: refresh its bindings); a StreamSolution if it needs no sampling."""
        known = self.by_signature.get(skeleton.signature)
        if known is not None:
            self.run.record(skeleton, f"the same as skeleton {known.number}: its bindings are tried again")
            for n in self.live:
                if n.skeleton is known:
                    n.fresh = True
            if not any(n.skeleton is known for n in self.nodes):
                self.nodes.append(Node(known, 0, {}))
            return None
        self.by_signature[skeleton.signature] = skeleton
        root = Node(skeleton, 0, {})
        if not skeleton.entries:
            return self._complete(root)
        self.nodes.append(root)
        return None

    def refresh(self) -> None:
        for n in self.live:
            n.fresh = True

    def _fail(self, node: Node | None) -> None:
        # Halved at each level up: a binding whose every extension fails loses priority as a
        # whole, but less than the node that keeps failing below it, so that a new value
        # above (another placement) becomes likelier than yet another value of the failing
        # entry (another IK solution for the same placement).
        share = 1.0
        while node is not None:
            node.failures += share
            node.fresh = False
            node = node.parent
            share *= FAILURE_DECAY

    def expand(self, node: Node):
        """Bind the node's next entry once; a StreamSolution if that completes a plan."""
        run = self.run
        entries = node.skeleton.entries
        if node.index == len(entries):
            return self._complete(node)
        entry = entries[node.index]
        if entry.certifier.stream is None:           # a rule: nothing to call
            node.dead = True
            return self._child(node, node.mapping)
        inst = run.instance_for(entry, node.mapping, node.skeleton.steps)
        if inst is None:
            node.dead = True
            self._fail(node.parent)
            return None
        self.called.add(id(inst))           # used since the last plan: no placeholders for it now
        if node.used >= len(inst.outputs) and not inst.exhausted:
            if not run.ev.call(inst):
                run.record(node.skeleton, f"failed at {inst.label()}")
                self._fail(node)
                if inst.exhausted and node.used >= len(inst.outputs):
                    node.dead = True
                return None
        if node.used >= len(inst.outputs):           # exhausted, every value handed out
            node.dead = True
            self._fail(node.parent)
            return None
        outputs = inst.outputs[node.used]
        node.used += 1
        return self._child(node, run.bind(entry, node.mapping, outputs))

    def _child(self, node: Node, mapping: dict):
        child = Node(node.skeleton, node.index + 1, mapping, node)
        node.children.append(child)
        if child.index == len(node.skeleton.entries):
            return self._complete(child)
        self.nodes.append(child)
        return None

    def _complete(self, node: Node):
        real, trace = self.run.verify(node.skeleton.steps, node.mapping)
        node.dead = True
        if trace is not None and trace.valid:
            self.run.record(node.skeleton, "solved")
            return self.run.solution(real)
        self.run.record(node.skeleton, "bound, but the plan " + (trace.failure if trace else "kept a placeholder"))
        self._fail(node.parent)
        return None


FOUND, KNOWN, REENABLED, RAISED, STUCK, HOPELESS = "found", "known", "re-enabled", "raised", "stuck", "hopeless"


def _plan_again(run: Run, queue: SkeletonQueue):
    """Search for a skeleton and queue it, or make the next search different; (how, solution).

    KNOWN: the skeleton was queued already; RAISED: the same closure is searched harder, or the
    limit went up (`Run.widen`, as in the focused algorithm); STUCK: no skeleton, and only new
    samples for the queued ones can change that; HOPELESS: no skeleton, no binding queued,
    nothing left to change."""
    skeleton, closure = run.find_skeleton(run.limit, lambda inst: id(inst) not in queue.called,
                                          budgeted=bool(queue.called))
    if skeleton is not None:
        # The instances called stay without placeholders until a search fails, as in the focused
        # algorithm: otherwise the search keeps finding the skeleton whose bindings just failed.
        if skeleton.signature in queue.by_signature:
            # Found again: the planner still counts on its placeholders, values not made yet.
            # Its queued bindings hand out the values made already; sample it anew, as the
            # focused algorithm would, or the next search finds it again (and again).
            queue.add(skeleton)
            return KNOWN, sample_skeleton(run, skeleton, queue.called)
        return FOUND, queue.add(skeleton)
    if queue.called:
        queue.called.clear()
        return REENABLED, None
    if closure.cut:
        run.widen()
        return RAISED, None
    if queue.live:
        queue.refresh()
        return STUCK, None
    return HOPELESS, None


def _sampling_outgrew_planning(run: Run) -> bool:
    """Whether sampling has taken longer than planning. Sampling's side is the stream calls and
    the closure, whose growth the new values cause: it grows with their products (every pair of
    configurations is a motion instance), so counted on planning's side its growth would buy
    more sampling, which would grow it more (handover-direct: docs/performance.md); it is grown
    after each sample (Run.absorb_samples), so its cost is seen before the next. Both in this
    process's CPU time: in wall time a search the machine's other processes held up would buy
    sampling with the wait (handover-direct with pauses in its searches: 250-300 samples, not 24)."""
    return run.ev.sample_cpu + run.closure_cpu + run.absorb_cpu > run.search_cpu - run.closure_cpu


def binding(run: Run):
    run.limit = run.initial_limit()
    queue = SkeletonQueue(run)
    while True:
        stop = run.stop_reason()
        if stop:
            return run.failure(stop)
        fresh = [n for n in queue.ready if n.fresh]
        if not fresh:
            status, solution = _plan_again(run, queue)
            if solution is not None:
                return solution
            if status == HOPELESS:
                return run.failure(UNSOLVABLE, unsolvable_optimistically=True)
            continue
        node = max(fresh, key=lambda n: (n.index, -n.failures))
        solution = queue.expand(node)
        if solution is not None:
            return solution


def adaptive(run: Run):
    """Each live binding volunteers with probability exp(-failures / tau); plan when none does,
    when sampling has taken longer than planning, or when the queue is empty."""
    run.limit = run.initial_limit()
    tau = run.options.tau
    queue = SkeletonQueue(run)
    must_sample = False             # after finding a known skeleton, or when planning cannot help
    while True:
        stop = run.stop_reason()
        if stop:
            return run.failure(stop)
        live = queue.ready
        volunteers = [n for n in live if run.rng.random() < n.weight(tau)]
        if not live:
            search = True
        elif must_sample:
            search = False
            volunteers = volunteers or live
        else:
            search = not volunteers or _sampling_outgrew_planning(run)
        if search:
            status, solution = _plan_again(run, queue)
            if solution is not None:
                return solution
            if status == HOPELESS:
                return run.failure(UNSOLVABLE, unsolvable_optimistically=True)
            must_sample = status in (KNOWN, STUCK)
            continue
        must_sample = False
        node = run.rng.choices(volunteers, weights=[n.weight(tau) for n in volunteers])[0]
        samples = run.ev.samples
        solution = queue.expand(node)
        if solution is not None:
            return solution
        if run.ev.samples > samples:
            # what a sample costs the closure shows at once, before the balance buys the next
            # one: counted at the next search instead, one search the machine held up (1 s)
            # bought 38 samples whose closure took 7 s, which the balance then paid back in kind
            run.absorb_samples()
