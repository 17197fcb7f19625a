/* What the compiled heuristics (_exploration.c, _lmcut.c) and the compiled successor code
 * (../_axioms.c, ../_filed.c) share: arrays from Python sequences, growing arrays, checking
 * offset tables, reading a state. */
#ifndef TAMP_KERNEL_H
#define TAMP_KERNEL_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <stdint.h>
#include <string.h>

typedef int64_t i64;
#define INFINITE_COST ((i64)1 << 60)      /* relaxed.py's INFINITY */

static void *
alloc_array(Py_ssize_t n, size_t item)
{
    void *p = PyMem_Calloc(n > 0 ? (size_t)n : 1, item);
    if (p == NULL)
        PyErr_NoMemory();
    return p;
}

/* A sequence of ints as a fresh array; its length in *n. */
static i64 *
int_array(PyObject *seq, Py_ssize_t *n)
{
    PyObject *fast = PySequence_Fast(seq, "expected a sequence of ints");
    if (fast == NULL)
        return NULL;
    Py_ssize_t len = PySequence_Fast_GET_SIZE(fast);
    i64 *out = alloc_array(len, sizeof(i64));
    if (out == NULL) {
        Py_DECREF(fast);
        return NULL;
    }
    PyObject **items = PySequence_Fast_ITEMS(fast);
    for (Py_ssize_t i = 0; i < len; i++) {
        long long v = PyLong_AsLongLong(items[i]);
        if (v == -1 && PyErr_Occurred()) {
            PyMem_Free(out);
            Py_DECREF(fast);
            return NULL;
        }
        out[i] = v;
    }
    Py_DECREF(fast);
    if (n != NULL)
        *n = len;
    return out;
}

/* Room for n items in *array (of *capacity items of `item` bytes), growing it by doubling. */
static int
reserve(void **array, Py_ssize_t *capacity, Py_ssize_t n, size_t item)
{
    if (n <= *capacity)
        return 0;
    Py_ssize_t grown_capacity = 2 * n;
    void *grown = PyMem_Realloc(*array, (size_t)grown_capacity * item);
    if (grown == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    *array = grown;
    *capacity = grown_capacity;
    return 0;
}

/* Reads a state (a non-negative int: the relaxed state's bits, each below n_facts) into
 * bits[0..n_bytes). A bit at n_facts or above would index past the arrays: refused; so is an object
 * whose init never ran (no bits buffer). */
static int
read_bits(PyObject *state, unsigned char *bits, Py_ssize_t n_bytes, Py_ssize_t n_facts)
{
    if (bits == NULL) {                 /* made with __new__ but never given its tables: every method reads first */
        PyErr_SetString(PyExc_RuntimeError, "built without its tables (call the type, not __new__)");
        return -1;
    }
    if (!PyLong_Check(state)) {
        PyErr_SetString(PyExc_TypeError, "a state is an int");
        return -1;
    }
    memset(bits, 0, (size_t)n_bytes);
    size_t n_bits = _PyLong_NumBits(state);
    if (n_bits == (size_t)-1 && PyErr_Occurred())
        return -1;
    if (n_bits > (size_t)n_facts || n_bits > 8 * (size_t)n_bytes) {
        PyErr_SetString(PyExc_ValueError, "the state has facts beyond the task's");
        return -1;
    }
#if PY_VERSION_HEX >= 0x030D0000
    if (PyLong_AsNativeBytes(state, bits, n_bytes,
                             Py_ASNATIVEBYTES_LITTLE_ENDIAN | Py_ASNATIVEBYTES_UNSIGNED_BUFFER) < 0)
        return -1;
#else
    if (_PyLong_AsByteArray((PyLongObject *)state, bits, (size_t)n_bytes, 1, 0) < 0)
        return -1;
#endif
    return 0;
}

/* `value` appended to the list `out` as a Python int; -1 on an error. */
static inline int
append_int(PyObject *out, i64 value)
{
    PyObject *v = PyLong_FromLongLong(value);
    if (v == NULL)
        return -1;
    int failed = PyList_Append(out, v);
    Py_DECREF(v);
    return failed;
}

/* Offsets of n_items lists into n_entries entries: starting at 0, never falling, ending at n_entries. */
static inline int
check_offsets(const i64 *off, Py_ssize_t n_off, Py_ssize_t n_items, Py_ssize_t n_entries, const char *name)
{
    int ok = n_off == n_items + 1 && off[0] == 0 && off[n_items] == n_entries;
    for (Py_ssize_t i = 0; ok && i < n_items; i++)
        ok = off[i] <= off[i + 1];
    if (!ok)
        PyErr_Format(PyExc_ValueError, "%s: offsets that do not fit their entries", name);
    return ok ? 0 : -1;
}

/* Every entry in [low, limit). */
static inline int
check_range(const i64 *v, Py_ssize_t n, i64 low, i64 limit, const char *name)
{
    for (Py_ssize_t i = 0; i < n; i++)
        if (v[i] < low || v[i] >= limit) {
            PyErr_Format(PyExc_ValueError, "%s: entry %lld out of range", name, (long long)v[i]);
            return -1;
        }
    return 0;
}

/* The type of a kernel object NAME (a struct NAME with NAME_init, NAME_dealloc and NAME_methods):
   every extension's one type has these slots and no others. */
#define KERNEL_TYPE(NAME, QUALIFIED_NAME, DOC) {            \
    PyVarObject_HEAD_INIT(NULL, 0)                          \
    .tp_name = QUALIFIED_NAME,                              \
    .tp_basicsize = sizeof(NAME),                           \
    .tp_dealloc = (destructor)NAME##_dealloc,               \
    .tp_flags = Py_TPFLAGS_DEFAULT,                         \
    .tp_doc = DOC,                                          \
    .tp_methods = NAME##_methods,                           \
    .tp_init = (initproc)NAME##_init,                       \
    .tp_new = PyType_GenericNew,                            \
}

/* The module of one type: what each extension's PyInit_ returns. */
static PyObject *
module_with_type(PyModuleDef *def, PyTypeObject *type, const char *name)
{
    if (PyType_Ready(type) < 0)
        return NULL;
    PyObject *m = PyModule_Create(def);
    if (m == NULL)
        return NULL;
    Py_INCREF(type);
    if (PyModule_AddObject(m, name, (PyObject *)type) < 0) {
        Py_DECREF(type);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}

#endif
