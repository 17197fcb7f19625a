/* LM-cut, compiled: tampcli/search/heuristics/lmcut.py step for step (read it first: it is the
 * reference and says why each rule is there). The same first h_max exploration, the same goal
 * operator's supporter, the same plateau marking with its tie rule, the same cut, the same
 * incremental h_max update after each cut, and the same reuse of the parent's cuts for a
 * successor; tests/search/heuristics/test_kernel.py compares the values state by state.
 *
 * Order matters even where it seems not to: the h_max update after a cut starts from the cut's
 * operators in turn, and one may lower the supporter of another before that one is looked at, so
 * the cut is taken in the order its operators were met, here as in lmcut.py (which once iterated a
 * set there, and gave other values on some states of elevators).
 */
#include "_kernel.h"

typedef struct { i64 cost; i64 fact; } Key;

typedef struct {
    PyObject_HEAD
    Py_ssize_t n, n_ops, n_actions, state_bytes, n_goals;
    i64 true_fact, goal_fact, goal_op;
    i64 *pre_off, *pres, *eff_off, *effs, *fops_off, *fops, *ach_off, *achs;
    i64 *base_cost, *counts, *goal, *op_of_action;
    /* per evaluation */
    i64 *hmax, *supporter, *unsatisfied, *reaching, *cost, *live;
    char *is_start, *zone, *dead;
    i64 *blocked_mark, *killed_mark, mark;
    i64 *sup_head, *sup_tail, *sup_next, *sup_op;
    Py_ssize_t sup_used, sup_capacity;
    i64 *plateau, *stack, *doomed, *blocked, *cut;
    Key *heap;
    Py_ssize_t heap_len, heap_capacity;
    unsigned char *bits;
    /* the last parent's cuts, for evaluate_successor */
    PyObject *parent;
    i64 *cut_ops, *cut_off, *cut_share;
    Py_ssize_t n_cuts, cut_ops_capacity, cut_share_capacity, cut_off_capacity;
    i64 *work_cost;
    PyObject *dead_end;
} LMCut;

static void
LMCut_dealloc(LMCut *self)
{
    i64 *arrays[] = {
        self->pre_off, self->pres, self->eff_off, self->effs, self->fops_off, self->fops, self->ach_off,
        self->achs, self->base_cost, self->counts, self->goal, self->op_of_action, self->hmax,
        self->supporter, self->unsatisfied, self->reaching, self->cost, self->live, self->blocked_mark,
        self->killed_mark, self->sup_head, self->sup_tail, self->sup_next, self->sup_op, self->plateau,
        self->stack, self->doomed, self->blocked, self->cut, self->cut_ops, self->cut_off,
        self->cut_share, self->work_cost,
    };
    for (size_t i = 0; i < sizeof(arrays) / sizeof(arrays[0]); i++)
        PyMem_Free(arrays[i]);
    PyMem_Free(self->is_start);
    PyMem_Free(self->zone);
    PyMem_Free(self->dead);
    PyMem_Free(self->heap);
    PyMem_Free(self->bits);
    Py_XDECREF(self->parent);
    Py_XDECREF(self->dead_end);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* LMCut(n, true_fact, state_bytes, goal, pre_off, pres, eff_off, effs, fops_off, fops, ach_off,
 *       achs, base_cost, op_action, n_actions, dead_end): see kernel.py. */
static int
LMCut_init(LMCut *self, PyObject *args, PyObject *kwargs)
{
    (void)kwargs;
    PyObject *goal, *pre_off, *pres, *eff_off, *effs, *fops_off, *fops, *ach_off, *achs, *base_cost;
    PyObject *op_action, *dead_end;
    Py_ssize_t n, true_fact, state_bytes, n_actions, n_ops;
    if (!PyArg_ParseTuple(args, "nnnOOOOOOOOOOOnO", &n, &true_fact, &state_bytes, &goal, &pre_off, &pres,
                          &eff_off, &effs, &fops_off, &fops, &ach_off, &achs, &base_cost, &op_action,
                          &n_actions, &dead_end))
        return -1;
    if (self->hmax != NULL) {
        PyErr_SetString(PyExc_RuntimeError, "an LMCut is built once");
        return -1;
    }
    i64 *actions = NULL;
    self->n = n;
    self->true_fact = true_fact;
    self->goal_fact = n - 1;
    self->state_bytes = state_bytes;
    self->n_actions = n_actions;
    if (!(self->goal = int_array(goal, &self->n_goals)) || !(self->pre_off = int_array(pre_off, NULL)) ||
        !(self->pres = int_array(pres, NULL)) || !(self->eff_off = int_array(eff_off, NULL)) ||
        !(self->effs = int_array(effs, NULL)) || !(self->fops_off = int_array(fops_off, NULL)) ||
        !(self->fops = int_array(fops, NULL)) || !(self->ach_off = int_array(ach_off, NULL)) ||
        !(self->achs = int_array(achs, NULL)) || !(self->base_cost = int_array(base_cost, &n_ops)) ||
        !(actions = int_array(op_action, NULL)))
        return -1;
    self->n_ops = n_ops;
    self->goal_op = n_ops - 1;
    if (!(self->op_of_action = alloc_array(n_actions, sizeof(i64))) ||
        !(self->counts = alloc_array(n_ops, sizeof(i64)))) {
        PyMem_Free(actions);
        return -1;
    }
    for (Py_ssize_t a = 0; a < n_actions; a++)
        self->op_of_action[a] = -1;
    for (Py_ssize_t op = 0; op < n_ops; op++) {
        if (actions[op] >= 0 && actions[op] < n_actions)
            self->op_of_action[actions[op]] = op;   /* the last operator of the action, as lmcut.py */
        self->counts[op] = self->pre_off[op + 1] - self->pre_off[op];
    }
    PyMem_Free(actions);
    self->sup_capacity = 2 * (n_ops + n) + 16;
    self->heap_capacity = 2 * n + 16;
    self->cut_ops_capacity = 64;
    self->cut_share_capacity = 16;
    self->cut_off_capacity = 17;
    if (!(self->hmax = alloc_array(n, sizeof(i64))) || !(self->supporter = alloc_array(n_ops, sizeof(i64))) ||
        !(self->unsatisfied = alloc_array(n_ops, sizeof(i64))) ||
        !(self->reaching = alloc_array(n, sizeof(i64))) || !(self->cost = alloc_array(n_ops, sizeof(i64))) ||
        !(self->work_cost = alloc_array(n_ops, sizeof(i64))) || !(self->live = alloc_array(n, sizeof(i64))) ||
        !(self->is_start = alloc_array(n, 1)) || !(self->zone = alloc_array(n, 1)) ||
        !(self->dead = alloc_array(n, 1)) || !(self->blocked_mark = alloc_array(n_ops, sizeof(i64))) ||
        !(self->killed_mark = alloc_array(n_ops, sizeof(i64))) ||
        !(self->sup_head = alloc_array(n, sizeof(i64))) || !(self->sup_tail = alloc_array(n, sizeof(i64))) ||
        !(self->sup_next = alloc_array(self->sup_capacity, sizeof(i64))) ||
        !(self->sup_op = alloc_array(self->sup_capacity, sizeof(i64))) ||
        !(self->plateau = alloc_array(n, sizeof(i64))) || !(self->stack = alloc_array(n, sizeof(i64))) ||
        !(self->doomed = alloc_array(n, sizeof(i64))) || !(self->blocked = alloc_array(n_ops, sizeof(i64))) ||
        !(self->cut = alloc_array(n_ops, sizeof(i64))) ||
        !(self->heap = alloc_array(self->heap_capacity, sizeof(Key))) ||
        !(self->cut_ops = alloc_array(self->cut_ops_capacity, sizeof(i64))) ||
        !(self->cut_off = alloc_array(self->cut_off_capacity, sizeof(i64))) ||
        !(self->cut_share = alloc_array(self->cut_share_capacity, sizeof(i64))) ||
        !(self->bits = alloc_array(state_bytes, 1)))
        return -1;
    Py_INCREF(dead_end);
    self->dead_end = dead_end;
    return 0;
}

static inline int
key_less(Key a, Key b)
{
    return a.cost < b.cost || (a.cost == b.cost && a.fact < b.fact);
}

static int
push(LMCut *self, i64 cost, i64 fact)
{
    if (reserve((void **)&self->heap, &self->heap_capacity, self->heap_len + 1, sizeof(Key)) < 0)
        return -1;
    Key *h = self->heap, item = {cost, fact};
    Py_ssize_t i = self->heap_len++;
    while (i > 0) {
        Py_ssize_t parent = (i - 1) >> 1;
        if (!key_less(item, h[parent]))
            break;
        h[i] = h[parent];
        i = parent;
    }
    h[i] = item;
    return 0;
}

static Key
pop(LMCut *self)
{
    Key *h = self->heap, top = h[0], last = h[--self->heap_len];
    Py_ssize_t n = self->heap_len, i = 0;
    while (1) {
        Py_ssize_t child = 2 * i + 1;
        if (child >= n)
            break;
        if (child + 1 < n && key_less(h[child + 1], h[child]))
            child++;
        if (!key_less(h[child], last))
            break;
        h[i] = h[child];
        i = child;
    }
    if (n > 0)
        h[i] = last;
    return top;
}

/* The effects of op, reached at v, where that is cheaper than h_max had them. */
static int
lower_effects(LMCut *self, i64 op, i64 v)
{
    i64 *hmax = self->hmax;
    for (i64 y = self->eff_off[op]; y < self->eff_off[op + 1]; y++) {
        i64 e = self->effs[y];
        if (v < hmax[e]) {
            hmax[e] = v;
            if (push(self, v, e) < 0)
                return -1;
        }
    }
    return 0;
}

/* supports[f].append(op) */
static int
support(LMCut *self, i64 f, i64 op)
{
    if (self->sup_used == self->sup_capacity) {
        Py_ssize_t capacity = self->sup_capacity;       /* both arrays grow to the same size */
        if (reserve((void **)&self->sup_next, &capacity, self->sup_used + 1, sizeof(i64)) < 0)
            return -1;
        capacity = self->sup_capacity;
        if (reserve((void **)&self->sup_op, &capacity, self->sup_used + 1, sizeof(i64)) < 0)
            return -1;
        self->sup_capacity = capacity;
    }
    i64 node = self->sup_used++;
    self->sup_op[node] = op;
    self->sup_next[node] = -1;
    if (self->sup_head[f] < 0)
        self->sup_head[f] = node;
    else
        self->sup_next[self->sup_tail[f]] = node;
    self->sup_tail[f] = node;
    return 0;
}

/* lmcut.py's dearest_goal */
static i64
dearest_goal(LMCut *self)
{
    const i64 *hmax = self->hmax, *cost = self->cost, *supporter = self->supporter;
    i64 top = -1, best = -1, fewest = INFINITE_COST;
    for (Py_ssize_t i = 0; i < self->n_goals; i++)
        if (hmax[self->goal[i]] > top)
            top = hmax[self->goal[i]];
    for (Py_ssize_t i = 0; i < self->n_goals; i++) {
        i64 g = self->goal[i];
        if (hmax[g] != top)
            continue;
        i64 k = 0;
        for (i64 x = self->ach_off[g]; x < self->ach_off[g + 1]; x++) {
            i64 op = self->achs[x];
            if (!cost[op] && supporter[op] >= 0)
                k++;
        }
        if (k <= fewest) {
            best = g;
            fewest = k;
        }
    }
    return best;
}

static int
no_free_achiever(LMCut *self, i64 q)
{
    for (i64 x = self->ach_off[q]; x < self->ach_off[q + 1]; x++)
        if (!self->cost[self->achs[x]])
            return 0;
    return 1;
}

/* A fact has lost its last live achiever: it dies unless it holds in the state. */
#define LOSE(e)                                                                   \
    do {                                                                          \
        i64 e_ = (e);                                                             \
        if (!--live[e_] && !dead[e_] && !self->is_start[e_]) {                    \
            dead[e_] = 1;                                                         \
            self->doomed[n_doomed++] = e_;                                        \
        }                                                                         \
    } while (0)

/* The first h_max exploration from the state in self->bits under self->cost: h_max of every
 * fact, every reached operator's supporter (the precondition that settled last), how many
 * reached operators add each fact. With `to_goal`, it stops once the goal fact is settled
 * (all h_max needs). 0, or -2 on an error. */
static int
hmax_exploration(LMCut *self, int to_goal)
{
    const Py_ssize_t n = self->n, n_ops = self->n_ops;
    i64 *hmax = self->hmax, *supporter = self->supporter, *unsatisfied = self->unsatisfied;
    i64 *reaching = self->reaching, *cost = self->cost;
    for (Py_ssize_t f = 0; f < n; f++) {
        hmax[f] = INFINITE_COST;
        reaching[f] = 0;
        self->sup_head[f] = -1;
    }
    memset(self->is_start, 0, (size_t)n);
    for (Py_ssize_t op = 0; op < n_ops; op++)
        supporter[op] = -1;
    memcpy(unsatisfied, self->counts, (size_t)n_ops * sizeof(i64));
    self->sup_used = 0;
    self->heap_len = 0;
    for (Py_ssize_t i = 0; i < self->state_bytes; i++) {
        unsigned b = self->bits[i];
        for (int j = 0; b; j++, b >>= 1)
            if (b & 1) {
                i64 f = 8 * (i64)i + j;
                hmax[f] = 0;
                self->is_start[f] = 1;
                if (push(self, 0, f) < 0)
                    return -2;
            }
    }
    hmax[self->true_fact] = 0;
    self->is_start[self->true_fact] = 1;
    if (push(self, 0, self->true_fact) < 0)
        return -2;
    while (self->heap_len) {
        Key key = pop(self);
        i64 f = key.fact, c = key.cost;
        if (hmax[f] < c)
            continue;
        if (to_goal && f == self->goal_fact)
            return 0;
        for (i64 x = self->fops_off[f]; x < self->fops_off[f + 1]; x++) {
            i64 op = self->fops[x];
            if (--unsatisfied[op])
                continue;
            supporter[op] = f;
            if (support(self, f, op) < 0)
                return -2;
            for (i64 y = self->eff_off[op]; y < self->eff_off[op + 1]; y++)
                reaching[self->effs[y]]++;
            if (lower_effects(self, op, c + cost[op]) < 0)
                return -2;
        }
    }
    return 0;
}

/* lmcut.py's cut_costs: LM-cut of the state in self->bits under self->cost (consumed). Returns
 * h, -1 for a dead end, -2 on an error. With `record`, each cut is kept as the parent's. */
static i64
cut_costs(LMCut *self, int record)
{
    const Py_ssize_t n = self->n;
    const i64 goal_fact = self->goal_fact, goal_op = self->goal_op;
    i64 *hmax = self->hmax, *supporter = self->supporter;
    i64 *reaching = self->reaching, *cost = self->cost, *live = self->live;
    char *zone = self->zone, *dead = self->dead;
    if (record)
        self->n_cuts = 0;
    if (hmax_exploration(self, 0) < 0)
        return -2;
    if (hmax[goal_fact] == INFINITE_COST)
        return -1;
    if (self->n_goals) {
        i64 g = dearest_goal(self);
        if (g != supporter[goal_op]) {
            supporter[goal_op] = g;
            if (support(self, g, goal_op) < 0)
                return -2;
        }
    }
    i64 h = 0;
    while (hmax[goal_fact]) {
        /* the goal plateau */
        memset(zone, 0, (size_t)n);
        zone[goal_fact] = 1;
        Py_ssize_t n_plateau = 0, top = 0;
        self->plateau[n_plateau++] = goal_fact;
        self->stack[top++] = goal_fact;
        while (top) {
            i64 p = self->stack[--top];
            for (i64 x = self->ach_off[p]; x < self->ach_off[p + 1]; x++) {
                i64 op = self->achs[x];
                if (cost[op] || supporter[op] < 0)
                    continue;
                i64 s = supporter[op], c = hmax[s];
                for (i64 y = self->pre_off[op]; y < self->pre_off[op + 1]; y++) {
                    i64 q = self->pres[y];
                    if (hmax[q] == c && (zone[q] || no_free_achiever(self, q))) {
                        if (q != s) {
                            supporter[op] = q;
                            if (support(self, q, op) < 0)
                                return -2;
                            s = q;
                        }
                        break;
                    }
                }
                if (!zone[s]) {
                    zone[s] = 1;
                    self->plateau[n_plateau++] = s;
                    self->stack[top++] = s;
                }
            }
        }
        /* the facts cut off from the state, and the cut */
        memcpy(live, reaching, (size_t)n * sizeof(i64));
        memcpy(dead, zone, (size_t)n);
        i64 mark = ++self->mark;
        Py_ssize_t n_blocked = 0, n_doomed = 0;
        for (Py_ssize_t i = 0; i < n_plateau; i++)
            self->doomed[n_doomed++] = self->plateau[i];
        for (Py_ssize_t i = 0; i < n_plateau; i++) {
            i64 p = self->plateau[i];
            for (i64 x = self->ach_off[p]; x < self->ach_off[p + 1]; x++) {
                i64 op = self->achs[x];
                if (supporter[op] < 0 || self->blocked_mark[op] == mark)
                    continue;
                self->blocked_mark[op] = mark;
                self->blocked[n_blocked++] = op;
                for (i64 y = self->eff_off[op]; y < self->eff_off[op + 1]; y++)
                    LOSE(self->effs[y]);
            }
        }
        while (n_doomed) {
            i64 f = self->doomed[--n_doomed];
            for (i64 node = self->sup_head[f]; node >= 0; node = self->sup_next[node]) {
                i64 op = self->sup_op[node];
                if (supporter[op] != f || self->blocked_mark[op] == mark || self->killed_mark[op] == mark)
                    continue;
                self->killed_mark[op] = mark;
                for (i64 y = self->eff_off[op]; y < self->eff_off[op + 1]; y++)
                    LOSE(self->effs[y]);
            }
        }
        Py_ssize_t n_cut = 0;
        i64 least = INFINITE_COST;
        for (Py_ssize_t i = 0; i < n_blocked; i++) {
            i64 op = self->blocked[i];
            if (!dead[supporter[op]]) {
                self->cut[n_cut++] = op;
                if (cost[op] < least)
                    least = cost[op];
            }
        }
        if (!n_cut) {
            PyErr_SetString(PyExc_RuntimeError, "LM-cut found an empty cut");
            return -2;
        }
        h += least;
        if (record) {
            if (reserve((void **)&self->cut_ops, &self->cut_ops_capacity,
                        self->cut_off[self->n_cuts] + n_cut, sizeof(i64)) < 0)
                return -2;
            if (reserve((void **)&self->cut_share, &self->cut_share_capacity, self->n_cuts + 1,
                        sizeof(i64)) < 0 ||
                reserve((void **)&self->cut_off, &self->cut_off_capacity, self->n_cuts + 2, sizeof(i64)) < 0)
                return -2;
            memcpy(self->cut_ops + self->cut_off[self->n_cuts], self->cut, (size_t)n_cut * sizeof(i64));
            self->cut_share[self->n_cuts] = least;
            self->cut_off[self->n_cuts + 1] = self->cut_off[self->n_cuts] + n_cut;
            self->n_cuts++;
        }
        for (Py_ssize_t i = 0; i < n_cut; i++)
            cost[self->cut[i]] -= least;
        /* h_max only falls: propagate from the cut operators' effects */
        self->heap_len = 0;
        for (Py_ssize_t i = 0; i < n_cut; i++) {
            i64 op = self->cut[i];
            if (lower_effects(self, op, hmax[supporter[op]] + cost[op]) < 0)
                return -2;
        }
        int goal_moved = 0;
        while (self->heap_len) {
            Key key = pop(self);
            i64 f = key.fact, c = key.cost;
            if (hmax[f] < c)
                continue;
            for (i64 node = self->sup_head[f]; node >= 0; node = self->sup_next[node]) {
                i64 op = self->sup_op[node];
                if (supporter[op] != f)
                    continue;
                if (op == goal_op) {
                    goal_moved = 1;
                    continue;
                }
                i64 best = f, best_cost = c;
                for (i64 y = self->pre_off[op]; y < self->pre_off[op + 1]; y++) {
                    i64 p = self->pres[y];
                    if (hmax[p] > best_cost || (hmax[p] == best_cost && p > best)) {
                        best = p;
                        best_cost = hmax[p];
                    }
                }
                if (best != f) {
                    supporter[op] = best;
                    if (support(self, best, op) < 0)
                        return -2;
                }
                if (lower_effects(self, op, best_cost + cost[op]) < 0)
                    return -2;
            }
        }
        if (goal_moved) {
            i64 best = dearest_goal(self);
            if (best != supporter[goal_op]) {
                supporter[goal_op] = best;
                if (support(self, best, goal_op) < 0)
                    return -2;
            }
            i64 v = hmax[best] + cost[goal_op];
            if (v < hmax[goal_fact])
                hmax[goal_fact] = v;
        }
    }
    return h;
}

static PyObject *
value(LMCut *self, i64 h, i64 kept)
{
    if (h == -2)
        return NULL;
    if (h == -1)
        return Py_NewRef(self->dead_end);
    return PyLong_FromLongLong(kept + h);
}

static PyObject *
LMCut_evaluate(LMCut *self, PyObject *state)
{
    if (read_bits(state, self->bits, self->state_bytes, self->true_fact) < 0)
        return NULL;
    memcpy(self->cost, self->base_cost, (size_t)self->n_ops * sizeof(i64));
    return value(self, cut_costs(self, 0), 0);
}

/* hmax.py's value: the goal fact's h_max (built from the relaxed task with one operator per
 * conditional effect, as hmax.py's, h_max is that task's). */
static PyObject *
LMCut_hmax(LMCut *self, PyObject *state)
{
    if (read_bits(state, self->bits, self->state_bytes, self->true_fact) < 0)
        return NULL;
    memcpy(self->cost, self->base_cost, (size_t)self->n_ops * sizeof(i64));
    if (hmax_exploration(self, 1) < 0)
        return NULL;
    i64 h = self->hmax[self->goal_fact];
    return h == INFINITE_COST ? Py_NewRef(self->dead_end) : PyLong_FromLongLong(h);
}

/* lmcut.py's evaluate_successor: the parent's cuts that do not hold the applied action are
 * landmarks of the successor, at the same cost shares. */
static PyObject *
LMCut_evaluate_successor(LMCut *self, PyObject *args)
{
    PyObject *parent, *state;
    Py_ssize_t action;
    if (!PyArg_ParseTuple(args, "OnO", &parent, &action, &state))
        return NULL;
    int same = 0;
    if (self->parent != NULL) {
        same = self->parent == parent ? 1 : PyObject_RichCompareBool(self->parent, parent, Py_EQ);
        if (same < 0)
            return NULL;
    }
    if (!same) {
        if (read_bits(parent, self->bits, self->state_bytes, self->true_fact) < 0)
            return NULL;
        memcpy(self->cost, self->base_cost, (size_t)self->n_ops * sizeof(i64));
        Py_CLEAR(self->parent);
        if (cut_costs(self, 1) == -2)
            return NULL;
        Py_INCREF(parent);
        self->parent = parent;
    }
    i64 applied = action >= 0 && action < self->n_actions ? self->op_of_action[action] : -1;
    i64 *cost = self->work_cost, kept = 0;
    memcpy(cost, self->base_cost, (size_t)self->n_ops * sizeof(i64));
    for (Py_ssize_t k = 0; k < self->n_cuts; k++) {
        i64 first = self->cut_off[k], last = self->cut_off[k + 1];
        int holds = 0;
        for (i64 x = first; x < last && !holds; x++)
            holds = self->cut_ops[x] == applied;
        if (holds)
            continue;
        kept += self->cut_share[k];
        for (i64 x = first; x < last; x++)
            cost[self->cut_ops[x]] -= self->cut_share[k];
    }
    if (read_bits(state, self->bits, self->state_bytes, self->true_fact) < 0)
        return NULL;
    memcpy(self->cost, cost, (size_t)self->n_ops * sizeof(i64));
    return value(self, cut_costs(self, 0), kept);
}

static PyMethodDef LMCut_methods[] = {
    {"evaluate", (PyCFunction)LMCut_evaluate, METH_O, "evaluate(state) -> h, or the dead-end value"},
    {"evaluate_successor", (PyCFunction)LMCut_evaluate_successor, METH_VARARGS,
     "evaluate_successor(parent, action_id, state) -> h, reusing the parent's cuts"},
    {"hmax", (PyCFunction)LMCut_hmax, METH_O, "hmax(state) -> h_max, or the dead-end value"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject LMCutType = KERNEL_TYPE(LMCut, "tampcli.search.heuristics._lmcut.LMCut",
    "LM-cut over one task's relaxed operators (see tampcli/search/heuristics/lmcut.py)");

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_lmcut", "LM-cut compiled (see tampcli/search/heuristics/kernel.py).", -1,
    NULL, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC
PyInit__lmcut(void)
{
    return module_with_type(&module, &LMCutType, "LMCut");
}
