/* prog.c - a C user's first program against the installed libemaref:
 * the paper case's parameters, one short simulation, the error record.
 * Built by tests/install/check.sh with exactly the line in emaref.h. */
#include <emaref.h>

#include <stdio.h>

int main(void)
{
	ema_params p;
	ema_derived d;
	ema_case c;
	ema_case_opts o = { .t_end = 0.01, .keep_samples = 1 };

	ema_params_default(&p);
	if (ema_params_derive(&p, &d)) {
		fprintf(stderr, "derive: %s\n", ema_error_message());
		return 1;
	}
	int rc = ema_case_run(&p, &o, &c);
	if (rc) {
		fprintf(stderr, "run: %s\n", c.message);
		ema_case_free(&c);
		return 1;
	}
	/* read back by check.sh against `emaref params --json` */
	printf("version %s\nf_b %.17g\nk_n %.17g\nsamples %zu\nsteps %lu\n",
	       EMAREF_VERSION, d.f_b, d.k_n, c.ns, c.st.steps);
	ema_case_free(&c);
	/* a bad value is an error with a message, not a crash */
	if (ema_params_set(&p, "geometry.ball_diameter=-1", "prog") !=
	    EMA_ECONFIG || !*ema_error_message())
		return 1;
	return 0;
}
