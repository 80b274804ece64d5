/* ema_reference.h - certified extended-precision reference solutions
 * (issue 5): the library module behind `emaref reference`.
 *
 * The MPFR model (reference/ema_mp_model.h) is integrated by an MPFR
 * stepper (solvers/ema_mp_ode.h, by default "mpfr-gbs") twice: the
 * reference run at (bits, rtol) and a check run with both tightened
 * (bits_check, rtol_check).  Every output value is given from the check
 * run with only the digits on which the two runs agree: for a sampled
 * quantity the largest difference over the window fixes the last
 * certified decimal place of every sample of that quantity; for a
 * harmonic amplitude its own relative difference fixes its significant
 * digits (ema_reference_compute).
 *
 * Samples: t = n / f_s in [0, window), every state (co-moving frame of
 * MODEL_SPEC §1) and acceleration, at step end points (the driver stops on
 * every sample time, so no interpolation error enters).
 *
 * Exact harmonics (MODEL_SPEC §10): the Fourier integrals
 *     C_hc = int a_c cos(2 pi h (t - t_a)/T_b) dt,  S_hc = ... sin ...
 * over [t_a, t_a + K T_b] are 48 quadrature components appended to the
 * state (the stepper has no natural quadrature, type->nodes == NULL, so
 * they ride along under the same error control); t_a and t_a + K T_b are
 * stops, T_b = theta/omega_bs in MPFR (the exact period of the chosen
 * parameter set), and P_h = 2 |C + i S| / (K T_b).  With window <=
 * t_settle the run is driven period by period after t_settle, recording
 * each period's harmonics and the state change over it (periodicity).
 *
 * Outputs (ema_reference_write, validation/output/ema_reference_out.c,
 * atomic): DIR/BASE.json (schema "emaref-reference/1", README.md) and,
 * when the window is not empty, DIR/BASE-samples.csv.
 *
 * Ownership: ema_reference_compute fills an ema_reference whose MPFR
 * arrays ema_reference_free releases (a zeroed record is accepted).
 */
#ifndef EMA_REFERENCE_H
#define EMA_REFERENCE_H

#include <stddef.h>
#include <mpfr.h>

#include "ema_mp_model.h"
#include "ema_mp_ode.h"
#include "ema_params.h"

#define EMA_REF_NQ 24		/* 16 states + 8 accelerations per sample */
#define EMA_REF_NH 3		/* harmonics 1..3 */
#define EMA_REF_SCHEMA "emaref-reference/1"

/* What to compute. */
typedef struct ema_ref_spec {
	double window;		/* samples in [0, window) (0: none) */
	int periods;		/* K >= 1: harmonics over [t_settle, + K T_b]; 0 none */
	double t_settle;
	enum ema_mp_paramset set;
	long bits, bits_check;	/* working precisions */
	double rtol, rtol_check;
	int check;		/* 0: one run, no certification */
	const ema_mp_stepper_type *type;	/* NULL: "mpfr-gbs" */
} ema_ref_spec;

/* One run's results, all at the run's precision. */
typedef struct ema_ref_run {
	mpfr_prec_t prec;
	double rtol;
	size_t ns, cap;
	mpfr_ptr samp;		/* ns x EMA_REF_NQ */
	mpfr_ptr P;		/* EMA_MP_NDOF x EMA_REF_NH amplitudes */
	mpfr_ptr Pk;		/* per period: nper x NDOF x NH (split runs) */
	double *dstate;		/* per period: max scaled state change */
	int nper;		/* periods recorded in Pk, dstate (0: not split) */
	ema_stats st;
	double wall, res_force, res_torque;
	int newton;
} ema_ref_run;

/* Both runs and their certification. */
typedef struct ema_reference {
	ema_ref_spec spec;
	ema_ref_run ra, rb;	/* reference and check run */
	const ema_ref_run *best;	/* the check run (the reference run with check = 0) */
	int cap;		/* decimal digits the reference precision holds */
	double err[EMA_REF_NQ];		/* max |difference| over the window */
	double smax[EMA_REF_NQ];	/* max |q| over the window */
	int digits[EMA_REF_NQ];		/* certified digits (-1: not certified) */
	double perr[EMA_MP_NDOF * EMA_REF_NH];	/* |difference| of each P_h */
	int hdigits[EMA_MP_NDOF * EMA_REF_NH];	/* its certified digits (-1: none) */
} ema_reference;

/* The name of quantity q (x_s .. theta_m, v_x_s .., a_x_s ..) into buf. */
void ema_reference_quantity(int q, char *buf, size_t n);

/* Run both runs for p, d (the case chosen by p->fault) and certify.
 * Returns 0, EMA_ECONFIG (nothing to compute, bad precision or a check
 * run that does not tighten both), EMA_ETOL (the runs disagree in their
 * sample counts), EMA_ENOMEM, or a run's status. */
int ema_reference_compute(const ema_params *p, const ema_derived *d,
			  const ema_ref_spec *s, ema_reference *r);
void ema_reference_free(ema_reference *r);

/* v with its digits above the decimal place of the error bound e (0: cap
 * digits), at most cap significant digits; "0" when no digit is certified. */
void ema_reference_format(char *buf, size_t n, mpfr_srcptr v, double e, int cap);

/* Write DIR/BASE-samples.csv (when there are samples) and DIR/BASE.json;
 * case_name and command are recorded, t_start (monotonic clock, seconds)
 * is the start of the whole command for wall_time_s.  The JSON path is
 * written to json_path (n bytes).  Returns 0 or the I/O status. */
int ema_reference_write(const ema_reference *r, const ema_params *p,
			const ema_derived *d, const char *out_dir,
			const char *base, const char *case_name,
			const char *command, double t_start, char *json_path,
			size_t n);

/* Monotonic clock in seconds. */
double ema_reference_clock(void);

#endif
