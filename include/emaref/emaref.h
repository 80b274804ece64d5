/* emaref.h - the public interface of libemaref, in one include.
 *
 *   #include <emaref.h>
 *   cc prog.c $(pkg-config --cflags --libs emaref)
 *   g++ prog.cpp $(pkg-config --cflags --libs emaref)
 *
 * links against the shared library (libemaref.so, with its soname); add
 * --static to pkg-config to link libemaref.a.  From other languages, load
 * libemaref.so from `pkg-config --variable=libdir emaref` (Python's
 * ctypes: tests/install/prog.py).  The library is the reference model of
 * the EMA ball screw with a nut spall (MODEL_SPEC.md), its integrators and
 * the validation tools a C or C++ user needs:
 *   ema_error.h    the error record (every call returns 0 or a negative
 *                  ema_status, with a message in ema_error_message())
 *   ema_params.h   parameters, derived quantities, configuration files
 *   ema_system.h   the system interface a model hands to an integrator
 *   ema_model.h    the double-precision model as such a system
 *   ema_ode.h      the stepper type object and the driver
 *   ema_rk45.h     Dormand-Prince 5(4);  ema_radau5.h  Radau IIA (5);
 *   ema_dop853.h   Dormand-Prince 8(5,3)
 *   ema_mp_system.h, ema_mp_ode.h, ema_mp_model.h, ema_mp_gbs.h  the MPFR
 *                  system and stepper interfaces, the MPFR model and its
 *                  extrapolation integrator
 *   ema_run.h      one simulation case end to end
 *   ema_case_results.h, ema_results.h  FFT harmonics and RMS of a case;
 *                  run.json, samples.csv
 *   ema_spec.h     spectra, peaks, FC, envelope, wavelet denoising
 *   ema_harm.h     exact steady-state harmonics
 *   ema_record.h   measured records (CSV)
 *   ema_compare.h  another implementation's results against a reference
 *   ema_export.h   EMAREF_API, the export macro
 * These and only these headers are installed (every .h of
 * include/emaref/); each wraps its declarations in extern "C".  The
 * shared library exports exactly the functions and objects these headers
 * declare with EMAREF_API, listed in include/emaref/API.txt (the library
 * is built with -fvisibility=hidden; make installcheck compares the list
 * with nm -D).  The report, verification, sweep, uncertainty-study, plot
 * and document writers are the program's, not the library's interface.
 * The library links no MPI: sweep and uq distribute their points through
 * an engine that the program fills with MPI.
 */
#ifndef EMAREF_H
#define EMAREF_H

#include "ema_export.h"
#include "ema_error.h"
#include "ema_params.h"
#include "ema_system.h"
#include "ema_model.h"
#include "ema_ode.h"
#include "ema_rk45.h"
#include "ema_radau5.h"
#include "ema_dop853.h"
#include "ema_mp_system.h"
#include "ema_mp_ode.h"
#include "ema_mp_model.h"
#include "ema_mp_gbs.h"
#include "ema_run.h"
#include "ema_case_results.h"
#include "ema_results.h"
#include "ema_spec.h"
#include "ema_harm.h"
#include "ema_record.h"
#include "ema_compare.h"

#define EMAREF_VERSION "0.2.0"

#endif
