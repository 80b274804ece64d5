/* test_uq.c - `emaref uq` and its model layer (validation/uq/):
 *   - the shipped ranges file loads, maps and covers the parameters the
 *     issue names;
 *   - the position pseudo-range spall.position maps [0, 1] onto exactly the
 *     union of a location hypothesis's intervals of s_f (ends, joints,
 *     monotone, round trip, clipped windows), every mapped s_f valid by
 *     ema_params_derive at both ends of theta_pr's range;
 *   - bad ranges files exit 2 with file:line messages (unknown key, low >=
 *     high, a range outside the parameter's allowed range, a non-number, a
 *     section twice, an unknown field, a derived constraint t_f < T_b);
 *   - calibration recovers known assumed parameters (spall angle and nut
 *     conformity) from FC targets the model itself produced there, within
 *     1 %;
 *   - `uq --quick` runs every method and its uq.json has the schema of the
 *     README (every section, the vv20 objects with all their fields; the
 *     scan, the global calibration, the hypotheses and the identities);
 *     every verdict follows the V&V 20 rule (no "consistent" where
 *     2 u_val >= |D|); an FFT-derived datum's S is the FFT value of
 *     `emaref report` within its u_num; the paper-case report's first table
 *     lists the same rows with the same verdicts;
 *   - the verdict rule itself, in its order, and the normality test;
 *   - a nominal point that disagrees with the verification report beyond
 *     the combined u_num fails the study (exit 1); without a verification
 *     report every row's cause says the study's own u_num was used.
 *   - the study's messages, which the library hands to the command line's
 *     callback, reach stderr as before: one "emaref uq: " line per step,
 *     no progress when stderr is not a terminal, nothing with --quiet.
 *   - a killed study resumed by --resume writes the same uq.json.
 */
#include "ema_calib.h"
#include "ema_error.h"
#include "ema_gsa.h"
#include "ema_pos.h"
#include "ema_ranges.h"
#include "ema_scan.h"
#include "ema_test.h"
#include "ema_uq_model.h"
#include "ema_vv20.h"

#include <float.h>
#include <jansson.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void ranges_path(char *buf, size_t n)
{
	snprintf(buf, n, "%s/experimental_data/assumed-ranges.ini", ema_test_src());
}

START_TEST(shipped_ranges)
{
	ema_params p;
	ema_ranges R;
	char path[4096];
	ema_params_default(&p);
	ranges_path(path, sizeof path);
	ck_assert_msg(ema_ranges_load(&R, path, &p) == 0, "%s", ema_error_message());
	const char *want[] = { "geometry.conformity_screw", "geometry.conformity_nut",
			       "material.youngs_modulus", "material.poisson_ratio", "material.ball_density",
			       "stiffness.bearing", "stiffness.coupling", "inertia.motor_inertia",
			       "geometry.return_tube_angle", "spall.impact_time", "spall.position",
			       "spall.depth", "stiffness.damping_ratio", "operation.speed_rpm" };
	for (size_t w = 0; w < sizeof want / sizeof want[0]; w++) {
		size_t i;
		for (i = 0; i < R.n; i++)
			if (!strcmp(R.r[i].key, want[w]))
				break;
		ck_assert_msg(i < R.n, "%s has no range", want[w]);
		ck_assert_msg(strlen(R.r[i].source) > 20, "%s: no source", want[w]);
		const ema_range *r = &R.r[i];
		/* what the paper says, and why the range (issue 22) */
		ck_assert_msg(strlen(r->quote) > 5, "%s: no quote", want[w]);
		ck_assert_msg(strlen(r->reason) > 10, "%s: no reason", want[w]);
		if (!strcmp(r->key, "spall.depth")) {
			/* the range reaches below delta_p, where the depth acts */
			ema_derived d;
			ema_params q = p;
			ck_assert_int_eq(ema_params_derive(&q, &d), 0);
			ck_assert_msg(r->lo < d.delta_p && r->hi > d.delta_p,
				      "spall.depth [%.17g, %.17g] misses delta_p %.17g", r->lo, r->hi,
				      d.delta_p);
		}
		if (!strcmp(r->key, "stiffness.bearing") || !strcmp(r->key, "stiffness.coupling")) {
			/* log-uniform over a decade each side */
			ck_assert_int_eq(r->dist, EMA_DIST_LOGUNIFORM);
			ck_assert(r->lo <= r->nominal / 10 * 1.0001 && r->hi >= r->nominal * 10 * 0.9999);
			ck_assert_abs(ema_range_value(r, 0.5), r->nominal, 1e-9);
		}
		if (!strcmp(r->key, "spall.position")) {
			/* the pseudo-range: no parameter key; the primary set +y, the
			 * base (phi_f = 0, the middle of 5 crossings) at its middle */
			ck_assert_int_eq(r->param, -1);
			ck_assert_int_eq(r->pos_set, EMA_POS_PLUS_Y);
			ck_assert_abs(r->pos_window, 15 * M_PI / 180, 1e-15);
			ck_assert_abs(r->nominal, 0.5, 1e-12);
			/* the local step's room: the middle one of 5 equal windows,
			 * short of its joints (which map to the window before) */
			ck_assert_abs(ema_range_position_room(r, &p), 0.1, 1e-6);
			ck_assert(ema_range_position_room(r, &p) < 0.1);
			ema_range x = *r;
			ema_range_position_select(&x, EMA_POS_MINUS_Y, &p);
			ck_assert_msg(isnan(x.nominal), "the base at +y has a -y unit value %.17g",
				      x.nominal);
			ema_range_position_select(&x, EMA_POS_ANYWHERE, &p);
			ck_assert(x.nominal > 0 && x.nominal < 1);
		}
		ck_assert_msg(strcmp(r->key, "spall.angle") && strcmp(r->key, "spall.crossing"),
			      "%s beside spall.position", r->key);
		if (!strcmp(r->key, "operation.speed_rpm"))
			ck_assert(r->rig_only);
	}
	/* mapping round trip */
	ck_assert_abs(ema_range_unit(&R.r[0], ema_range_value(&R.r[0], 0.3)), 0.3, 1e-12);
}
END_TEST

/* the position sets at theta_pr (and a loaded arc of N_s turns) */
static void check_position(double theta_pr, double N_s, enum ema_pos_set set, size_t want_n,
			   int clipped)
{
	ema_params p;
	char a_set[64];
	ema_params_default(&p);
	snprintf(a_set, sizeof a_set, "geometry.loaded_turns=%.17g", N_s);
	ck_assert_int_eq(ema_params_set(&p, a_set, "test"), 0);
	ck_assert_int_eq(ema_params_set_number(&p, "geometry.return_tube_angle", theta_pr, "test"), 0);
	const double w = 15 * M_PI / 180;
	double a[EMA_POS_MAXINT], b[EMA_POS_MAXINT], lo, hi, L = 0;
	size_t n;
	ck_assert_msg(ema_pos_intervals(&p, set, w, a, b, &n) == 0, "%s", ema_error_message());
	ck_assert_int_eq(ema_spall_arc_range(&p, &lo, &hi), 0);
	ck_assert_msg(n == want_n, "%s at theta_pr %.17g: %zu intervals, want %zu",
		      ema_pos_set_name(set), theta_pr, n, want_n);
	double eps = 64 * DBL_EPSILON * hi;
	for (size_t i = 0; i < n; i++) {
		ck_assert(a[i] < b[i] && a[i] >= lo + eps && b[i] <= hi - eps);
		if (i)
			ck_assert(a[i] > b[i - 1]);
		L += b[i] - a[i];
		if (set == EMA_POS_ANYWHERE)
			continue;
		/* a window: 2w wide unless clipped to the valid arc */
		int clip = a[i] == lo + eps || b[i] == hi - eps;
		if (!clip)
			ck_assert_abs(b[i] - a[i], 2 * w, 1e-12);
	}
	if (set == EMA_POS_ANYWHERE) {
		ck_assert_abs(a[0], lo + eps, 0);
		ck_assert_abs(b[0], hi - eps, 0);
	}
	ck_assert_int_eq(clipped, set != EMA_POS_ANYWHERE && fabs(b[n - 1] - a[n - 1] - 2 * w) > 1e-9);
	/* the ends and the joints */
	double s0, s1, c = 0;
	ck_assert_int_eq(ema_pos_arc(&p, set, w, 0, &s0), 0);
	ck_assert_int_eq(ema_pos_arc(&p, set, w, 1, &s1), 0);
	ck_assert_abs(s0, a[0], 0);
	ck_assert_abs(s1, b[n - 1], 1e-12);
	for (size_t i = 0; i + 1 < n; i++) {
		c += b[i] - a[i];
		double sj, sn;
		ck_assert_int_eq(ema_pos_arc(&p, set, w, c / L, &sj), 0);
		ck_assert_int_eq(ema_pos_arc(&p, set, w, c / L + 1e-9, &sn), 0);
		ck_assert_msg(fabs(sj - b[i]) < 1e-9, "joint %zu: %.17g, want %.17g", i, sj, b[i]);
		ck_assert_msg(sn >= a[i + 1] && sn - a[i + 1] < 1e-7, "after joint %zu: %.17g, want "
			      "%.17g", i, sn, a[i + 1]);
	}
	/* monotone, inside the union, round trip, and valid by derivation */
	double prev = -INFINITY;
	for (int k = 0; k <= 400; k++) {
		double u = k / 400.0, sf;
		ck_assert_int_eq(ema_pos_arc(&p, set, w, u, &sf), 0);
		ck_assert_msg(sf >= prev, "not monotone at u = %.17g", u);
		prev = sf;
		int in = 0;
		for (size_t i = 0; i < n; i++)
			in |= sf >= a[i] && sf <= b[i];
		ck_assert_msg(in, "u = %.17g: s_f %.17g outside the set", u, sf);
		ck_assert_abs(ema_pos_unit(&p, set, w, sf), u, 1e-12);
		ema_params q = p;
		ema_derived d;
		ck_assert_msg(ema_pos_set_unit(&q, set, w, u, "test") == 0, "%s", ema_error_message());
		ck_assert_msg(ema_params_derive(&q, &d) == 0, "u = %.17g, theta_pr %.17g: %s", u,
			      theta_pr, ema_error_message());
		ck_assert_abs(d.s_f, sf, 1e-12);
		if (set == EMA_POS_PLUS_Y)
			ck_assert_msg(fabs(q.phi_f) <= w + 1e-12, "+y: phi_f %.17g", q.phi_f);
		if (set == EMA_POS_MINUS_Y)
			ck_assert_msg(fabs(q.phi_f) >= M_PI - w - 1e-12, "-y: phi_f %.17g", q.phi_f);
	}
	ck_assert(isnan(ema_pos_unit(&p, set, w, a[0] - 1e-6)));
	ck_assert(isnan(ema_pos_unit(&p, set, w, b[n - 1] + 1e-6)));
}

START_TEST(position_mapping)
{
	/* theta_pr at both ends of the shipped range and at the nominal */
	const double th[3] = { 0.7 * M_PI, 0.8 * M_PI, 0.9 * M_PI };
	for (int i = 0; i < 3; i++) {
		check_position(th[i], 4.8, EMA_POS_ANYWHERE, 1, 0);
		check_position(th[i], 4.8, EMA_POS_PLUS_Y, 5, 0);	/* k_f 0..4 */
		check_position(th[i], 4.8, EMA_POS_MINUS_Y, 4, 0);	/* k_f 0..3: pi + 4 turns is off */
	}
	/* 4.42 turns: the last +y window (8.8 pi +- 15 deg) runs past the arc's
	 * end 8.84 pi - Delta_f/2 and is clipped */
	check_position(0.8 * M_PI, 4.42, EMA_POS_PLUS_Y, 5, 1);
	/* a window wider than pi/2 is refused, by name */
	ema_params p;
	double a[EMA_POS_MAXINT], b[EMA_POS_MAXINT];
	size_t n;
	ema_params_default(&p);
	ck_assert_int_eq(ema_pos_intervals(&p, EMA_POS_PLUS_Y, 2, a, b, &n), EMA_ECONFIG);
	ck_assert(strstr(ema_error_message(), "window = 2 rad must lie in (0, pi/2]"));
}
END_TEST

static void expect_bad(const char *body, const char *needle)
{
	char *dir = ema_test_tmpdir(), path[4096], cmd[8192], out[8192];
	snprintf(path, sizeof path, "%s/r.ini", dir);
	FILE *f = fopen(path, "w");
	ck_assert_ptr_nonnull(f);
	fputs(body, f);
	fclose(f);
	snprintf(cmd, sizeof cmd, "%s uq --quiet --ranges %s --out %s/out 2>&1", ema_test_bin(), path, dir);
	int st = ema_test_run(cmd, out, sizeof out);
	ck_assert_msg(st == 2, "exit %d for %s: %s", st, needle, out);
	ck_assert_msg(strstr(out, needle) != NULL, "'%s' not in: %s", needle, out);
	ck_assert_msg(strstr(out, "r.ini:") != NULL, "no file:line in: %s", out);
	ema_test_rmdir(dir);
}

START_TEST(bad_ranges)
{
	expect_bad("[spall.nonsense]\nlow = 1\nhigh = 2\n", "r.ini:1: [spall.nonsense]: not a parameter key");
	expect_bad("[geometry.conformity_screw]\nlow = 0.56\nhigh = 0.52\n", "low = 0.56 must be smaller than high");
	expect_bad("[material.poisson_ratio]\nlow = 0.3\nhigh = 0.7\n", "high 0.7 is not a usable value");
	expect_bad("[spall.angle]\nlow = zero\nhigh = 1\n",
		   "r.ini:2: [spall.angle] low = zero: not a finite decimal number");
	expect_bad("[spall.angle]\nlow = -1\nhigh = 1\n\n[spall.angle]\nlow = 0\nhigh = 1\n",
		   "r.ini:5: [spall.angle]: repeated section (first on line 1)");
	/* issue 21 item 4: the configuration reader's rules, at the key's line */
	expect_bad("[stiffness.bearing]\nlow = 1e7\nhigh = 1e8\nlow = 2e7\n",
		   "r.ini:4: [stiffness.bearing] low = 2e7: duplicate key (already set on line 2)");
	expect_bad("[stiffness.bearing]\nlow = 1e7\nhigh = 1e8\n  9e9\n",
		   "r.ini:4: '  9e9': an indented line continues the previous value");
	expect_bad("[stiffness.bearing]\nlow = 0x1p24\nhigh = 1e8\n",
		   "r.ini:2: [stiffness.bearing] low = 0x1p24: not a finite decimal number");
	expect_bad("[stiffness.bearing]\nlow = 1e7\nhigh = 1e999\n",
		   "r.ini:3: [stiffness.bearing] high = 1e999: not a finite decimal number");
	expect_bad("[spall.crossing]\ndistribution = discrete\nvalues = 1,,2\n",
		   "r.ini:3: [spall.crossing] values = 1,,2: item 2 is empty");
	expect_bad("[spall.crossing]\ndistribution = discrete\nvalues = 1, 2,\n",
		   "r.ini:3: [spall.crossing] values = 1, 2,: item 3 is empty");
	expect_bad("[spall.angle]\nlow = -1\nhigh = 1\nshape = flat\n", "r.ini:4: [spall.angle] shape = flat: unknown field");
	expect_bad("[spall.impact_time]\nlow = 1e-5\nhigh = 0.5\n", "[spall.impact_time] high 0.5 is not a usable value");
	expect_bad("[stiffness.bearing]\ndistribution = loguniform\nlow = 0\nhigh = 1e9\n", "loguniform needs low > 0");
	expect_bad("[spall.crossing]\ndistribution = discrete\n", "needs values");
	expect_bad("; nothing\n", "no ranges");
	/* the position pseudo-range (ema_pos.h) */
	expect_bad("[spall.position]\nwindow = 2\n",
		   "r.ini:2: [spall.position] window = 2 rad: allowed (0, pi/2]");
	expect_bad("[spall.position]\nwindow = -0.1\n", "r.ini:2: [spall.position] window = -0.1");
	expect_bad("[spall.position]\nwindow = wide\n",
		   "r.ini:2: [spall.position] window = wide: not a finite decimal number");
	expect_bad("[spall.position]\nlow = 0\n", "r.ini:2: [spall.position] low = 0: spall.position "
		   "is the unit coordinate");
	expect_bad("[spall.position]\nvalues = 0, 1\n", "r.ini:2: [spall.position] values = 0, 1");
	expect_bad("[spall.position]\nscope = rig\n", "r.ini:2: [spall.position] scope = rig");
	expect_bad("[spall.position]\ndistribution = discrete\n",
		   "r.ini:2: [spall.position] distribution = discrete: allowed uniform");
	expect_bad("[spall.position]\nshape = flat\n", "r.ini:2: [spall.position] shape = flat: "
		   "unknown field");
	expect_bad("[spall.position]\nwindow = 0.2\n\n[spall.crossing]\ndistribution = discrete\n"
		   "values = 0, 1\n", "r.ini:4: [spall.crossing] with [spall.position] (");
	{	/* a NUL byte and /dev/zero: bounded, named (the configuration's reader) */
		char *dir = ema_test_tmpdir(), path[4096], cmd[8192], out[8192];
		snprintf(path, sizeof path, "%s/r.ini", dir);
		FILE *f = fopen(path, "w");
		ck_assert_ptr_nonnull(f);
		fwrite("[stiffness.bearing]\nlow = 1e7\0junk\nhigh = 1e8\n", 1, 46, f);
		fclose(f);
		snprintf(cmd, sizeof cmd, "%s uq --quiet --ranges %s --out %s/out 2>&1",
			 ema_test_bin(), path, dir);
		ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 2);
		ck_assert_msg(strstr(out, "r.ini:2: ") && strstr(out, "a NUL byte"), "%s", out);
		snprintf(cmd, sizeof cmd, "timeout 20 %s uq --quiet --ranges /dev/zero --out %s/out "
			 "2>&1", ema_test_bin(), dir);
		ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 2);
		ck_assert_msg(strstr(out, "/dev/zero is a device or pipe, not a regular file"),
			      "%s", out);
		ema_test_rmdir(dir);
	}
}
END_TEST

typedef struct cal_case {
	ema_params base;
	ema_range r[2];
	double target[EMA_NDOF];
	size_t evals;
} cal_case;

static int eval_at(cal_case *c, const double *v, double *q)
{
	ema_params p = c->base;
	char msg[512];
	ema_uq_eval_opts eo = { 0 };
	for (int i = 0; i < 2; i++)
		if (ema_range_set(&c->r[i], &p, v[i], "test"))
			return -1;
	c->evals++;
	return ema_uq_eval(&p, &eo, q, msg, sizeof msg, NULL);
}

static double cal_obj(void *ctx, const double *u)
{
	cal_case *c = ctx;
	double v[2] = { ema_range_value(&c->r[0], u[0]), ema_range_value(&c->r[1], u[1]) };
	double q[EMA_UQ_NQ], f = 0;
	if (eval_at(c, v, q))
		return NAN;
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		double d = (q[EMA_UQ_Q_FC(ch)] - c->target[ch]) / fmax(fabs(c->target[ch]), 0.1);
		f += d * d;
	}
	return f;
}

START_TEST(calibration_recovers)
{
	cal_case c = { 0 };
	ema_params_default(&c.base);
	ck_assert_int_eq(ema_params_set(&c.base, "solver.rtol=1e-7", "test"), 0);
	snprintf(c.r[0].key, sizeof c.r[0].key, "spall.angle");
	c.r[0].lo = 0.02;
	c.r[0].hi = 0.25;
	snprintf(c.r[1].key, sizeof c.r[1].key, "geometry.conformity_nut");
	c.r[1].lo = 0.52;
	c.r[1].hi = 0.56;
	const double truth[2] = { 0.1, 0.545 };
	double q[EMA_UQ_NQ], u[2];
	ck_assert_int_eq(eval_at(&c, truth, q), 0);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		c.target[ch] = q[EMA_UQ_Q_FC(ch)];
	ema_calib_opts o = { .starts = 8, .refine = 1, .max_iter = 80, .size_tol = 1e-4, .step = 0.3 };
	ema_calib_result res;
	ck_assert_int_eq(ema_calib_minimise(2, cal_obj, &c, &o, u, &res), 0);
	double got[2] = { ema_range_value(&c.r[0], u[0]), ema_range_value(&c.r[1], u[1]) };
	if (getenv("EMAREF_TEST_VERBOSE"))
		fprintf(stderr, "calibration: angle %.6g (true 0.1), f_n %.6g (true 0.545), residual %.3g, %zu evaluations\n",
			got[0], got[1], res.f, res.evals);
	ck_assert_abs(got[0], truth[0], 0.01 * truth[0]);
	ck_assert_abs(got[1], truth[1], 0.01 * truth[1]);
}
END_TEST

static json_t *need(json_t *o, const char *key)
{
	json_t *v = json_object_get(o, key);
	ck_assert_msg(v != NULL, "uq.json: no \"%s\"", key);
	return v;
}

START_TEST(quick_study_schema)
{
	char *dir = ema_test_tmpdir(), cmd[8192], out[16384], path[4200];
	snprintf(cmd, sizeof cmd, "cd %s && %s uq --quick --quiet --out %s/uq 2>&1", ema_test_src(),
		 ema_test_bin(), dir);
	int st = ema_test_run(cmd, out, sizeof out);
	ck_assert_msg(st == 0, "uq --quick exit %d: %s", st, out);
	snprintf(path, sizeof path, "%s/uq/uq.json", dir);
	json_error_t e;
	json_t *j = json_load_file(path, 0, &e);
	ck_assert_msg(j != NULL, "%s: %s", path, e.text);
	ck_assert_str_eq(json_string_value(need(j, "schema")), "emaref-uq/1");
	const char *sections[] = { "command", "revision", "date", "machine", "wall_time_s",
				   "point_cost_s", "evaluations", "settings", "ranges", "nominal",
				   "nominal_rig", "u_num", "numerics", "speed_calibration", "records",
				   "local", "morris", "sobol", "propagation", "identifiability",
				   "calibration", "vv20" };
	for (size_t i = 0; i < sizeof sections / sizeof sections[0]; i++)
		need(j, sections[i]);
	json_t *vv = need(j, "vv20");
	/* paper f_b, three simulated FC, four rig FC under each of the two
	 * Table 2 readings, twelve rates; the rig's f_b is not a row */
	ck_assert_uint_eq(json_array_size(vv), 1 + 3 + 8 + 12);
	ck_assert(json_is_number(need(need(j, "speed_calibration"), "speed_rpm")));
	ck_assert(json_is_number(need(need(j, "speed_calibration"), "u_speed_rpm")));
	json_t *num = need(j, "numerics");
	ck_assert_uint_ge(json_integer_value(need(num, "points_rerun")), 22);
	ck_assert_uint_eq(json_array_size(need(num, "quantities")), json_array_size(vv));
	/* the study's u_num within 0.1 of the other uncertainties, or tightened */
	ck_assert(json_is_true(need(num, "all_within_0.1")) ||
		  json_integer_value(need(num, "tightened")) > 0);
	ck_assert(json_is_true(need(need(num, "nominal_vs_verification"), "ok")));
	ck_assert(json_is_number(need(need(need(json_array_get(need(j, "local"), 0), "quantities"),
					  "fc_y_n"), "dQdp_error")));
	size_t i;
	json_t *row;
	json_array_foreach(vv, i, row) {
		const char *f[] = { "quantity", "source", "hypothesis", "primary", "processing", "S",
				    "S_exact", "D", "u_D", "E", "u_num", "u_input", "u_val", "ratio",
				    "verdict", "cause" };
		for (size_t k = 0; k < sizeof f / sizeof f[0]; k++)
			need(row, f[k]);
		ck_assert_msg(strcmp(json_string_value(need(row, "source")), "rig (observed; model at 180 rpm)"),
			      "the rig's f_b is a vv20 row");
		double S = json_number_value(need(row, "S")), D = json_number_value(need(row, "D"));
		double E = json_number_value(need(row, "E")), uv = json_number_value(need(row, "u_val"));
		double un = json_number_value(need(row, "u_num")), ui = json_number_value(need(row, "u_input"));
		double ud = json_number_value(need(row, "u_D"));
		ck_assert_abs(E, S - D, 1e-12 * fmax(1, fabs(S)));
		ck_assert_abs(uv, sqrt(un * un + ui * ui + ud * ud), 1e-12 * fmax(uv, 1e-300));
		ck_assert_abs(json_number_value(need(row, "ratio")), fabs(E) / uv, 1e-12 * fabs(E) / uv);
		ck_assert(ud > 0);
		/* the rule (far-from-normal rows use h95 in place of 2 u_input) */
		json_t *dist = need(row, "input_distribution");
		double w = json_is_true(need(dist, "far_from_normal")) ?
			   json_number_value(need(dist, "h95")) : 2 * ui;
		double k2 = sqrt(4 * un * un + w * w + 4 * ud * ud);
		const char *v = json_string_value(need(row, "verdict"));
		const char *want = fabs(E) > k2 ? "inconsistent" :
				   (fabs(D) <= k2 || fabs(S) <= sqrt(4 * un * un + w * w)) ?
				   "not discriminating" : "consistent";
		ck_assert_msg(!strcmp(v, want), "row %zu (%s): verdict %s, the rule gives %s", i,
			      json_string_value(need(row, "quantity")), v, want);
		ck_assert_msg(strcmp(v, "consistent") || 2 * uv < fabs(D),
			      "row %zu consistent while 2 u_val %.17g >= |D| %.17g", i, 2 * uv, fabs(D));
	}
	/* issue 22 item 5: Sobol on the ranges the Morris screening retains,
	 * the others at nominal; N from the start to at most the cap, and
	 * identifiability over the region with its singular values apart */
	json_t *so = need(j, "sobol"), *scr = need(so, "screening");
	ck_assert(json_is_true(need(scr, "applied")));
	size_t nret = 0, npar = json_array_size(need(scr, "parameters"));
	json_array_foreach(need(scr, "parameters"), i, row) {
		int kept = json_is_true(need(row, "retained"));
		nret += (size_t)kept;
		ck_assert(kept || json_is_number(need(row, "held_at")));
		need(need(row, "morris"), "fc_y_n");
	}
	ck_assert_uint_ge(nret, 1);
	ck_assert_uint_lt(nret, npar);
	ck_assert_uint_eq(json_array_size(need(json_array_get(need(so, "indices"), 0), "parameters")),
			  nret);
	json_int_t sN = json_integer_value(need(so, "N"));
	ck_assert(sN >= json_integer_value(need(so, "N_start")) &&
		  sN <= json_integer_value(need(so, "N_max")));
	ck_assert_int_eq(json_integer_value(need(so, "points")), sN * (json_int_t)(nret + 2));
	json_t *idf = need(j, "identifiability");
	ck_assert_uint_ge(json_integer_value(need(idf, "points_used")), 1);
	ck_assert_uint_eq(json_array_size(need(idf, "quantities")), json_array_size(vv));
	json_array_foreach(need(idf, "parameters"), i, row) {
		double f = json_number_value(need(row, "fraction_identifiable"));
		ck_assert(f >= 0 && f <= 1);
		/* never identifiable when Sobol or the screening find no influence */
		ck_assert(!json_is_true(need(row, "identifiable")) ||
			  !json_is_false(need(row, "influential")));
	}
	json_t *sv0 = json_array_get(need(idf, "singular_values"), 0);
	ck_assert(json_is_number(need(sv0, "median")) && !json_object_get(sv0, "parameter"));
	/* every other section names parameters by their configuration keys */
	json_t *sob = json_array_get(need(need(j, "sobol"), "indices"), 0);
	const char *p0 = json_string_value(need(json_array_get(need(sob, "parameters"), 0), "parameter"));
	ck_assert(p0 && strchr(p0, '.'));
	/* issue 22: the scan, the global calibration per group, the
	 * hypotheses with one primary, the identities; quick says so */
	ck_assert(json_is_false(need(j, "study_of_record")));
	json_t *scan = need(j, "spall_scan");
	ck_assert(json_number_value(need(need(scan, "grid"), "base_step_rad")) > 0);
	json_t *ref = need(scan, "refinement");
	ck_assert(json_number_value(need(ref, "finest_step_rad")) <=
		  json_number_value(need(ref, "target_step_rad")));
	need(ref, "points_added");
	need(scan, "pattern_regions");
	need(need(need(scan, "extremes"), "y_n"), "at");
	json_t *cal = need(need(j, "calibration"), "groups");
	ck_assert_uint_ge(json_array_size(cal), 2);
	json_t *fitted = need(need(j, "calibration"), "parameters");
	ck_assert(strstr(json_string_value(need(json_array_get(fitted, 0), "parameter")),
			 "spall.crossing") != NULL);
	json_array_foreach(cal, i, row) {
		ck_assert(json_is_boolean(need(row, "converged")));
		ck_assert(json_is_boolean(need(row, "reachable")));
	}
	json_t *hyp = need(j, "hypotheses");
	size_t nprim = 0;
	json_array_foreach(hyp, i, row) {
		nprim += json_is_true(need(row, "primary"));
		need(row, "propagation");
		need(row, "calibration");
		need(row, "reason");
	}
	ck_assert_uint_ge(json_array_size(hyp), 2);
	ck_assert_uint_eq(nprim, 1);
	/* the location readings, +y primary, and a propagation with the
	 * verdict of every published FC under each hypothesis */
	size_t nfcrow = 0, nloc[3] = { 0 };
	json_array_foreach(vv, i, row)
		nfcrow += !strncmp(json_string_value(need(row, "quantity")), "FC ", 3);
	ck_assert_uint_eq(nfcrow, 3 + 8);
	json_array_foreach(hyp, i, row) {
		const char *loc = json_string_value(need(row, "location"));
		ck_assert_ptr_nonnull(loc);
		nloc[0] += !strcmp(loc, "plus_y");
		nloc[1] += !strcmp(loc, "minus_y");
		nloc[2] += !strcmp(loc, "anywhere");
		if (json_is_true(need(row, "primary")))
			ck_assert_str_eq(loc, "plus_y");
		json_t *pr = need(row, "propagation");
		ck_assert_uint_ge(json_integer_value(need(pr, "points")), 16);
		ck_assert(json_number_value(need(need(need(pr, "fc"), "y_n"), "sd")) > 0);
		json_t *ver = need(pr, "verdicts"), *x;
		size_t k, cnt[3] = { 0 };
		ck_assert_uint_eq(json_array_size(ver), nfcrow);
		json_array_foreach(ver, k, x) {
			ema_vv20 v = { .S = json_number_value(need(x, "S")),
				       .D = json_number_value(need(x, "D")),
				       .u_num = json_number_value(need(x, "u_num")),
				       .u_input = json_number_value(need(x, "u_input")),
				       .u_D = json_number_value(need(x, "u_D")), .h95 = NAN };
			if (json_is_true(need(x, "far_from_normal")))
				v.h95 = json_number_value(need(x, "h95"));
			ema_vv20_decide(&v);
			const char *got = json_string_value(need(x, "verdict"));
			ck_assert_msg(!strcmp(got, v.verdict), "hypothesis %zu row %zu: %s, the rule %s",
				      i, k, got, v.verdict);
			cnt[!strcmp(got, "inconsistent") ? 0 : !strcmp(got, "not discriminating") ? 1 : 2]++;
		}
		json_t *vc = need(pr, "verdict_counts");
		ck_assert_uint_eq(json_integer_value(need(vc, "inconsistent")), cnt[0]);
		ck_assert_uint_eq(json_integer_value(need(vc, "not_discriminating")), cnt[1]);
		ck_assert_uint_eq(json_integer_value(need(vc, "consistent")), cnt[2]);
	}
	ck_assert(nloc[0] >= 1 && nloc[1] == 1 && nloc[2] == 1);
	json_t *idn = need(j, "identities");
	ck_assert(json_number_value(need(idn, "max_abs_fc_y_s_minus_y_n")) >= 0);
	need(idn, "max_spread_fc_z_s_z_n_theta_s_theta_m");
	/* the report and its figures */
	const char *files[] = { "uq.html", "uq.md", "sobol-design.csv", "figures/tornado.gp",
				"figures/morris.dat", "figures/sobol.gp", "figures/fc-distribution.dat",
				"figures/calibration.gp", "figures/scan-fc-y_n.gp",
				"figures/scan-fc-z_n.dat" };
	for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
		snprintf(path, sizeof path, "%s/uq/%s", dir, files[k]);
		char *t = ema_test_slurp(path);
		ck_assert_msg(t && *t, "missing %s", files[k]);
		free(t);
	}
	json_decref(j);
	/* the paper-case report beside it carries the verdict of every
	 * published quantity (its validation section reads ../uncertainty);
	 * run with the study's integrator, so that its FFT values are the
	 * same computation as the study's processed S */
	snprintf(cmd, sizeof cmd, "mv %s/uq %s/uncertainty && cd %s && %s report --quick --quiet "
		 "--set solver.method=dop853 "
		 "--out %s/paper-case 2>&1", dir, dir, ema_test_src(), ema_test_bin(), dir);
	st = ema_test_run(cmd, out, sizeof out);
	ck_assert_msg(st == 0, "report --quick exit %d: %s", st, out);
	snprintf(path, sizeof path, "%s/paper-case/results.json", dir);
	j = json_load_file(path, 0, &e);
	ck_assert_msg(j != NULL, "%s: %s", path, e.text);
	json_t *val = need(j, "validation");
	ck_assert_uint_eq(json_array_size(need(val, "rows")), 1 + 3 + 8 + 12);
	/* the first screen: the same rows, the same verdicts */
	json_t *sr = need(need(j, "summary"), "rows");
	snprintf(path, sizeof path, "%s/uncertainty/uq.json", dir);
	json_t *u = json_load_file(path, 0, &e);
	ck_assert_ptr_nonnull(u);
	json_t *uv = need(u, "vv20");
	ck_assert_uint_eq(json_array_size(sr), json_array_size(uv));
	json_array_foreach(uv, i, row) {
		json_t *x = json_array_get(sr, i);
		ck_assert_str_eq(json_string_value(need(x, "quantity")),
				 json_string_value(need(row, "quantity")));
		ck_assert_str_eq(json_string_value(need(x, "source")), json_string_value(need(row, "source")));
		ck_assert_str_eq(json_string_value(need(x, "verdict")), json_string_value(need(row, "verdict")));
	}
	/* like with like: the paper's FC rows' S is the FFT (rectangular)
	 * value of `emaref report` on the same record, within its u_num */
	json_t *fr = need(need(j, "fc"), "fft_rect");
	size_t nfc = 0;
	json_array_foreach(uv, i, row) {
		const char *q = json_string_value(need(row, "quantity"));
		if (strncmp(q, "FC ", 3) || strcmp(json_string_value(need(row, "source")), "paper (simulated)"))
			continue;
		double S = json_number_value(need(row, "S")), un = json_number_value(need(row, "u_num"));
		double R = json_number_value(need(fr, q + 3));
		ck_assert_msg(fabs(S - R) <= un, "%s: uq's S %.17g, the report's FFT value %.17g, "
			      "difference %.3g beyond u_num %.3g", q, S, R, fabs(S - R), un);
		nfc++;
	}
	ck_assert_uint_eq(nfc, 3);
	json_decref(u);
	snprintf(path, sizeof path, "%s/paper-case/report.html", dir);
	char *html = ema_test_slurp(path);
	ck_assert(html && strstr(html, "Validation (ASME V&amp;V 20)") && strstr(html, "../uncertainty/uq.html"));
	free(html);
	json_decref(j);
	ema_test_rmdir(dir);
}
END_TEST

/* the verdict rule in its order (ema_vv20.h) */
START_TEST(vv20_rule)
{
	/* FC z_s of the rig against the model before issue 24: |E| <= 2 u_val
	 * but 2 u_val >= |D|, opposite signs: not discriminating, never
	 * consistent */
	ema_vv20 v = { .S = -0.750, .D = 0.440, .u_num = 7.5e-10, .u_input = 0.6, .u_D = 0.1,
		       .h95 = NAN };
	ema_vv20_decide(&v);
	ck_assert_str_eq(v.verdict, "not discriminating");
	ck_assert_abs(v.u_val, sqrt(7.5e-10 * 7.5e-10 + 0.36 + 0.01), 1e-15);
	ck_assert_abs(v.ratio, 1.19 / v.u_val, 1e-14);
	/* |E| > 2 u_val wins over the rest */
	v = (ema_vv20){ .S = -10.6, .D = 1.41, .u_input = 1.3, .u_D = 3e-5, .h95 = NAN };
	ema_vv20_decide(&v);
	ck_assert_str_eq(v.verdict, "inconsistent");
	/* |S| indistinguishable from 0 */
	v = (ema_vv20){ .S = 0.1, .D = 0.3, .u_num = 0, .u_input = 0.12, .u_D = 0.01, .h95 = NAN };
	ema_vv20_decide(&v);
	ck_assert_str_eq(v.verdict, "not discriminating");
	/* both resolved and close */
	v = (ema_vv20){ .S = 1.0, .D = 1.1, .u_num = 1e-3, .u_input = 0.05, .u_D = 0.02, .h95 = NAN };
	ema_vv20_decide(&v);
	ck_assert_str_eq(v.verdict, "consistent");
	/* a far-from-normal sample: its 95 % half-width replaces 2 u_input */
	v.h95 = 1.0;
	ema_vv20_decide(&v);
	ck_assert_str_eq(v.verdict, "not discriminating");
	/* the normality test: a normal-ish sample passes, a skewed one not */
	double x[400], sk, ku, h;
	for (int i = 0; i < 400; i++) {	/* a smooth symmetric sample: uniform quantiles of a
					   triangular density (skew 0, excess kurtosis -0.6) */
		double p = (i + 0.5) / 400;
		x[i] = p < 0.5 ? sqrt(2 * p) - 1 : 1 - sqrt(2 * (1 - p));
	}
	ck_assert_int_eq(ema_vv20_far_from_normal(x, 400, &sk, &ku, &h), 0);
	ck_assert_abs(sk, 0, 1e-10);
	ck_assert_abs(h, 0.5 * (x[389] - x[10]), 1e-15);	/* nearest ranks 10, 389 */
	for (int i = 0; i < 400; i++)	/* exponential quantiles: skewness 2 */
		x[i] = -log(1 - (i + 0.5) / 400);
	ck_assert_int_eq(ema_vv20_far_from_normal(x, 400, &sk, &ku, &h), 1);
	ck_assert(sk > 1.5);
	/* the conclusion counts what it says */
	const char *q[3] = { "FC y_n", "FC y_s", "f_b" }, *src[3] = { "paper", "rig", "paper" };
	const char *vd[3] = { "inconsistent", "not discriminating", "consistent" };
	size_t cnt[3];
	char buf[512];
	ema_vv20_conclude(3, q, src, vd, NULL, cnt, buf, sizeof buf);
	ck_assert_uint_eq(cnt[0], 1);
	ck_assert_uint_eq(cnt[1], 1);
	ck_assert_uint_eq(cnt[2], 1);
	ck_assert_msg(strstr(buf, "inconsistent with 1 of the 3") && strstr(buf, "(FC y_n, paper)"), "%s", buf);
}
END_TEST

/* the nominal point against the verification summary: a verification
 * report whose FC z_s differs beyond the combined u_num fails the study
 * (exit 1); without one, the rows say the study's own u_num was used */
START_TEST(nominal_vs_verification)
{
	char *dir = ema_test_tmpdir(), cmd[8192], out[16384], path[4200];
	json_error_t e;
	snprintf(path, sizeof path, "%s/reports/verification/verification.json", ema_test_src());
	json_t *v = json_load_file(path, 0, &e);
	ck_assert_msg(v != NULL, "%s: %s", path, e.text);
	size_t i;
	json_t *row;
	int moved = 0;
	json_array_foreach(need(v, "summary"), i, row)
		if (!strcmp(json_string_value(need(row, "quantity")), "FC z_s")) {
			double x = json_number_value(need(row, "value"));
			json_object_set_new(row, "value", json_real(x + 0.05));
			moved = 1;
		}
	ck_assert(moved);
	snprintf(path, sizeof path, "%s/bad-verification.json", dir);
	ck_assert_int_eq(json_dump_file(v, path, JSON_REAL_PRECISION(17)), 0);
	json_decref(v);
	snprintf(cmd, sizeof cmd, "cd %s && %s uq --quick --quiet --method mc --samples 4 "
		 "--verification %s --out %s/bad 2>&1", ema_test_src(), ema_test_bin(), path, dir);
	int st = ema_test_run(cmd, out, sizeof out);
	ck_assert_msg(st == 1, "exit %d (want 1): %s", st, out);
	ck_assert_msg(strstr(out, "fc_z_s") && strstr(out, "verification report"), "%s", out);
	/* no verification report: the study's own u_num, said in every row */
	snprintf(cmd, sizeof cmd, "cd %s && %s uq --quick --quiet --method mc --samples 4 "
		 "--ranges %s/experimental_data/assumed-ranges.ini "
		 "--expdata %s/experimental_data --out %s/own 2>&1", dir, ema_test_bin(),
		 ema_test_src(), ema_test_src(), dir);
	st = ema_test_run(cmd, out, sizeof out);
	ck_assert_msg(st == 0, "exit %d: %s", st, out);
	snprintf(path, sizeof path, "%s/own/uq.json", dir);
	json_t *j = json_load_file(path, 0, &e);
	ck_assert_msg(j != NULL, "%s: %s", path, e.text);
	ck_assert(json_is_false(need(need(need(j, "numerics"), "nominal_vs_verification"), "available")));
	json_array_foreach(need(j, "vv20"), i, row)
		ck_assert_msg(strstr(json_string_value(need(row, "cause")), "own measured u_num"),
			      "row %zu: %s", i, json_string_value(need(row, "cause")));
	json_decref(j);
	ema_test_rmdir(dir);
}
END_TEST

/* the same rows through OpenTURNS' Saltelli and Jansen estimators */
static void peer(const char *args)
{
	char cmd[8192], out[65536];
	snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s/tests/uq/openturns_check.py %s 2>&1",
		 ema_test_src(), args);
	int st = ema_test_run(cmd, out, sizeof out);
	if (getenv("EMAREF_TEST_VERBOSE"))
		fputs(out, stderr);
	ck_assert_msg(st == 0, "OpenTURNS peer check exit %d:\n%s", st, out);
	ck_assert_msg(strstr(out, "agree") != NULL, "nothing compared:\n%s", out);
}

START_TEST(peer_openturns)
{
	char *dir = ema_test_tmpdir(), path[4200], cmd[8192], out[8192], args[8800];
	/* Ishigami: emaref's design, outputs and indices */
	const size_t k = 3, N = 512, rows = N * (k + 2);
	double *X = malloc(rows * k * sizeof *X), var;
	ema_sobol_index idx[3];
	json_t *jx = json_array(), *jy = json_array();
	double *Y = malloc(rows * sizeof *Y);
	ck_assert_int_eq(ema_gsa_saltelli_design(k, N, X), 0);
	for (size_t r = 0; r < rows; r++) {
		double x[3];
		for (int i = 0; i < 3; i++)
			x[i] = -M_PI + 2 * M_PI * X[r * k + i];
		Y[r] = sin(x[0]) + 7 * sin(x[1]) * sin(x[1]) + 0.1 * pow(x[2], 4) * sin(x[0]);
		json_array_append_new(jx, json_pack("[f,f,f]", X[r * k], X[r * k + 1], X[r * k + 2]));
		json_array_append_new(jy, json_real(Y[r]));
	}
	ck_assert_int_eq(ema_gsa_sobol(k, N, 1, Y, 500, 3, idx, &var), 0);
	json_t *ji = json_array();
	for (int i = 0; i < 3; i++)
		json_array_append_new(ji, json_pack("[f,f,f,f,f,f]", idx[i].S1, idx[i].S1_lo, idx[i].S1_hi,
						    idx[i].ST, idx[i].ST_lo, idx[i].ST_hi));
	json_t *d = json_pack("{s:o,s:o,s:I,s:o}", "X", jx, "Y", jy, "N", (json_int_t)N, "indices", ji);
	snprintf(path, sizeof path, "%s/ishigami.json", dir);
	ck_assert_int_eq(json_dump_file(d, path, JSON_REAL_PRECISION(17)), 0);
	json_decref(d);
	free(X);
	free(Y);
	snprintf(args, sizeof args, "--ishigami %s", path);
	peer(args);
	/* a small emaref design: three parameters, the rows emaref evaluated */
	snprintf(cmd, sizeof cmd, "cd %s && %s uq --quiet --method sobol --samples 64 "
		 "--ranges tests/uq/peer-ranges.ini --out %s/peer 2>&1", ema_test_src(), ema_test_bin(), dir);
	int st = ema_test_run(cmd, out, sizeof out);
	ck_assert_msg(st == 0, "uq exit %d: %s", st, out);
	snprintf(args, sizeof args, "%s/peer/sobol-design.csv %s/peer/uq.json fc_y_n fc_theta_m normal_P1_y_n",
		 dir, dir);
	peer(args);
	ema_test_rmdir(dir);
}
END_TEST

/* the same study serially and on two MPI ranks: the same numbers */
START_TEST(mpi_identical)
{
	char *dir = ema_test_tmpdir(), cmd[8192], out[8192], path[4200];
	json_t *j[2];
	for (int np = 1; np <= 2; np++) {
		if (np == 1)
			snprintf(cmd, sizeof cmd, "cd %s && %s uq --quick --quiet --method "
				 "local,morris,sobol,mc --trajectories 2 --samples 4 --out %s/np1 2>&1",
				 ema_test_src(), ema_test_bin(), dir);
		else
			snprintf(cmd, sizeof cmd, "cd %s && mpirun --allow-run-as-root --oversubscribe -np 2 "
				 "%s uq --quick --quiet --method local,morris,sobol,mc --trajectories 2 "
				 "--samples 4 --out %s/np2 2>&1", ema_test_src(), ema_test_bin(), dir);
		int st = ema_test_run(cmd, out, sizeof out);
		ck_assert_msg(st == 0, "np %d: exit %d: %s", np, st, out);
		snprintf(path, sizeof path, "%s/np%d/uq.json", dir, np);
		json_error_t e;
		j[np - 1] = json_load_file(path, 0, &e);
		ck_assert_msg(j[np - 1] != NULL, "%s: %s", path, e.text);
		const char *drop[] = { "date", "machine", "wall_time_s", "point_cost_s", "command", "settings" };
		for (size_t k = 0; k < sizeof drop / sizeof drop[0]; k++)
			json_object_del(j[np - 1], drop[k]);
	}
	ck_assert_int_eq(json_integer_value(json_object_get(j[1], "failed")), 0);
	char *a = json_dumps(j[0], JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
	char *b = json_dumps(j[1], JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
	ck_assert_msg(a && b && !strcmp(a, b), "uq.json differs between 1 and 2 ranks");
	free(a);
	free(b);
	json_decref(j[0]);
	json_decref(j[1]);
	ema_test_rmdir(dir);
}
END_TEST

/* `emaref uq ARGS` on a one-parameter ranges file, stdout and stderr apart */
static int run_apart(const char *dir, const char *args, char **out, char **err)
{
	char cmd[8192];
	snprintf(cmd, sizeof cmd,
		 "printf '[spall.angle]\\nlow = -0.1\\nhigh = 0.1\\n' >%s/r.ini && cd %s && "
		 "%s uq --quick --method local --ranges %s/r.ini --out %s/out %s "
		 ">%s/stdout 2>%s/stderr", dir, ema_test_src(), ema_test_bin(), dir, dir, args,
		 dir, dir);
	int st = ema_test_run(cmd, NULL, 0);
	*out = ema_test_slurp(ema_test_path(dir, "stdout"));
	*err = ema_test_slurp(ema_test_path(dir, "stderr"));
	ck_assert(*out && *err);
	return st;
}

START_TEST(messages_on_stderr)
{
	char *dir = ema_test_tmpdir(), *out, *err, want[8192];
	int st = run_apart(dir, "", &out, &err);
	ck_assert_msg(st == 0, "uq exit %d: %s", st, err);
	/* every line a note of the study, in the study's order: the nominal
	 * point first, then the rig's, the measured numerics, the records and
	 * the local step last (no progress line: stderr is not a terminal) */
	static const char *const order[] = {
		"emaref uq: nominal point (normal and faulty, each to its detected steady state, "
		"dop853 at rtol 1e-08)\n",
		"emaref uq: nominal point at the rig's speed ",
		"emaref uq: numerics: ",
		"emaref uq: the paper record: ",
		"emaref uq: the rig record: ",
		"emaref uq: local sensitivities of 1 parameters (4 points)\n",
	};
	const char *at = err;
	for (size_t k = 0; k < sizeof order / sizeof order[0]; k++) {
		const char *f = strstr(at, order[k]);
		ck_assert_msg(f != NULL, "note %zu '%s' missing or out of order in stderr:\n%s", k,
			      order[k], err);
		at = f + strlen(order[k]);
	}
	ck_assert_msg(*at == 0, "stderr goes on after the last note:\n%s", err);
	for (const char *l = err; *l; l = strchr(l, '\n') + 1) {
		ck_assert_msg(!strncmp(l, "emaref uq: ", 11), "a line that is no note:\n%s", err);
		ck_assert_ptr_nonnull(strchr(l, '\n'));
	}
	snprintf(want, sizeof want, "uncertainty report written: %1$s/out/uq.html, %1$s/out/uq.md, "
		 "%1$s/out/uq.json, %1$s/out/figures/\n", dir);
	ck_assert_msg(!strcmp(out, want), "stdout:\n%s", out);
	free(out);
	free(err);
	st = run_apart(dir, "--quiet", &out, &err);
	ck_assert_msg(st == 0 && !*err, "uq --quiet exit %d, stderr:\n%s", st, err);
	free(out);
	free(err);
	ema_test_rmdir(dir);
}
END_TEST

/* a killed study resumed: the journal cut 100 points short (inside the
 * Sobol design's growth) and a torn line gives the same uq.json as the whole run (wall times aside) */
static json_t *strip_times(json_t *j)
{
	const char *drop[] = { "wall_time_s", "point_cost_s", "date", "machine", "command" };
	for (size_t i = 0; i < sizeof drop / sizeof drop[0]; i++)
		json_object_del(j, drop[i]);
	return j;
}

START_TEST(resume_same)
{
	char *dir = ema_test_tmpdir(), cmd[8192], out[16384], a[4200], b[4200];
	/* the journal cut 100 points before its end: inside the Sobol
	 * design's last doubling (N 4 -> 8 -> 16), before identifiability */
	snprintf(cmd, sizeof cmd, "cd %s && %s uq --quick --quiet --method local,morris,sobol "
		 "--trajectories 2 --samples 4 --out %s/a 2>&1 && "
		 "mkdir -p %s/b && head -n $(( $(wc -l < %s/a/uq.journal) - 100 )) %s/a/uq.journal "
		 "> %s/b/uq.journal && printf '{\"k\": \"00ab' >> %s/b/uq.journal && "
		 "%s uq --quick --method local,morris,sobol --trajectories 2 --samples 4 --out %s/b "
		 "--resume 2>&1",
		 ema_test_src(), ema_test_bin(), dir, dir, dir, dir, dir, dir, ema_test_bin(), dir);
	int st = ema_test_run(cmd, out, sizeof out);
	ck_assert_msg(st == 0, "uq --resume exit %d: %s", st, out);
	/* the whole lines are taken, the torn one is not */
	size_t lines = 0;
	snprintf(a, sizeof a, "%s/a/uq.journal", dir);
	FILE *jf = fopen(a, "r");
	ck_assert(jf != NULL);
	for (int c; (c = fgetc(jf)) != EOF;)
		lines += c == '\n';
	fclose(jf);
	ck_assert_uint_gt(lines, 200);
	char want[64];
	snprintf(want, sizeof want, "resuming: %zu points", lines - 100);
	ck_assert_msg(strstr(out, want), "no '%s' in:\n%s", want, out);
	snprintf(a, sizeof a, "%s/a/uq.json", dir);
	snprintf(b, sizeof b, "%s/b/uq.json", dir);
	json_error_t e;
	json_t *ja = json_load_file(a, 0, &e), *jb = json_load_file(b, 0, &e);
	ck_assert(ja && jb);
	strip_times(ja);
	strip_times(jb);
	char *ta = json_dumps(ja, JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
	char *tb = json_dumps(jb, JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
	ck_assert_msg(ta && tb && !strcmp(ta, tb), "resumed uq.json differs");
	free(ta);
	free(tb);
	json_decref(ja);
	json_decref(jb);
	ema_test_rmdir(dir);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("uq");
	tcase_add_test(ema_tcase(s, "shipped_ranges", 1, 30), shipped_ranges);
	tcase_add_test(ema_tcase(s, "position_mapping", 1, 30), position_mapping);
	tcase_add_test(ema_tcase(s, "bad_ranges", 0, 60), bad_ranges);
	tcase_add_test(ema_tcase(s, "calibration_recovers", 0, 300), calibration_recovers);
	tcase_add_test(ema_tcase(s, "quick_study_schema", 0, 900), quick_study_schema);
	tcase_add_test(ema_tcase(s, "vv20_rule", 1, 30), vv20_rule);
	tcase_add_test(ema_tcase(s, "nominal_vs_verification", 0, 300), nominal_vs_verification);
	tcase_add_test(ema_tcase(s, "peer_openturns", 0, 600), peer_openturns);
	tcase_add_test(ema_tcase(s, "mpi_identical", 0, 300), mpi_identical);
	tcase_add_test(ema_tcase(s, "messages_on_stderr", 0, 60), messages_on_stderr);
	tcase_add_test(ema_tcase(s, "resume_same", 0, 300), resume_same);
	return s;
}

EMA_TEST_MAIN()
