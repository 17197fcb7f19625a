/* Which actions apply in a state, compiled: successors.py's `applicable`, step for step.
 *
 * The Python code files each action under one key fact of its precondition (or among the actions
 * with no positive precondition) and tests only the files of facts that hold; this walks the same
 * files in the same order (the unkeyed actions, then the facts that hold in ascending order, each
 * fact's actions without negative preconditions before those with), so it gives the same list in
 * the same order; the caller sorts it or shuffles it, as before. successors.py builds the files
 * and is the reference (tests/search/test_compiled_successors.py compares them state by state).
 * A state is read into bits once; a precondition is then a few bit tests, not a big-int AND.
 */
#include "../heuristics/_kernel.h"

typedef struct {
    PyObject_HEAD
    Py_ssize_t n_facts, state_bytes, n_unkeyed;
    /* every filed action: its id and the offsets of its facts needed true and needed false */
    i64 *action, *pre_off, *pres, *neg_off, *negs;
    i64 *unkeyed;                 /* entries of the actions with no positive precondition */
    i64 *file_off;                /* fact -> its entries [file_off[f], file_off[f + 1]) */
    unsigned char *bits;
} Applicable;

static void
Applicable_dealloc(Applicable *self)
{
    i64 *arrays[] = {self->action, self->pre_off, self->pres, self->neg_off, self->negs, self->unkeyed,
                     self->file_off};
    for (size_t i = 0; i < sizeof(arrays) / sizeof(arrays[0]); i++)
        PyMem_Free(arrays[i]);
    PyMem_Free(self->bits);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Applicable(n_facts, state_bytes, action, pre_off, pres, neg_off, negs, unkeyed, file_off):
 * see successors.py, which builds the lists. */
static int
Applicable_init(Applicable *self, PyObject *args, PyObject *kwargs)
{
    PyObject *action, *pre_off, *pres, *neg_off, *negs, *unkeyed, *file_off;
    Py_ssize_t n_facts, state_bytes, n_file_off;
    if (!PyArg_ParseTuple(args, "nnOOOOOOO", &n_facts, &state_bytes, &action, &pre_off, &pres, &neg_off,
                          &negs, &unkeyed, &file_off))
        return -1;
    if (self->action != NULL) {
        PyErr_SetString(PyExc_RuntimeError, "an Applicable is built once");
        return -1;
    }
    self->n_facts = n_facts;
    self->state_bytes = state_bytes;
    if (!(self->action = int_array(action, NULL)) || !(self->pre_off = int_array(pre_off, NULL)) ||
        !(self->pres = int_array(pres, NULL)) || !(self->neg_off = int_array(neg_off, NULL)) ||
        !(self->negs = int_array(negs, NULL)) || !(self->unkeyed = int_array(unkeyed, &self->n_unkeyed)) ||
        !(self->file_off = int_array(file_off, &n_file_off)) || !(self->bits = alloc_array(state_bytes, 1)))
        return -1;
    if (n_file_off != n_facts + 1) {
        PyErr_SetString(PyExc_ValueError, "file_off needs one entry more than there are facts");
        return -1;
    }
    return 0;
}

static inline int
holds(const unsigned char *bits, i64 f)
{
    return bits[f >> 3] >> (f & 7) & 1;
}

/* Whether entry e's action applies: its facts needed true hold, and none needed false. */
static inline int
applies(const Applicable *self, i64 e)
{
    const unsigned char *bits = self->bits;
    for (i64 x = self->pre_off[e], end = self->pre_off[e + 1]; x < end; x++)
        if (!holds(bits, self->pres[x]))
            return 0;
    for (i64 x = self->neg_off[e], end = self->neg_off[e + 1]; x < end; x++)
        if (holds(bits, self->negs[x]))
            return 0;
    return 1;
}

static PyObject *
Applicable_call(Applicable *self, PyObject *state)
{
    if (read_bits(state, self->bits, self->state_bytes, self->n_facts) < 0)
        return NULL;
    PyObject *out = PyList_New(0);
    if (out == NULL)
        return NULL;
    for (Py_ssize_t k = 0; k < self->n_unkeyed; k++) {
        i64 e = self->unkeyed[k];
        if (applies(self, e) && append_int(out, self->action[e]) < 0)
            goto error;
    }
    for (Py_ssize_t i = 0; i < self->state_bytes; i++) {
        unsigned b = self->bits[i];
        for (int j = 0; b; j++, b >>= 1) {
            if (!(b & 1))
                continue;
            i64 f = 8 * (i64)i + j;
            for (i64 e = self->file_off[f], end = self->file_off[f + 1]; e < end; e++)
                if (applies(self, e) && append_int(out, self->action[e]) < 0)
                    goto error;
        }
    }
    return out;
error:
    Py_DECREF(out);
    return NULL;
}

static PyMethodDef Applicable_methods[] = {
    {"applicable", (PyCFunction)Applicable_call, METH_O,
     "applicable(state): the ids of the actions that apply, in the order the files are walked"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject ApplicableType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "tampcli.search._successors.Applicable",
    .tp_basicsize = sizeof(Applicable),
    .tp_dealloc = (destructor)Applicable_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "The actions that apply in a state (see tampcli/search/successors.py).",
    .tp_methods = Applicable_methods,
    .tp_init = (initproc)Applicable_init,
    .tp_new = PyType_GenericNew,
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_successors",
    "The compiled applicable-action finder (see tampcli/search/successors.py).", -1, NULL,
};

PyMODINIT_FUNC
PyInit__successors(void)
{
    return module_with_type(&module, &ApplicableType, "Applicable");
}
