/* fuzz_simulate.c - libFuzzer harness: generated configuration values
 * through `params` and the start of `simulate` (derivation, model,
 * static equilibrium, a few integrator steps).
 *
 * The issue-15 crashes came through values that each pass their own
 * range check (sample_rate = 2^61, hertz = 1e-300, gravity = 1e308), so
 * this harness does not fuzz text: each 10-byte record of the input sets
 * one key of the parameter table (byte 0: the key, byte 1: how the value
 * is made, bytes 2-9: a double) to a value of the key's kind - the raw
 * double, the default times 2^(signed byte), 10^(signed byte), a number
 * near a bound, or a name of a text key - written with %.17g and applied
 * with ema_params_set() exactly as --set would.  Then ema_params_derive()
 * and, when it succeeds, ema_model_create(), ema_model_initial() and at
 * most FUZZ_STEPS rk45 steps over at most 3 sample intervals, for sets of
 * at most FUZZ_MAX_BALLS loaded balls (the derivation's own bound,
 * EMA_MAX_BALLS = 1e5, is tested by test_run_limits; a 1e5-ball
 * equilibrium takes about 18 s under the sanitizers, near libFuzzer's
 * timeout, measured on tests/fuzz/crashes/simulate/many_balls_slow).
 * Invariants: every failure leaves a message and exit code 1 or 2; a
 * derived set is finite; no sanitizer report, abort or hang.
 * Seeds: tests/fuzz/corpus/simulate (records of the reproducers).
 */
#include "fuzz_common.h"
#include "ema_model.h"
#include "ema_ode.h"
#include "ema_params.h"

#include <float.h>
#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FUZZ_STEPS 200
#define FUZZ_MAX_BALLS 5000
#define REC 10

static void make_value(const ema_params *def, size_t i, const uint8_t *r,
		       char *buf, size_t n)
{
	double x, base = ema_param_value(def, i);
	int8_t e = (int8_t)r[2];

	memcpy(&x, r + 2, sizeof x);
	if (ema_param_kind(i) == EMA_KIND_TEXT) {
		static const char *const names[] = { "none", "spall", "literal", "paper",
			"consistent", "equilibrium", "rest", "rk45", "rk45-fixed",
			"radau5", "mpfr", "fixed", "printed", "auto" };
		snprintf(buf, n, "%s", names[r[2] % (sizeof names / sizeof names[0])]);
		return;
	}
	if (!isfinite(base) || base == 0)
		base = 1;
	switch (r[1] % 6) {
	case 0: snprintf(buf, n, "%.17g", x); break;
	case 1: snprintf(buf, n, "%.17g", ldexp(base, e)); break;
	case 2: snprintf(buf, n, "%.17g", pow(10, e % 120 * 2.6)); break;
	case 3: snprintf(buf, n, "%.17g", base * (1 + (double)e / 64)); break;
	case 4: snprintf(buf, n, "%.17g", -ldexp(fabs(base), e % 32)); break;
	default:
		if (ema_param_get(i)->can_auto && (e & 1))
			snprintf(buf, n, "auto");
		else
			snprintf(buf, n, "%d", (int)e);
	}
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	ema_params p, def;
	ema_derived d;
	ema_model *m = NULL;
	double y[EMA_NSTATE], atol[EMA_NSTATE], scale[EMA_NSTATE];
	int rc;

	ema_params_default(&def);
	p = def;
	for (size_t k = 0; k + REC <= size && k < 16 * REC; k += REC) {
		const uint8_t *r = data + k;
		size_t i = r[0] % ema_param_count();
		const ema_param_desc *desc = ema_param_get(i);
		char val[64], a[160];

		make_value(&def, i, r, val, sizeof val);
		snprintf(a, sizeof a, "%s.%s=%s", desc->section, desc->key, val);
		ema_error_clear();
		rc = ema_params_set(&p, a, "--set");
		if (rc) {
			FUZZ_CHECK_ERROR(rc);
			FUZZ_CHECK(ema_exit_code(rc) == 2);
		}
	}
	ema_error_clear();
	rc = ema_params_derive(&p, &d);
	if (rc) {
		FUZZ_CHECK_ERROR(rc);
		FUZZ_CHECK(ema_exit_code(rc) == 2);
		return 0;
	}
	for (size_t i = 0; i < ema_derived_count(); i++)
		FUZZ_CHECK(isfinite(ema_derived_value(&d, i)));
	if (d.n_loaded > FUZZ_MAX_BALLS)
		return 0;
	ema_error_clear();
	if ((rc = ema_model_create(&m, &p)) || (rc = ema_model_initial(m, y))) {
		FUZZ_CHECK_ERROR(rc);
		ema_model_free(m);
		return 0;
	}
	ema_model_scales(m, scale);
	for (int i = 0; i < EMA_NSTATE; i++)
		atol[i] = p.atol_scale * p.rtol * scale[i];
	{
		const ema_stepper_type *t = ema_stepper_lookup("rk45");
		ema_tol tol = { p.rtol, atol };
		ema_drive_opts o;
		ema_stats st;
		memset(&o, 0, sizeof o);
		o.t0 = 0;
		o.t1 = fmin(p.t_end, 3 / p.sample_rate);
		o.max_steps = FUZZ_STEPS;
		rc = ema_drive(t, ema_model_system(m), &tol, &o, y, &st);
		if (rc)
			FUZZ_CHECK_ERROR(rc);
	}
	ema_model_free(m);
	return 0;
}
