/* h_add's relaxed exploration and h_FF's relaxed plan, compiled.
 *
 * This is hadd.py's `explore` and hff.py's `relaxed_plan`, step for step: the same operators
 * counted down in the same order, so every cost, supporter, h value and preferred operator is the
 * Python code's (tests/search/heuristics/test_kernel.py compares them state by state). The Python
 * code is the reference and the documentation; read it first. The order is the tie rule: an
 * operator keeps a fact it reached first, so which of several equally cheap achievers a fact keeps
 * is decided by the order facts leave the queue: of one cost, the last reached first, as they leave
 * hadd.py's heap of (cost, minus the order of the push). Here that is one last-in first-out list of
 * facts per cost reached and a heap of those costs (an exploration reaches few distinct costs), so a
 * push is a hash lookup and a prepend, and a pop takes the front of the cheapest list. With
 * fires_first (hadd.py's other rule) the lists are first in first out (an append at the tail), and
 * a later achiever at the same cost replaces the supporter if it fired as early and has a lower
 * number. The operators' counts are kept in 32 bits where no value can pass them (half the memory
 * the exploration walks at random), in 64 where one might (see explore).
 *
 * Nothing is allocated per evaluation but the preferred operators handed back, and the queue or
 * the walk's stack where they must grow.
 */
#include "_kernel.h"

/* the facts pushed at one cost: a list of nodes, last in first out (Fast Downward's order) or, with
 * fires_first, first in first out */
typedef struct { i64 fact, next; } Node;
typedef struct { i64 cost, head, tail; int queued; } Bucket;
/* an operator's h_add value so far and its preconditions not yet reached, side by side: the
 * exploration's one random access per precondition reads and writes both. In 32 bits each where
 * no value can pass 32 bits (every fact explored at a cost of at most narrow_limit), else in 64. */
typedef struct { uint32_t value, unsatisfied; } Count;
typedef struct { i64 value, unsatisfied; } WideCount;

typedef struct {
    PyObject_HEAD
    Py_ssize_t n_facts, n_ops, n_goals, n_actions, state_bytes, true_fact;
    /* the relaxed task (relaxed.py's RelaxedTask), each list as offsets and flat entries */
    i64 *fact_op_off, *fact_ops;  /* fact -> the operators it is a precondition of */
    i64 *pre_count, *op_cost, *eff_off, *effs, *op_action, *pre_off, *pres;
    i64 *goal;                    /* the goal facts, in the order h_FF's walk starts from */
    char *is_goal;
    i64 *plan_mark;               /* action + 1 -> the walk that counted it */
    i64 walk;
    /* per evaluation */
    i64 *cost, *supporter, *level;   /* level: the cost at which the supporter fired (fires_first only) */
    int fires_first;
    Count *count, *count_start;   /* per operator; count_start: its cost and all its preconditions */
    WideCount *wide_count, *wide_count_start;
    i64 narrow_limit;             /* the dearest fact the 32-bit counts may explore (-1: none) */
    i64 *fired;                   /* the operators one fact completes (room for every operator) */
    /* the queue: nodes, buckets, a heap of the non-empty buckets by cost, and a hash table from
     * cost to bucket whose slots count as empty unless stamped in this exploration */
    Node *nodes;
    Py_ssize_t n_nodes, node_capacity;
    Bucket *buckets;
    Py_ssize_t n_buckets, bucket_capacity;
    i64 *order;
    Py_ssize_t order_len, order_capacity;
    i64 *slot_bucket, *slot_stamp;
    Py_ssize_t slot_mask;
    i64 stamp;
    i64 last_cost, last_bucket;                 /* the bucket of the previous push: most pushes' */
    i64 *stack;
    Py_ssize_t stack_capacity;
    unsigned char *bits;
    PyObject *dead_end;
} Exploration;

static void
Exploration_dealloc(Exploration *self)
{
    i64 *arrays[] = {
        self->fact_op_off, self->fact_ops, self->pre_count, self->op_cost, self->eff_off, self->effs,
        self->op_action, self->pre_off, self->pres, self->goal, self->plan_mark, self->cost,
        self->supporter, self->level, self->fired, self->stack, self->order,
        self->slot_bucket, self->slot_stamp,
    };
    for (size_t i = 0; i < sizeof(arrays) / sizeof(arrays[0]); i++)
        PyMem_Free(arrays[i]);
    PyMem_Free(self->count);
    PyMem_Free(self->count_start);
    PyMem_Free(self->wide_count);
    PyMem_Free(self->wide_count_start);
    PyMem_Free(self->is_goal);
    PyMem_Free(self->nodes);
    PyMem_Free(self->buckets);
    PyMem_Free(self->bits);
    Py_XDECREF(self->dead_end);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Exploration(n_facts, true_fact, state_bytes, goal, fact_op_off, fact_ops, pre_count, op_cost,
 *             eff_off, effs, op_action, pre_off, pres, dead_end, fires_first): see kernel.py, which
 * builds the lists. */
static int
Exploration_init(Exploration *self, PyObject *args, PyObject *kwargs)
{
    PyObject *goal, *fact_op_off, *fact_ops, *pre_count, *op_cost, *eff_off, *effs, *op_action, *pre_off;
    PyObject *pres, *dead_end;
    Py_ssize_t n_facts, true_fact, state_bytes, n_ops, n_offsets;
    int fires_first;
    if (!PyArg_ParseTuple(args, "nnnOOOOOOOOOOOp", &n_facts, &true_fact, &state_bytes, &goal, &fact_op_off,
                          &fact_ops, &pre_count, &op_cost, &eff_off, &effs, &op_action, &pre_off, &pres,
                          &dead_end, &fires_first))
        return -1;
    if (self->cost != NULL) {
        PyErr_SetString(PyExc_RuntimeError, "an Exploration is built once");
        return -1;
    }
    self->n_facts = n_facts;
    self->true_fact = true_fact;
    self->fires_first = fires_first;
    self->state_bytes = state_bytes;
    if (!(self->goal = int_array(goal, &self->n_goals)) ||
        !(self->fact_op_off = int_array(fact_op_off, &n_offsets)) ||
        !(self->fact_ops = int_array(fact_ops, NULL)) || !(self->pre_count = int_array(pre_count, &n_ops)) ||
        !(self->op_cost = int_array(op_cost, NULL)) || !(self->eff_off = int_array(eff_off, NULL)) ||
        !(self->effs = int_array(effs, NULL)) || !(self->op_action = int_array(op_action, NULL)) ||
        !(self->pre_off = int_array(pre_off, NULL)) || !(self->pres = int_array(pres, NULL)))
        return -1;
    if (n_offsets != n_facts + 1) {
        PyErr_SetString(PyExc_ValueError, "fact_op_off needs one entry more than there are facts");
        return -1;
    }
    self->n_ops = n_ops;
    self->n_actions = 0;
    for (Py_ssize_t op = 0; op < n_ops; op++)
        if (self->op_action[op] + 1 > self->n_actions)
            self->n_actions = self->op_action[op] + 1;
    Py_ssize_t n = n_facts > 0 ? n_facts : 1;
    if (!(self->is_goal = alloc_array(n, 1)) || !(self->cost = alloc_array(n, sizeof(i64))) ||
        !(self->supporter = alloc_array(n, sizeof(i64))) || !(self->level = alloc_array(n, sizeof(i64))) ||
        !(self->count = alloc_array(n_ops, sizeof(Count))) ||
        !(self->count_start = alloc_array(n_ops, sizeof(Count))) ||
        !(self->wide_count = alloc_array(n_ops, sizeof(WideCount))) ||
        !(self->wide_count_start = alloc_array(n_ops, sizeof(WideCount))) ||
        !(self->fired = alloc_array(n_ops, sizeof(i64))) ||
        !(self->plan_mark = alloc_array(self->n_actions + 1, sizeof(i64))) ||
        !(self->bits = alloc_array(state_bytes, 1)))
        return -1;
    for (Py_ssize_t i = 0; i < self->n_goals; i++)
        self->is_goal[self->goal[i]] = 1;
    /* an operator's value is its cost plus at most its preconditions' count times the dearest
     * fact explored; the goal operator's (no effects) may wrap, it reaches nothing */
    i64 dearest = 0, most_preconditions = 1;
    for (Py_ssize_t op = 0; op < n_ops; op++) {
        i64 c = self->op_cost[op];
        self->wide_count_start[op] = (WideCount){c, self->pre_count[op]};
        self->count_start[op] = (Count){(uint32_t)c, (uint32_t)self->pre_count[op]};
        if (self->eff_off[op + 1] > self->eff_off[op]) {
            dearest = c > dearest ? c : dearest;
            most_preconditions = self->pre_count[op] > most_preconditions ? self->pre_count[op] : most_preconditions;
        }
        if (self->pre_count[op] > UINT32_MAX)
            dearest = UINT32_MAX + (i64)1;
    }
    self->narrow_limit = dearest > UINT32_MAX ? -1 : (UINT32_MAX - dearest) / most_preconditions;
    self->node_capacity = 2 * n + 16;
    self->bucket_capacity = self->order_capacity = 64;
    self->slot_mask = 127;                      /* twice the buckets, a power of two, minus one */
    self->stack_capacity = self->n_goals + 64;
    if (!(self->nodes = alloc_array(self->node_capacity, sizeof(Node))) ||
        !(self->buckets = alloc_array(self->bucket_capacity, sizeof(Bucket))) ||
        !(self->order = alloc_array(self->order_capacity, sizeof(i64))) ||
        !(self->slot_bucket = alloc_array(self->slot_mask + 1, sizeof(i64))) ||
        !(self->slot_stamp = alloc_array(self->slot_mask + 1, sizeof(i64))) ||
        !(self->stack = alloc_array(self->stack_capacity, sizeof(i64))))
        return -1;
    Py_INCREF(dead_end);
    self->dead_end = dead_end;
    return 0;
}

static inline Py_ssize_t
slot_of(const Exploration *self, i64 cost)
{
    return (Py_ssize_t)(((uint64_t)cost * 0x9E3779B97F4A7C15ull) >> 40) & self->slot_mask;
}

/* Twice the slots, the buckets of this exploration hashed in again. */
static int
grow_slots(Exploration *self)
{
    Py_ssize_t n = 2 * (self->slot_mask + 1);
    i64 *slot_bucket = alloc_array(n, sizeof(i64)), *slot_stamp = alloc_array(n, sizeof(i64));
    if (slot_bucket == NULL || slot_stamp == NULL) {
        PyMem_Free(slot_bucket);
        PyMem_Free(slot_stamp);
        return -1;
    }
    PyMem_Free(self->slot_bucket);
    PyMem_Free(self->slot_stamp);
    self->slot_bucket = slot_bucket;
    self->slot_stamp = slot_stamp;
    self->slot_mask = n - 1;
    for (Py_ssize_t b = 0; b < self->n_buckets; b++) {
        Py_ssize_t i = slot_of(self, self->buckets[b].cost);
        while (slot_stamp[i] == self->stamp)
            i = (i + 1) & self->slot_mask;
        slot_stamp[i] = self->stamp;
        slot_bucket[i] = b;
    }
    return 0;
}

/* The heap of queued buckets, by cost (distinct: one bucket a cost). */
static void
order_push(Exploration *self, i64 b)
{
    i64 *h = self->order;
    const Bucket *buckets = self->buckets;
    i64 cost = buckets[b].cost;
    Py_ssize_t i = self->order_len++;
    while (i > 0) {
        Py_ssize_t parent = (i - 1) >> 1;
        if (buckets[h[parent]].cost <= cost)
            break;
        h[i] = h[parent];
        i = parent;
    }
    h[i] = b;
}

static void
order_pop(Exploration *self)
{
    i64 *h = self->order;
    const Bucket *buckets = self->buckets;
    i64 last = h[--self->order_len];
    i64 cost = buckets[last].cost;
    Py_ssize_t n = self->order_len, i = 0;
    while (1) {
        Py_ssize_t child = 2 * i + 1;
        if (child >= n)
            break;
        if (child + 1 < n && buckets[h[child + 1]].cost < buckets[h[child]].cost)
            child++;
        if (buckets[h[child]].cost >= cost)
            break;
        h[i] = h[child];
        i = child;
    }
    if (n > 0)
        h[i] = last;
}

static inline void
queue_reset(Exploration *self)
{
    self->n_nodes = 0;
    self->n_buckets = 0;
    self->order_len = 0;
    self->stamp++;
    self->last_bucket = -1;
}

/* `fact` at the front of the list of `cost` (with fires_first, at its end). */
static int
queue_push(Exploration *self, i64 cost, i64 fact)
{
    i64 b = -1;
    if (self->last_bucket >= 0 && self->last_cost == cost) {
        b = self->last_bucket;
        goto push;
    }
    Py_ssize_t i = slot_of(self, cost);
    while (self->slot_stamp[i] == self->stamp) {
        if (self->buckets[self->slot_bucket[i]].cost == cost) {
            b = self->slot_bucket[i];
            break;
        }
        i = (i + 1) & self->slot_mask;
    }
    if (b < 0) {                                /* the first fact at this cost */
        if (reserve((void **)&self->buckets, &self->bucket_capacity, self->n_buckets + 1, sizeof(Bucket)) < 0 ||
            reserve((void **)&self->order, &self->order_capacity, self->n_buckets + 1, sizeof(i64)) < 0)
            return -1;
        b = self->n_buckets++;
        self->buckets[b] = (Bucket){cost, -1, -1, 0};
        self->slot_stamp[i] = self->stamp;
        self->slot_bucket[i] = b;
        if (2 * self->n_buckets > self->slot_mask && grow_slots(self) < 0)
            return -1;
    }
    self->last_cost = cost;
    self->last_bucket = b;
push:
    if (reserve((void **)&self->nodes, &self->node_capacity, self->n_nodes + 1, sizeof(Node)) < 0)
        return -1;
    i64 node = self->n_nodes++;
    Bucket *bucket = &self->buckets[b];
    if (!self->fires_first) {                   /* last in first out: the tail is not kept */
        self->nodes[node] = (Node){fact, bucket->head};
        bucket->head = node;
    }
    else {
        self->nodes[node] = (Node){fact, -1};
        if (bucket->tail < 0)
            bucket->head = node;
        else
            self->nodes[bucket->tail].next = node;
        bucket->tail = node;
    }
    if (!bucket->queued) {
        bucket->queued = 1;
        order_push(self, b);
    }
    return 0;
}

/* The front of the cheapest list (the queue is not empty). */
static inline i64
queue_pop(Exploration *self, i64 *cost)
{
    Bucket *bucket = &self->buckets[self->order[0]];
    i64 node = bucket->head;
    *cost = bucket->cost;
    bucket->head = self->nodes[node].next;
    if (bucket->head < 0) {
        bucket->tail = -1;
        bucket->queued = 0;
        order_pop(self);
    }
    return self->nodes[node].fact;
}

static int
read_state(Exploration *self, PyObject *state)
{
    return read_bits(state, self->bits, self->state_bytes, self->true_fact);
}

/* hadd.py's explore from the state in self->bits, with 32-bit counts (narrow) or 64-bit ones: 1 when
 * every goal was reached, 0 when not, 2 when a narrow exploration reached a fact dearer than
 * narrow_limit (its counts might pass 32 bits), -1 on an error (out of memory). Inlined once each
 * way, so neither tests which it is in its loops. */
static inline __attribute__((always_inline)) int
explore_counting(Exploration *self, const int narrow)
{
    i64 *cost = self->cost, *supporter = self->supporter, *level = self->level;
    const int fires_first = self->fires_first;
    Count *count = self->count;
    WideCount *wide_count = self->wide_count;
    i64 *fired = self->fired;
    const i64 *op_cost = self->op_cost, *effs = self->effs, *eff_off = self->eff_off;
    const i64 limit = narrow ? self->narrow_limit : INFINITE_COST;
    for (Py_ssize_t f = 0; f < self->n_facts; f++) {
        cost[f] = INFINITE_COST;
        supporter[f] = -1;
    }
    if (narrow)
        memcpy(count, self->count_start, (size_t)self->n_ops * sizeof(Count));
    else
        memcpy(wide_count, self->wide_count_start, (size_t)self->n_ops * sizeof(WideCount));
    queue_reset(self);
    cost[self->true_fact] = 0;
    if (queue_push(self, 0, self->true_fact) < 0)
        return -1;
    for (Py_ssize_t i = 0; i < self->state_bytes; i++) {
        unsigned b = self->bits[i];
        for (int j = 0; b; j++, b >>= 1)
            if (b & 1) {
                i64 f = 8 * (i64)i + j;
                cost[f] = 0;
                if (queue_push(self, 0, f) < 0)
                    return -1;
            }
    }
    if (!self->n_goals)
        return 1;
    Py_ssize_t remaining = self->n_goals;
    while (self->order_len) {
        i64 c;
        i64 f = queue_pop(self, &c);
        if (cost[f] < c)
            continue;                           /* settled before, at a lower cost */
        if (narrow && c > limit)
            return 2;
        if (self->is_goal[f] && !--remaining)
            return 1;
        /* count the fact's operators down, then fire those it completed, in the same order: the
         * count-down does not branch on whether an operator fires (a branch that goes either way
         * mispredicts), and firing touches only the facts' arrays, not the counts */
        Py_ssize_t n_fired = 0;
        for (i64 k = self->fact_op_off[f], end = self->fact_op_off[f + 1]; k < end; k++) {
            i64 op = self->fact_ops[k];
            if (narrow) {
                Count *counted = &count[op];
                counted->value += (uint32_t)c;
                fired[n_fired] = op;
                n_fired += --counted->unsatisfied == 0;
            }
            else {
                /* a sum past INFINITE_COST reaches nothing, in Python as here: held there, so that
                 * many dear preconditions cannot overflow */
                WideCount *counted = &wide_count[op];
                i64 v = counted->value + c;
                counted->value = v > INFINITE_COST ? INFINITE_COST + 1 : v;
                fired[n_fired] = op;
                n_fired += --counted->unsatisfied == 0;
            }
        }
        for (Py_ssize_t i = 0; i < n_fired; i++) {
            i64 op = fired[i], v = narrow ? (i64)count[op].value : wide_count[op].value;
            for (i64 x = eff_off[op], x_end = eff_off[op + 1]; x < x_end; x++) {
                i64 e = effs[x];
                if (v < cost[e]) {
                    cost[e] = v;
                    supporter[e] = op;
                    if (fires_first)
                        level[e] = c;
                    if (queue_push(self, v, e) < 0)
                        return -1;
                }
                /* level[e] is read only once this evaluation has set it: a fact of the state (cost 0,
                 * level not set) is not reached again at cost 0 by an operator of positive cost */
                else if (fires_first && v == cost[e] && op_cost[op] && c == level[e] && op < supporter[e])
                    supporter[e] = op;
            }
        }
    }
    return remaining ? 0 : 1;
}

/* The exploration with 32-bit counts, again with 64-bit ones where those might not hold. */
static int
explore(Exploration *self)
{
    int reached = self->narrow_limit >= 0 ? explore_counting(self, 1) : 2;
    return reached == 2 ? explore_counting(self, 0) : reached;
}

static int
explore_state(Exploration *self, PyObject *state)
{
    return read_state(self, state) < 0 ? -1 : explore(self);
}

/* The goals' costs summed in Python ints, where 64 bits would overflow. */
static PyObject *
goal_cost_sum(Exploration *self)
{
    PyObject *h = PyLong_FromLong(0);
    for (Py_ssize_t i = 0; h != NULL && i < self->n_goals; i++) {
        PyObject *c = PyLong_FromLongLong(self->cost[self->goal[i]]);
        PyObject *sum = c == NULL ? NULL : PyNumber_Add(h, c);
        Py_XDECREF(c);
        Py_DECREF(h);
        h = sum;
    }
    return h;
}

static PyObject *
Exploration_hadd(Exploration *self, PyObject *state)
{
    int reached = explore_state(self, state);
    if (reached < 0)
        return NULL;
    if (!reached)
        return Py_NewRef(self->dead_end);
    i64 h = 0;
    for (Py_ssize_t i = 0; i < self->n_goals; i++)
        if (__builtin_add_overflow(h, self->cost[self->goal[i]], &h))
            return goal_cost_sum(self);
    return PyLong_FromLongLong(h);
}

/* hff.py's walk back over the supporters: h, and where `preferred` is a list, the relaxed plan's
 * actions applicable in the state appended to it in the order the walk meets them. */
static PyObject *
relaxed_plan(Exploration *self, PyObject *state, PyObject *preferred)
{
    int reached = explore_state(self, state);
    if (reached < 0)
        return NULL;
    if (!reached)
        return Py_NewRef(self->dead_end);
    i64 *supporter = self->supporter;
    const unsigned char *bits = self->bits;
    i64 walk = ++self->walk, h = 0;
    Py_ssize_t top = 0;
    if (reserve((void **)&self->stack, &self->stack_capacity, self->n_goals, sizeof(i64)) < 0)
        return NULL;
    for (Py_ssize_t i = 0; i < self->n_goals; i++)
        self->stack[top++] = self->goal[i];
    while (top) {
        i64 f = self->stack[--top];
        i64 op = supporter[f];
        if (op < 0)
            continue;                           /* holds in the state, or explained already */
        supporter[f] = -1;
        i64 a = self->op_action[op];
        if (self->plan_mark[a + 1] != walk) {   /* axioms share action -1: counted once, cost 0 */
            self->plan_mark[a + 1] = walk;
            h += self->op_cost[op];
        }
        i64 first = self->pre_off[op], last = self->pre_off[op + 1];
        if (preferred != NULL && a >= 0) {
            int applicable = 1;
            for (i64 x = first; x < last && applicable; x++) {
                i64 p = self->pres[x];
                if (p != self->true_fact && !(bits[p >> 3] >> (p & 7) & 1))
                    applicable = 0;
            }
            if (applicable && append_int(preferred, a) < 0)
                return NULL;
        }
        if (reserve((void **)&self->stack, &self->stack_capacity, top + (last - first), sizeof(i64)) < 0)
            return NULL;
        for (i64 x = first; x < last; x++)
            self->stack[top++] = self->pres[x];
    }
    return PyLong_FromLongLong(h);
}

static PyObject *
Exploration_hff(Exploration *self, PyObject *state)
{
    return relaxed_plan(self, state, NULL);
}

static PyObject *
Exploration_hff_preferred(Exploration *self, PyObject *args)
{
    PyObject *state, *preferred;
    if (!PyArg_ParseTuple(args, "OO!", &state, &PyList_Type, &preferred))
        return NULL;
    return relaxed_plan(self, state, preferred);
}

static PyObject *
int_list(const i64 *values, Py_ssize_t n)
{
    PyObject *out = PyList_New(n);
    if (out == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *v = PyLong_FromLongLong(values[i]);
        if (v == NULL) {
            Py_DECREF(out);
            return NULL;
        }
        PyList_SET_ITEM(out, i, v);
    }
    return out;
}

/* What hadd.py's explore(rt, state) returns: (cost, supporter) lists, or None. For tests. */
static PyObject *
Exploration_explore(Exploration *self, PyObject *state)
{
    int reached = explore_state(self, state);
    if (reached < 0)
        return NULL;
    if (!reached)
        Py_RETURN_NONE;
    PyObject *cost = int_list(self->cost, self->n_facts);
    PyObject *supporter = int_list(self->supporter, self->n_facts);
    if (cost == NULL || supporter == NULL) {
        Py_XDECREF(cost);
        Py_XDECREF(supporter);
        return NULL;
    }
    PyObject *out = PyTuple_Pack(2, cost, supporter);
    Py_DECREF(cost);
    Py_DECREF(supporter);
    return out;
}

static PyMethodDef Exploration_methods[] = {
    {"hadd", (PyCFunction)Exploration_hadd, METH_O, "hadd(state) -> h_add, or the dead-end value"},
    {"hff", (PyCFunction)Exploration_hff, METH_O, "hff(state) -> h_FF, or the dead-end value"},
    {"hff_preferred", (PyCFunction)Exploration_hff_preferred, METH_VARARGS,
     "hff_preferred(state, preferred: list) -> h_FF; appends the preferred operators to the list"},
    {"explore", (PyCFunction)Exploration_explore, METH_O,
     "explore(state) -> (cost, supporter) lists, or None where the goal is unreachable"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject ExplorationType = KERNEL_TYPE(Exploration, "tampcli.search.heuristics._exploration.Exploration",
    "h_add's relaxed exploration and h_FF's relaxed plan over one relaxed task");

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_exploration",
    "The compiled relaxed exploration (see tampcli/search/heuristics/kernel.py).", -1, NULL,
};

PyMODINIT_FUNC
PyInit__exploration(void)
{
    return module_with_type(&module, &ExplorationType, "Exploration");
}
