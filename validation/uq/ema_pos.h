/* ema_pos.h - the spall's position as one unit coordinate of the
 * uncertainty study: the pseudo-range `spall.position` (private to
 * validation/uq/).
 *
 * A location hypothesis allows a set of arc coordinates s_f of the spall
 * centre (MODEL_SPEC §6: s_f = ((φ_f − φ_en) mod 2π) + 2π k_f, valid over
 * [Δ_f/2, Φ − Δ_f/2]), a union of disjoint intervals:
 *   anywhere  the whole valid arc [Δ_f/2, Φ − Δ_f/2];
 *   +y        φ_f within ±w of 0 on every crossing k_f whose window centre
 *             (φ_f = 0, k_f) is valid, each window clipped to the valid arc;
 *   −y        the same about φ_f = π.
 * The set depends on θ_pr (φ_en = −θ_pr) and on the spall width (Δ_f), so
 * it is evaluated at the point's own parameters, after those are set.  The
 * unit coordinate u in [0, 1] is mapped onto the set by arc length: with
 * the intervals [a_i, b_i] in order and L = Σ (b_i − a_i), s_f = a_i + (uL
 * − C_i) on the interval i where the cumulated length C_i < uL ≤ C_i+1
 * (u = 0 gives a_0).  The map is monotone, continuous inside an interval,
 * and takes every value of the set; every mapped s_f is a valid (φ_f, k_f)
 * pair by construction (ema_spall_set_arc), so a design built of unit
 * coordinates is a product of valid ranges whatever θ_pr is.
 */
#ifndef EMA_POS_H
#define EMA_POS_H

#include "ema_params.h"

#include <stddef.h>

#define EMA_POS_KEY "spall.position"
/* the one-line definition the reports print beside the key */
#define EMA_POS_DEFINITION "the spall centre's arc coordinate s_f (MODEL_SPEC 6) as a unit " \
	"coordinate in [0, 1], uniform by arc length over the set of s_f the location hypothesis " \
	"allows (anywhere on the loaded arc, or +-window about phi_f = 0 (+y) or pi (-y) on every " \
	"valid crossing), at the point's own theta_pr and spall width"
#define EMA_POS_MAXINT 16	/* intervals of a set (5 crossings at most today) */

enum ema_pos_set { EMA_POS_ANYWHERE = 0, EMA_POS_PLUS_Y, EMA_POS_MINUS_Y, EMA_POS_NSET };

/* "anywhere", "plus_y", "minus_y" */
const char *ema_pos_set_name(enum ema_pos_set set);
/* one line: the set in words ("phi_f within +-15 deg of 0 (+y) on every
 * valid crossing") */
const char *ema_pos_set_text(enum ema_pos_set set);

/* The intervals [a[i], b[i]] (i < *n, ascending, disjoint) of the set at
 * p's θ_pr and spall width; w the half-width of the ±y windows (rad, in
 * (0, π/2]).  0, EMA_ECONFIG when the set is empty (named), or the
 * derivation's error. */
int ema_pos_intervals(const ema_params *p, enum ema_pos_set set, double w, double *a,
		      double *b, size_t *n);

/* s_f of unit coordinate u (clamped to [0, 1]) in the set at p. */
int ema_pos_arc(const ema_params *p, enum ema_pos_set set, double w, double u, double *s_f);

/* The unit coordinate of s_f in the set at p, or NaN when s_f is outside
 * it (or the set cannot be formed). */
double ema_pos_unit(const ema_params *p, enum ema_pos_set set, double w, double s_f);

/* Put the spall of p at unit coordinate u of the set (spall.angle and
 * spall.crossing, checked like --set).  origin names the point in
 * messages. */
int ema_pos_set_unit(ema_params *p, enum ema_pos_set set, double w, double u,
		     const char *origin);

#endif
