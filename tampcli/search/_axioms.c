/* The axiom closure of successors.py (AxiomEvaluator.close), compiled.
 *
 * The derived facts of a state: the derived bits cleared, then each layer's least fixpoint over the
 * layers below, by counters. Per layer, every distinct positive body fact of its axioms has a local
 * id and the list of the layer's axioms whose body names it; a fact that holds (or is derived
 * within the layer) counts those axioms down once, and an axiom whose count reaches 0 fires when
 * none of its negative body facts holds (stratification puts those in lower layers, so they are
 * settled). The result is a set, so the order of the work does not matter: Task.close is the
 * reference, and tests/search/test_compiled_axioms.py compares the two on random states.
 *
 * Nothing is allocated per closure but the int handed back.
 */
#include "heuristics/_kernel.h"

typedef struct {
    PyObject_HEAD
    Py_ssize_t n_facts, state_bytes, n_layers, n_axioms, n_local;
    unsigned char *basic;           /* the mask of the facts that are not derived, byte by byte */
    i64 *layer_off;                 /* layer -> its axioms [layer_off[l], layer_off[l + 1]) */
    i64 *head, *head_local;         /* axiom -> its head, and the head's local id in its layer or -1 */
    i64 *count;                     /* axiom -> its number of distinct positive body facts */
    i64 *neg_off, *negs;            /* axiom -> its negative body facts */
    i64 *local_off;                 /* layer -> its local facts [local_off[l], local_off[l + 1]) */
    i64 *local_fact;                /* local id -> fact */
    i64 *occ_off, *occ;             /* local id -> the axioms of its layer whose body names it */
    i64 *remaining, *stack;         /* per closure: counts left per axiom; local ids to count down */
    unsigned char *bits;
} AxiomClosure;

static void
AxiomClosure_dealloc(AxiomClosure *self)
{
    i64 *arrays[] = {
        self->layer_off, self->head, self->head_local, self->count, self->neg_off, self->negs,
        self->local_off, self->local_fact, self->occ_off, self->occ, self->remaining, self->stack,
    };
    for (size_t i = 0; i < sizeof(arrays) / sizeof(arrays[0]); i++)
        PyMem_Free(arrays[i]);
    PyMem_Free(self->basic);
    PyMem_Free(self->bits);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* AxiomClosure(n_facts, derived, layer_off, head, head_local, count, neg_off, negs, local_off,
 *              local_fact, occ_off, occ): see successors.py's compiled_closure, which builds them. */
static int
AxiomClosure_init(AxiomClosure *self, PyObject *args, PyObject *kwargs)
{
    PyObject *derived, *layer_off, *head, *head_local, *count, *neg_off, *negs, *local_off, *local_fact;
    PyObject *occ_off, *occ;
    Py_ssize_t n_facts, n_derived, n_layer_off, n_axioms, n_head_local, n_count, n_neg_off, n_negs;
    Py_ssize_t n_local_off, n_local, n_occ_off, n_occ;
    if (!PyArg_ParseTuple(args, "nOOOOOOOOOOO", &n_facts, &derived, &layer_off, &head, &head_local, &count,
                          &neg_off, &negs, &local_off, &local_fact, &occ_off, &occ))
        return -1;
    if (self->bits != NULL) {
        PyErr_SetString(PyExc_RuntimeError, "an AxiomClosure is built once");
        return -1;
    }
    i64 *derived_facts = int_array(derived, &n_derived);
    if (derived_facts == NULL)
        return -1;
    int failed =
        !(self->layer_off = int_array(layer_off, &n_layer_off)) || !(self->head = int_array(head, &n_axioms)) ||
        !(self->head_local = int_array(head_local, &n_head_local)) || !(self->count = int_array(count, &n_count)) ||
        !(self->neg_off = int_array(neg_off, &n_neg_off)) || !(self->negs = int_array(negs, &n_negs)) ||
        !(self->local_off = int_array(local_off, &n_local_off)) ||
        !(self->local_fact = int_array(local_fact, &n_local)) || !(self->occ_off = int_array(occ_off, &n_occ_off)) ||
        !(self->occ = int_array(occ, &n_occ));
    Py_ssize_t n_layers = n_layer_off - 1;
    if (!failed && (n_facts < 0 || n_layers < 0 || n_head_local != n_axioms || n_count != n_axioms)) {
        PyErr_SetString(PyExc_ValueError, "n_facts < 0, no layer offsets, or not one head_local and count per axiom");
        failed = 1;
    }
    failed = failed ||
        check_offsets(self->layer_off, n_layer_off, n_layers, n_axioms, "layer_off") < 0 ||
        check_offsets(self->neg_off, n_neg_off, n_axioms, n_negs, "neg_off") < 0 ||
        check_offsets(self->local_off, n_local_off, n_layers, n_local, "local_off") < 0 ||
        check_offsets(self->occ_off, n_occ_off, n_local, n_occ, "occ_off") < 0 ||
        check_range(derived_facts, n_derived, 0, n_facts, "derived") < 0 ||
        check_range(self->head, n_axioms, 0, n_facts, "head") < 0 ||
        check_range(self->head_local, n_axioms, -1, n_local, "head_local") < 0 ||
        check_range(self->count, n_axioms, 0, n_local + 1, "count") < 0 ||
        check_range(self->negs, n_negs, 0, n_facts, "negs") < 0 ||
        check_range(self->local_fact, n_local, 0, n_facts, "local_fact") < 0 ||
        check_range(self->occ, n_occ, 0, n_axioms, "occ") < 0;
    if (!failed) {
        self->n_facts = n_facts;
        self->n_layers = n_layers;
        self->n_axioms = n_axioms;
        self->n_local = n_local;
        self->state_bytes = (n_facts + 7) / 8;
        failed = !(self->remaining = alloc_array(n_axioms, sizeof(i64))) ||
                 !(self->stack = alloc_array(n_local, sizeof(i64))) ||
                 !(self->basic = alloc_array(self->state_bytes, 1));
    }
    if (!failed) {
        memset(self->basic, 0xff, (size_t)self->state_bytes);
        for (Py_ssize_t i = 0; i < n_derived; i++)
            self->basic[derived_facts[i] >> 3] &= (unsigned char)~(1u << (derived_facts[i] & 7));
        /* last: a closure tells a built object from one made with __new__ by its bits buffer */
        failed = !(self->bits = alloc_array(self->state_bytes, 1));
    }
    PyMem_Free(derived_facts);
    return failed ? -1 : 0;
}

#define HOLDS(bits, f) ((bits)[(f) >> 3] >> ((f) & 7) & 1)

/* Fires axiom j if no negative body fact holds and its head does not yet; pushes the head's local id. */
static inline void
fire(AxiomClosure *self, i64 j, Py_ssize_t *top)
{
    unsigned char *bits = self->bits;
    i64 h = self->head[j];
    if (HOLDS(bits, h))
        return;
    for (i64 k = self->neg_off[j]; k < self->neg_off[j + 1]; k++)
        if (HOLDS(bits, self->negs[k]))
            return;
    bits[h >> 3] |= (unsigned char)(1u << (h & 7));
    if (self->head_local[j] >= 0)
        self->stack[(*top)++] = self->head_local[j];
}

static PyObject *
AxiomClosure_close(AxiomClosure *self, PyObject *state)
{
    unsigned char *bits = self->bits;
    if (read_bits(state, bits, self->state_bytes, self->n_facts) < 0)
        return NULL;
    for (Py_ssize_t i = 0; i < self->state_bytes; i++)
        bits[i] &= self->basic[i];
    i64 *remaining = self->remaining, *stack = self->stack;
    for (Py_ssize_t l = 0; l < self->n_layers; l++) {
        i64 first = self->layer_off[l], last = self->layer_off[l + 1];
        Py_ssize_t top = 0;
        /* each local fact is pushed once: when it holds before the layer starts, or when an axiom
         * derives it (which only happens while it does not hold) */
        for (i64 k = self->local_off[l]; k < self->local_off[l + 1]; k++)
            if (HOLDS(bits, self->local_fact[k]))
                stack[top++] = k;
        for (i64 j = first; j < last; j++) {
            remaining[j] = self->count[j];
            if (!remaining[j])
                fire(self, j, &top);
        }
        while (top) {
            i64 k = stack[--top];
            for (i64 o = self->occ_off[k]; o < self->occ_off[k + 1]; o++) {
                i64 j = self->occ[o];
                if (!--remaining[j])
                    fire(self, j, &top);
            }
        }
    }
    return _PyLong_FromByteArray(bits, (size_t)self->state_bytes, 1, 0);
}

static PyMethodDef AxiomClosure_methods[] = {
    {"close", (PyCFunction)AxiomClosure_close, METH_O,
     "close(state) -> the state with its derived facts recomputed"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject AxiomClosureType = KERNEL_TYPE(AxiomClosure, "tampcli.search._axioms.AxiomClosure",
    "the derived facts of states of one task, layer by layer");

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_axioms", "The compiled axiom closure (see tampcli/search/successors.py).", -1, NULL,
};

PyMODINIT_FUNC
PyInit__axioms(void)
{
    return module_with_type(&module, &AxiomClosureType, "AxiomClosure");
}
