/* successors.py's FiledMasks.matching, compiled: which actions apply in a state.
 *
 * Each entry (an action) is filed under one of its positive facts; only the files of facts that
 * hold are walked, in ascending fact order, the entries of a file in the order they were filed,
 * after the entries without positive facts: the Python code's order, so a seeded shuffle of the
 * result is the same (tests/search/test_compiled_successors.py compares the two).
 */
#include "heuristics/_kernel.h"

typedef struct {
    PyObject_HEAD
    Py_ssize_t n_facts, state_bytes, n_entries, n_unkeyed;
    i64 *pos_off, *pos;             /* entry -> its positive facts */
    i64 *neg_off, *negs;            /* entry -> its negative facts */
    i64 *file_off, *files;          /* fact -> the entries filed under it */
    i64 *unkeyed;                   /* the entries without positive facts */
    PyObject *values;               /* entry -> the object matching() hands back (a tuple) */
    unsigned char *keys;            /* the facts with a file, as a bitset */
    unsigned char *bits;
} Filed;

static void
Filed_dealloc(Filed *self)
{
    i64 *arrays[] = {self->pos_off, self->pos, self->neg_off, self->negs, self->file_off, self->files,
                     self->unkeyed};
    for (size_t i = 0; i < sizeof(arrays) / sizeof(arrays[0]); i++)
        PyMem_Free(arrays[i]);
    PyMem_Free(self->keys);
    PyMem_Free(self->bits);
    Py_XDECREF(self->values);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Filed(n_facts, values, pos_off, pos, neg_off, negs, file_off, files, unkeyed): see successors.py's
 * FiledMasks, which builds them. */
static int
Filed_init(Filed *self, PyObject *args, PyObject *kwargs)
{
    PyObject *values, *pos_off, *pos, *neg_off, *negs, *file_off, *files, *unkeyed;
    Py_ssize_t n_facts, n_pos_off, n_pos, n_neg_off, n_negs, n_file_off, n_files;
    if (!PyArg_ParseTuple(args, "nO!OOOOOOO", &n_facts, &PyTuple_Type, &values, &pos_off, &pos, &neg_off, &negs,
                          &file_off, &files, &unkeyed))
        return -1;
    if (self->bits != NULL) {
        PyErr_SetString(PyExc_RuntimeError, "a Filed is built once");
        return -1;
    }
    if (!(self->pos_off = int_array(pos_off, &n_pos_off)) || !(self->pos = int_array(pos, &n_pos)) ||
        !(self->neg_off = int_array(neg_off, &n_neg_off)) || !(self->negs = int_array(negs, &n_negs)) ||
        !(self->file_off = int_array(file_off, &n_file_off)) || !(self->files = int_array(files, &n_files)) ||
        !(self->unkeyed = int_array(unkeyed, &self->n_unkeyed)))
        return -1;
    Py_ssize_t n_entries = PyTuple_GET_SIZE(values);
    if (n_facts < 0) {
        PyErr_SetString(PyExc_ValueError, "n_facts < 0");
        return -1;
    }
    if (check_offsets(self->pos_off, n_pos_off, n_entries, n_pos, "pos_off") < 0 ||
        check_offsets(self->neg_off, n_neg_off, n_entries, n_negs, "neg_off") < 0 ||
        check_offsets(self->file_off, n_file_off, n_facts, n_files, "file_off") < 0 ||
        check_range(self->pos, n_pos, 0, n_facts, "pos") < 0 || check_range(self->negs, n_negs, 0, n_facts, "negs") < 0 ||
        check_range(self->files, n_files, 0, n_entries, "files") < 0 ||
        check_range(self->unkeyed, self->n_unkeyed, 0, n_entries, "unkeyed") < 0)
        return -1;
    self->n_facts = n_facts;
    self->n_entries = n_entries;
    self->state_bytes = (n_facts + 7) / 8;
    if (!(self->keys = alloc_array(self->state_bytes, 1)))
        return -1;
    for (Py_ssize_t f = 0; f < n_facts; f++)
        if (self->file_off[f] < self->file_off[f + 1])
            self->keys[f >> 3] |= (unsigned char)(1u << (f & 7));
    Py_INCREF(values);
    self->values = values;
    /* last: a Filed tells a built object from one made with __new__ by its bits buffer */
    return (self->bits = alloc_array(self->state_bytes, 1)) ? 0 : -1;
}

#define HOLDS(bits, f) ((bits)[(f) >> 3] >> ((f) & 7) & 1)

/* Entry e's positive facts all hold in bits and none of its negative ones. */
static inline int
matches(const Filed *self, i64 e)
{
    const unsigned char *bits = self->bits;
    for (i64 k = self->pos_off[e]; k < self->pos_off[e + 1]; k++)
        if (!HOLDS(bits, self->pos[k]))
            return 0;
    for (i64 k = self->neg_off[e]; k < self->neg_off[e + 1]; k++)
        if (HOLDS(bits, self->negs[k]))
            return 0;
    return 1;
}

static inline int
append_value(const Filed *self, PyObject *out, i64 e)
{
    return PyList_Append(out, PyTuple_GET_ITEM(self->values, e));
}

static PyObject *
Filed_matching(Filed *self, PyObject *state)
{
    if (read_bits(state, self->bits, self->state_bytes, self->n_facts) < 0)
        return NULL;
    PyObject *out = PyList_New(0);
    if (out == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < self->n_unkeyed; i++)
        if (matches(self, self->unkeyed[i]) && append_value(self, out, self->unkeyed[i]) < 0)
            goto fail;
    for (Py_ssize_t byte = 0; byte < self->state_bytes; byte++) {
        unsigned int holding = self->bits[byte] & self->keys[byte];
        while (holding) {
            i64 f = 8 * byte + __builtin_ctz(holding);
            holding &= holding - 1;
            for (i64 k = self->file_off[f]; k < self->file_off[f + 1]; k++)
                if (matches(self, self->files[k]) && append_value(self, out, self->files[k]) < 0)
                    goto fail;
        }
    }
    return out;
fail:
    Py_DECREF(out);
    return NULL;
}

static PyMethodDef Filed_methods[] = {
    {"matching", (PyCFunction)Filed_matching, METH_O,
     "matching(state) -> the values of the entries whose conditions hold, in the Python code's order"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject FiledType = KERNEL_TYPE(Filed, "tampcli.search._filed.Filed",
    "entries filed under a positive fact, matched against states");

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_filed", "The compiled applicability test (see tampcli/search/successors.py).", -1, NULL,
};

PyMODINIT_FUNC
PyInit__filed(void)
{
    return module_with_type(&module, &FiledType, "Filed");
}
