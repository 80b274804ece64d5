/* ema_pos.c - the spall's position sets and their unit coordinate
 * (ema_pos.h). */
#include "ema_pos.h"

#include "ema_error.h"
#include "ema_scan.h"

#include <float.h>
#include <math.h>
#include <stdio.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

const char *ema_pos_set_name(enum ema_pos_set set)
{
	switch (set) {
	case EMA_POS_ANYWHERE: return "anywhere";
	case EMA_POS_PLUS_Y: return "plus_y";
	case EMA_POS_MINUS_Y: return "minus_y";
	case EMA_POS_NSET: break;
	}
	return "?";
}

const char *ema_pos_set_text(enum ema_pos_set set)
{
	switch (set) {
	case EMA_POS_ANYWHERE: return "anywhere on the loaded arc (s_f over [Delta_f/2, Phi - "
				      "Delta_f/2])";
	case EMA_POS_PLUS_Y: return "at +y: phi_f within the window about 0 on every valid crossing";
	case EMA_POS_MINUS_Y: return "at -y: phi_f within the window about pi on every valid "
				     "crossing";
	case EMA_POS_NSET: break;
	}
	return "?";
}

int ema_pos_intervals(const ema_params *p, enum ema_pos_set set, double w, double *a,
		      double *b, size_t *n)
{
	double lo, hi;
	int rc = ema_spall_arc_range(p, &lo, &hi);
	*n = 0;
	if (rc)
		return rc;
	/* the valid arc's ends moved inward by 64 ulp of its length: the
	 * rounding of phi_f = s_f - theta_pr and back cannot then put the
	 * centre outside the arc that ema_params_derive checks */
	double eps = 64 * DBL_EPSILON * hi;
	lo += eps;
	hi -= eps;
	if (!(lo <= hi))
		return EMA_ERROR(EMA_ECONFIG, "spall.position: the loaded arc holds no spall centre "
				 "(valid arc [%.6g, %.6g] rad)", lo, hi);
	if (set == EMA_POS_ANYWHERE) {
		a[0] = lo;
		b[0] = hi;
		*n = 1;
		return 0;
	}
	if (!(w > 0 && w <= M_PI / 2))
		return EMA_ERROR(EMA_ECONFIG, "spall.position: window = %.17g rad must lie in (0, pi/2]",
				 w);
	/* the window centre phi_c on crossing k: s = ((phi_c + theta_pr) mod
	 * 2 pi) + 2 pi k (MODEL_SPEC §6 with phi_en = -theta_pr) */
	double phi_c = set == EMA_POS_MINUS_Y ? M_PI : 0;
	double c0 = fmod(phi_c + p->theta_pr, 2 * M_PI);
	if (c0 < 0)
		c0 += 2 * M_PI;
	for (int k = 0; c0 + 2 * M_PI * k <= hi; k++) {
		double c = c0 + 2 * M_PI * k;
		if (c < lo)
			continue;	/* (phi_c, k) is not a valid pair */
		if (*n == EMA_POS_MAXINT)
			return EMA_ERROR(EMA_ECONFIG, "spall.position: more than %d crossings",
					 EMA_POS_MAXINT);
		a[*n] = fmax(c - w, lo);
		b[*n] = fmin(c + w, hi);
		(*n)++;
	}
	if (!*n)
		return EMA_ERROR(EMA_ECONFIG, "spall.position: no crossing of phi_f = %s lies on the "
				 "loaded arc [%.6g, %.6g] rad at geometry.return_tube_angle = %.17g",
				 set == EMA_POS_MINUS_Y ? "pi" : "0", lo, hi, p->theta_pr);
	return 0;
}

int ema_pos_arc(const ema_params *p, enum ema_pos_set set, double w, double u, double *s_f)
{
	double a[EMA_POS_MAXINT], b[EMA_POS_MAXINT], L = 0;
	size_t n;
	int rc = ema_pos_intervals(p, set, w, a, b, &n);
	if (rc)
		return rc;
	u = u < 0 ? 0 : u > 1 ? 1 : u;
	for (size_t i = 0; i < n; i++)
		L += b[i] - a[i];
	double t = u * L, c = 0;
	size_t i = 0;
	/* the interval whose cumulated length reaches t (a joint belongs to
	 * the interval it ends) */
	while (i + 1 < n && t > c + (b[i] - a[i])) {
		c += b[i] - a[i];
		i++;
	}
	*s_f = fmin(a[i] + (t - c), b[i]);
	return 0;
}

double ema_pos_unit(const ema_params *p, enum ema_pos_set set, double w, double s_f)
{
	double a[EMA_POS_MAXINT], b[EMA_POS_MAXINT], L = 0, c = 0, u = NAN;
	size_t n;
	if (ema_pos_intervals(p, set, w, a, b, &n)) {
		ema_error_clear();
		return NAN;
	}
	for (size_t i = 0; i < n; i++)
		L += b[i] - a[i];
	for (size_t i = 0; i < n && isnan(u); i++) {
		if (s_f >= a[i] && s_f <= b[i])
			u = L > 0 ? (c + (s_f - a[i])) / L : 0.5;
		c += b[i] - a[i];
	}
	return u;
}

int ema_pos_set_unit(ema_params *p, enum ema_pos_set set, double w, double u,
		     const char *origin)
{
	double s_f;
	int rc = ema_pos_arc(p, set, w, u, &s_f);
	if (rc) {
		char msg[1024];
		snprintf(msg, sizeof msg, "%s", ema_error_message());
		return EMA_ERROR(rc, "%s: %s", origin, msg);
	}
	return ema_spall_set_arc(p, s_f, origin);
}
