#!/usr/bin/env python3
"""prog.py - a Python ctypes user of the installed libemaref.

tests/install/api.sh runs it as  python3 prog.py LIBDIR/SONAME  with LIBDIR from
`pkg-config --variable=libdir emaref`.  It holds only pointers (the
parameter set from ema_params_new, the model, the harmonics accumulator),
so it needs no struct layout: the paper case's derived quantities through
the model, the exact harmonics of a known signal through a Python
callback, and the error record.  Prints "f_b V", "k_n V", "harm ok".
"""
import ctypes as C
import math
import sys

lib = C.CDLL(sys.argv[1])
P = C.c_void_p
fn = {
    'ema_params_new': (P, []),
    'ema_params_free': (None, [P]),
    'ema_params_set': (C.c_int, [P, C.c_char_p, C.c_char_p]),
    'ema_model_create': (C.c_int, [C.POINTER(P), P]),
    'ema_model_derived': (P, [P]),
    'ema_model_free': (None, [P]),
    'ema_derived_count': (C.c_size_t, []),
    'ema_derived_key': (C.c_char_p, [C.c_size_t]),
    'ema_derived_value': (C.c_double, [P, C.c_size_t]),
    'ema_error_message': (C.c_char_p, []),
    'ema_strerror': (C.c_char_p, [C.c_int]),
    'ema_harm_alloc': (C.c_int, [C.POINTER(P), C.c_size_t, C.c_int, C.c_double,
                                 C.c_double, C.c_int, C.c_int]),
    'ema_harm_add': (C.c_int, [P, C.c_double, C.c_double, P, P]),
    'ema_harm_check': (C.c_int, [P]),
    'ema_harm_amplitude': (C.c_int, [P, C.c_size_t, C.c_int, C.POINTER(C.c_double),
                                     C.POINTER(C.c_double)]),
    'ema_harm_free': (None, [P]),
}
for name, (res, args) in fn.items():
    f = getattr(lib, name)
    f.restype, f.argtypes = res, args


def fail(msg):
    sys.exit('prog.py: ' + msg)


p = lib.ema_params_new()
if not p:
    fail('ema_params_new: ' + lib.ema_error_message().decode())
m = P()
if lib.ema_model_create(C.byref(m), p):
    fail('ema_model_create: ' + lib.ema_error_message().decode())
d = lib.ema_model_derived(m)
derived = {lib.ema_derived_key(i).decode(): lib.ema_derived_value(d, i)
           for i in range(lib.ema_derived_count())}
for k in ('f_b', 'k_n'):
    print(k, repr(derived[k]))
lib.ema_model_free(m)

# the exact harmonics of x(t) = 0.5 + 2 cos(2 pi f t + 0.3) + 0.25 cos(6 pi f t - 1)
f, K, pieces = derived['f_b'], 2, 400
EVAL = C.CFUNCTYPE(C.c_int, P, C.c_double, C.POINTER(C.c_double))


def signal(ctx, t, out):
    w = 2 * math.pi * f
    out[0] = 0.5 + 2 * math.cos(w * t + 0.3) + 0.25 * math.cos(3 * w * t - 1)
    return 0


cb = EVAL(signal)
h = P()
if lib.ema_harm_alloc(C.byref(h), 1, 3, f, 0.0, K, 0):
    fail('ema_harm_alloc: ' + lib.ema_error_message().decode())
T = K / f
for i in range(pieces):
    if lib.ema_harm_add(h, T * i / pieces, T * (i + 1) / pieces, C.cast(cb, P), None):
        fail('ema_harm_add: ' + lib.ema_error_message().decode())
if lib.ema_harm_check(h):
    fail('ema_harm_check: ' + lib.ema_error_message().decode())
for k, want, phase in ((0, 0.5, None), (1, 2.0, 0.3), (2, 0.0, None), (3, 0.25, -1.0)):
    a, ph = C.c_double(), C.c_double()
    lib.ema_harm_amplitude(h, 0, k, C.byref(a), C.byref(ph))
    if abs(a.value - want) > 1e-12 or (phase is not None and abs(ph.value - phase) > 1e-12):
        fail('harmonic %d: %.17g (phase %.17g), want %.17g' % (k, a.value, ph.value, want))
lib.ema_harm_free(h)
print('harm ok')

# a bad value: EMA_ECONFIG, with a message naming the key
rc = lib.ema_params_set(p, b'geometry.ball_diameter=-1', b'prog.py')
msg = lib.ema_error_message().decode()
if rc != -1 or 'ball_diameter' not in msg or lib.ema_strerror(rc) is None:
    fail('a negative ball diameter gave %d (%s)' % (rc, msg))
lib.ema_params_free(p)
