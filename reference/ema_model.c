/* ema_model.c - the eight-DOF EMA ball-screw model of MODEL_SPEC.md in
 * double precision: ball kinematics with segments (§4), contact forces in
 * the cancellation-free form (§5), the spall release and impact (§6), the
 * equations of motion M q'' + C q' + K q = F with M factored once (§8) and
 * the static equilibrium (§9), in the co-moving frame of §1.
 *
 * Source: Yin et al., Actuators 2022, 11(8), 226 (Eqs. 13-33); every
 * departure from the printed equations is an erratum of MODEL_SPEC §12.
 *
 * The hot spot is the sum over the ~119 loaded balls.  It is written so
 * that gcc vectorises it: the ball angles phi_i = phi_en + i theta + psi(t)
 * are obtained by rotating precomputed sin/cos(phi_en + i theta) by psi,
 * powers are products and square roots, the one ball over the spall is
 * handled outside the vector loop, and the three force totals are an
 * OpenMP SIMD reduction (-fopenmp-simd; no threads).  The loop is compiled
 * for AVX2 and for the baseline ISA (target_clones); the two differ only in
 * the order of the reduction sums.
 */
#include "ema_model.h"
#include "ema_columns.h"
#include "ema_error.h"
#include "ema_scales.h"

#include <float.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const ema_channel_names[EMA_NDOF] = { EMA_CHANNEL_LIST("") };

/* Newton iteration limit for the equilibrium (§9). */
#define EMA_EQ_MAX_ITER 60
/* Residual targets of §9 relative to F_p and eta F_p. */
#define EMA_EQ_RESIDUAL 1.0e-12

struct ema_model {
	ema_params p;
	ema_derived d;
	ema_system sys;
	int nmax;		/* ball slots: M never exceeds it */
	double *S, *C;		/* sin, cos of phi_en + i theta */
	double Mmat[64];	/* Cholesky factor of M (GSL layout) */
	double Linv[EMA_NDOF];	/* 1 / L[i][i], so that solves multiply */
	double scale[EMA_NSTATE];	/* tolerance scales, set_scales() */
	double Cmat[64], Kmat[64];
	/* the nonzeros of C and K, row-compressed, for the right-hand side */
	int nz_row[2][EMA_NDOF + 1], nz_col[2][64];
	double nz_val[2][64];
	/* force constants */
	double sa, ca, sb, cb;	/* sin/cos alpha, beta */
	double ka, kr;		/* k_n sin a cos b, k_n cos a cos b */
	double lp_sa2;		/* 2 l_p sin alpha */
	double A0, B2;		/* l_p sin alpha, (l_p cos alpha)^2 */
	int literal;		/* E2 as printed: |x_n - x_s|, |y_n - y_s| */
	/* current segment */
	int by_time;
	ema_ballset bs;
	unsigned long ball_evals;
	size_t nswitch;		/* 2 + 2 nmax (ema_model_switches) */
	/* equilibrium residuals */
	double res_force, res_torque;
	/* the equilibrium of §9, solved once by set_scales() at create time
	 * (eq_ok) and handed out by ema_model_initial() */
	int eq_ok;
	double eq_q[EMA_NDOF], eq_force, eq_torque;
};

/* ---- ball forces (§5) ------------------------------------------------ */

/* Contact force of one ball for a deformation projection d (Eqs. 18, 24):
 * k (l_p/D) delta^(3/2), delta = delta_p + d cb (2 l_p sa + d cb)/(D + l_p)
 * (the cancellation-free form of D - l_p + delta_p), 0 when delta <= 0. */
static inline double contact(const ema_model *m, double k, double dd)
{
	const double e = dd * m->cb;
	const double A = m->A0 + e;
	const double D = sqrt(A * A + m->B2);
	const double lp = m->d.l_p;
	/* one division: 1/(D (D + l_p)) gives both l_p/D and 1/(D + l_p) */
	const double r = 1.0 / (D * (D + lp));
	double del = m->d.delta_p + e * (m->lp_sa2 + e) * (D * r);

	del = del > 0.0 ? del : 0.0;
	return k * lp * (D + lp) * r * del * sqrt(del);
}

double ema_model_delta(const ema_model *m, double dd)
{
	const double e = dd * m->cb;
	const double A = m->A0 + e;
	const double D = sqrt(A * A + m->B2);

	/* D - l_p + delta_p loses ~4 digits; (D^2 - l_p^2)/(D + l_p) does not */
	return m->d.delta_p + e * (m->lp_sa2 + e) / (D + m->d.l_p);
}

/* d/dd of contact(): k [-(l_p/D^2) D' delta^1.5 + (l_p/D) 1.5 delta^.5 D'],
 * D' = (l_p sa + d cb) cb / D, delta' = D'. */
static double contact_deriv(const ema_model *m, double k, double dd)
{
	const double e = dd * m->cb;
	const double A = m->A0 + e;
	const double D = sqrt(A * A + m->B2);
	const double lp = m->d.l_p;
	double del = m->d.delta_p + e * (m->lp_sa2 + e) / (D + lp);
	double Dp = A * m->cb / D;

	if (del <= 0.0)
		return 0.0;
	return k * lp / D * Dp * sqrt(del) * (1.5 - del / D);
}

/* Four partial sums, added element-wise (GCC's vector extension: the
 * same IEEE additions as four scalars, one instruction where the clone's
 * machine has one). */
typedef double v4d __attribute__((vector_size(32)));

/* Balls per inner loop (a multiple of 4: the lanes below). */
#define BALL_CHUNK 128

/* Sum over balls i in [i0, i1) with no spall release, in one fixed order
 * whatever the vector width.  Each ball's forces are computed in a loop
 * without reduction (the same IEEE arithmetic, -ffp-contract=off, in every
 * clone: the width changes the speed only); then ball j = i - i0 goes to
 * partial sum j mod 4 (the last (i1 - i0) mod 4 balls to partial sum 0),
 * and the total is (((0 + s0) + s1) + s2) + s3 -- the order of the
 * four-lane AVX2 reduction this replaced, so the results are those of
 * before bit for bit (scripts/check/check-unchanged.sh), now on every machine.
 * Measured (issue 14, Zen 5, `make bench`): 4 packed square roots and one
 * division per ball alone take 3.0 ns per ball with AVX2 and 1.6-1.8 ns
 * with AVX-512 ("floor"), so AVX2 alone could not reach 3.5 ns per ball
 * for the whole right-hand side.  The power-series form of
 * D = sqrt(l_p^2 + 2 l_p e sin alpha + e^2) (degree-8 polynomials in
 * x = D^2/l_p^2 - 1, exact to rounding for |x| <= 2^-6, |x| ~ 7e-4 here)
 * was slower: 6.3-6.9 ns per ball with AVX2. */
__attribute__((target_clones("avx512f", "avx2", "default")))
static void ball_sum(const ema_model *m, int i0, int i1, double cps,
		     double sps, double dx, double dy, double dz,
		     double *fx, double *fy, double *fz)
{
	const double sb = m->sb, cb = m->cb, ka = m->ka, kr = m->kr;
	const double A0 = m->A0, B2 = m->B2, lp = m->d.l_p,
		     dp = m->d.delta_p, lps = m->lp_sa2;
	double fa_b[BALL_CHUNK], fx_b[BALL_CHUNK], fy_b[BALL_CHUNK];
	v4d z = { 0.0, 0.0, 0.0, 0.0 }, x = z, y = z;
	const int n = i1 - i0;

	for (int c = 0; c < n; c += BALL_CHUNK) {
		const int k = n - c < BALL_CHUNK ? n - c : BALL_CHUNK;
		const double *S = m->S + i0 + c, *C = m->C + i0 + c;
		int j = 0;

#pragma omp simd
		for (int i = 0; i < k; i++) {
			const double sp = S[i] * cps + C[i] * sps;	/* sin phi */
			const double cp = C[i] * cps - S[i] * sps;	/* cos phi */
			const double u = dx * sp + dy * cp;		/* Eq. (21) */
			const double da = (u * sb + dz * cb) * cb;	/* Eq. (20) x cb */
			const double dr = (u * cb + dz * sb) * cb;	/* Eq. (25) x cb */
			const double Aa = A0 + da, Ar = A0 + dr;
			const double Da = sqrt(Aa * Aa + B2), Dr = sqrt(Ar * Ar + B2);
			/* one division for both contacts: 1/(Pa Pr) gives 1/Pa
			 * and 1/Pr, P = D (D + l_p) */
			const double Pa = Da * (Da + lp), Pr = Dr * (Dr + lp);
			const double rp = 1.0 / (Pa * Pr);
			const double ra = Pr * rp, rr = Pa * rp;
			double ea = dp + da * (lps + da) * (Da * ra);
			double er = dp + dr * (lps + dr) * (Dr * rr);
			ea = ea > 0.0 ? ea : 0.0;
			er = er > 0.0 ? er : 0.0;
			const double Fa = ka * lp * (Da + lp) * ra * ea * sqrt(ea);
			const double Fr = kr * lp * (Dr + lp) * rr * er * sqrt(er);
			fa_b[i] = Fa;
			fx_b[i] = Fr * sp;
			fy_b[i] = Fr * cp;
		}
		/* c is a multiple of 4: whole groups of four, then the rest
		 * into lane 0 */
		for (; j + 4 <= k; j += 4) {
			v4d a4, x4, y4;
			memcpy(&a4, fa_b + j, sizeof a4);
			memcpy(&x4, fx_b + j, sizeof x4);
			memcpy(&y4, fy_b + j, sizeof y4);
			z += a4;
			x += x4;
			y += y4;
		}
		for (; j < k; j++) {
			z[0] += fa_b[j];
			x[0] += fx_b[j];
			y[0] += fy_b[j];
		}
	}
	*fz = (((0.0 + z[0]) + z[1]) + z[2]) + z[3];
	*fx = (((0.0 + x[0]) + x[1]) + x[2]) + x[3];
	*fy = (((0.0 + y[0]) + y[1]) + y[2]) + y[3];
}

/* Spall release of §6 at distance xi from the centreline:
 * a^2/(d_b/2 + sqrt(d_b^2/4 - a^2)) = d_b/2 - sqrt(d_b^2/4 - a^2) without
 * cancellation, capped at h_f. */
static double spall_release(const ema_model *m, double xi)
{
	const double R = 0.5 * m->p.d_b;
	double a = 0.5 * m->p.l_f - fabs(xi);

	if (a <= 0.0)
		return 0.0;
	return fmin(a * a / (R + sqrt(R * R - a * a)), m->p.h_f);
}

static const ema_ballset *current_set(ema_model *m, double t, ema_ballset *tmp)
{
	if (!m->by_time)
		return &m->bs;
	ema_ballset_at(&m->d, m->p.fault, t, tmp);
	return tmp;
}

/* Relative displacements of Eq. (21): Delta x, Delta y (signed, or their
 * absolute values in the literal profile) and delta_z. */
static void relative(const ema_model *m, const double *q, double *dx,
		     double *dy, double *dz)
{
	*dx = q[EMA_XN] - q[EMA_XS];
	*dy = q[EMA_YN] - q[EMA_YS];
	if (m->literal) {	/* erratum E2 as printed */
		*dx = fabs(*dx);
		*dy = fabs(*dy);
	}
	*dz = q[EMA_ZN] - q[EMA_ZS] - m->d.eta * q[EMA_THS];
}

static void forces(ema_model *m, const ema_ballset *bs, double t,
		   const double *q, ema_forces *f)
{
	const double psi = m->d.omega_bs * (t - bs->t_ref);
	const double cps = cos(psi), sps = sin(psi);
	const int isp = bs->spall_ball;
	double dx, dy, dz, fx, fy, fz;

	relative(m, q, &dx, &dy, &dz);
	if (isp < 0) {
		ball_sum(m, 0, bs->M, cps, sps, dx, dy, dz, &fx, &fy, &fz);
	} else {
		double gx, gy, gz;
		ball_sum(m, 0, isp, cps, sps, dx, dy, dz, &fx, &fy, &fz);
		ball_sum(m, isp + 1, bs->M, cps, sps, dx, dy, dz, &gx, &gy, &gz);
		fx += gx; fy += gy; fz += gz;
		{	/* the ball over the spall, §6 */
			const double sp = m->S[isp] * cps + m->C[isp] * sps;
			const double cp = m->C[isp] * cps - m->S[isp] * sps;
			const double s = psi + isp * m->d.theta;
			const double df = spall_release(m, 0.5 * m->p.d_s *
							(s - m->d.s_f));
			const double u = dx * sp + dy * cp;
			const double Fa = contact(m, m->ka, u * m->sb + dz * m->cb - df);
			const double Fr = contact(m, m->kr, u * m->cb + dz * m->sb - df);
			fz += Fa;
			fx += Fr * sp;
			fy += Fr * cp;
		}
	}
	if (bs->impact) {	/* Eq. (28) along the contact normal */
		fz += m->d.F_f * m->sa;
		fx += m->d.F_f * m->ca * sin(m->p.phi_f);
		fy += m->d.F_f * m->ca * cos(m->p.phi_f);
	}
	m->ball_evals += (unsigned long)bs->M;
	f->F_nx = fx;
	f->F_ny = fy;
	f->F_nz = fz;
}

/* Right-hand side F of §8 (rows in the order of q). */
static void load_vector(const ema_model *m, const ema_forces *f, double *F)
{
	const ema_derived *d = &m->d;
	const double g = m->p.g;

	F[0] = d->F_sx0 - f->F_nx;
	F[1] = d->F_nx0 - f->F_nx;
	F[2] = (m->p.m_n + m->p.m_s) * g + d->F_sy0 - f->F_ny;
	F[3] = m->p.m_n * g + d->F_ny0 - f->F_ny;
	F[4] = d->F_sz0 - f->F_nz;
	F[5] = d->F_nz0 - f->F_nz;
	F[6] = d->T_s0 - d->eta * f->F_nz;	/* Eq. (32), erratum E5 */
	F[7] = d->T_m0;				/* T_m(t) = 0: constant torque */
}

/* r -= A x for the compressed matrix w (0: C, 1: K) */
static void sparse_sub(const ema_model *m, int w, const double *x, double *r)
{
	for (int i = 0; i < EMA_NDOF; i++) {
		double s = 0.0;
		for (int k = m->nz_row[w][i]; k < m->nz_row[w][i + 1]; k++)
			s += m->nz_val[w][k] * x[m->nz_col[w][k]];
		r[i] -= s;
	}
}

/* M of build_matrices() is block diagonal: (x_s, x_n), (y_s, y_n),
 * (z_s, z_n, theta_s), (theta_m).  Its Cholesky factor L has the same
 * blocks: below the diagonal only these entries can be nonzero. */
static int L_in_blocks(int i, int j)
{
	return (i == 1 && j == 0) || (i == 3 && j == 2) ||
	       (i == 5 && j == 4) || (i == 6 && (j == 4 || j == 5));
}

/* Solve M x = b in place with the Cholesky factor L (M = L L^T) that
 * gsl_linalg_cholesky_decomp1 left in the lower triangle: the two
 * triangular substitutions, within the blocks of L_in_blocks().  Each row
 * does what the full 8 x 8 substitution did, in the same order, minus the
 * products with the zeros outside the blocks (s - 0 x = s for finite
 * s and x, up to the sign of a zero s, which the outputs do not show:
 * scripts/check/check-unchanged.sh).  The full substitution was one dependent
 * chain through all 8 rows each way, about 50 ns per call on Zen 5
 * (issue 14, perf: 10 % of a dop853 run); the blocks are independent
 * chains of at most 3. */
static void solve_M(const ema_model *m, double *x)
{
	const double *L = m->Mmat, *r = m->Linv;
#define L_(i, j) L[(i) * 8 + (j)]
	/* forward: L y = b */
	x[0] = x[0] * r[0];
	x[1] = (x[1] - L_(1, 0) * x[0]) * r[1];
	x[2] = x[2] * r[2];
	x[3] = (x[3] - L_(3, 2) * x[2]) * r[3];
	x[4] = x[4] * r[4];
	x[5] = (x[5] - L_(5, 4) * x[4]) * r[5];
	x[6] = ((x[6] - L_(6, 4) * x[4]) - L_(6, 5) * x[5]) * r[6];
	x[7] = x[7] * r[7];
	/* backward: L^T x = y */
	x[7] = x[7] * r[7];
	x[6] = x[6] * r[6];
	x[5] = (x[5] - L_(6, 5) * x[6]) * r[5];
	x[4] = ((x[4] - L_(5, 4) * x[5]) - L_(6, 4) * x[6]) * r[4];
	x[3] = x[3] * r[3];
	x[2] = (x[2] - L_(3, 2) * x[3]) * r[2];
	x[1] = x[1] * r[1];
	x[0] = (x[0] - L_(1, 0) * x[1]) * r[0];
#undef L_
}

int ema_model_rhs(ema_model *m, double t, const double *y, double *dydt)
{
	ema_ballset tmp;
	const ema_ballset *bs = current_set(m, t, &tmp);
	ema_forces f;
	double r[EMA_NDOF];

	forces(m, bs, t, y, &f);
	load_vector(m, &f, r);
	sparse_sub(m, 0, y + EMA_NDOF, r);
	sparse_sub(m, 1, y, r);
	solve_M(m, r);
	memcpy(dydt, y + EMA_NDOF, EMA_NDOF * sizeof(double));
	memcpy(dydt + EMA_NDOF, r, EMA_NDOF * sizeof(double));
	return EMA_OK;
}

int ema_model_forces(ema_model *m, double t, const double *q, ema_forces *f)
{
	ema_ballset tmp;

	forces(m, current_set(m, t, &tmp), t, q, f);
	return EMA_OK;
}

/* d(F_nx, F_ny, F_nz)/d(Delta x, Delta y, delta_z), row-major 3 x 3. */
static void force_jacobian(ema_model *m, const ema_ballset *bs, double t,
			   const double *q, double *G)
{
	const double psi = m->d.omega_bs * (t - bs->t_ref);
	const double cps = cos(psi), sps = sin(psi);
	double dx, dy, dz, sx = 1.0, sy = 1.0;

	relative(m, q, &dx, &dy, &dz);
	if (m->literal) {	/* d|u|/du = sign(u) */
		sx = q[EMA_XN] - q[EMA_XS] < 0 ? -1.0 : 1.0;
		sy = q[EMA_YN] - q[EMA_YS] < 0 ? -1.0 : 1.0;
	}
	memset(G, 0, 9 * sizeof(double));
	for (int i = 0; i < bs->M; i++) {
		const double sp = m->S[i] * cps + m->C[i] * sps;
		const double cp = m->C[i] * cps - m->S[i] * sps;
		const double u = dx * sp + dy * cp;
		double df = 0.0;
		if (i == bs->spall_ball)
			df = spall_release(m, 0.5 * m->p.d_s *
					   (psi + i * m->d.theta - m->d.s_f));
		const double ga = contact_deriv(m, m->ka, u * m->sb + dz * m->cb - df);
		const double gr = contact_deriv(m, m->kr, u * m->cb + dz * m->sb - df);
		/* d(delta_a)/d(dx, dy, dz) = (sp sb, cp sb, cb); delta_r: (sp cb, cp cb, sb) */
		const double ua[3] = { sx * sp * m->sb, sy * cp * m->sb, m->cb };
		const double ur[3] = { sx * sp * m->cb, sy * cp * m->cb, m->sb };
		for (int k = 0; k < 3; k++) {
			G[0 * 3 + k] += gr * ur[k] * sp;
			G[1 * 3 + k] += gr * ur[k] * cp;
			G[2 * 3 + k] += ga * ua[k];
		}
	}
}

/* dF/dq of §8 (8 x 8, row-major) from the force Jacobian G. */
static void load_jacobian(const ema_model *m, const double *G, double *dF)
{
	/* d(dx, dy, dz)/dq */
	double R[3][8] = { { 0 } };

	R[0][EMA_XN] = 1; R[0][EMA_XS] = -1;
	R[1][EMA_YN] = 1; R[1][EMA_YS] = -1;
	R[2][EMA_ZN] = 1; R[2][EMA_ZS] = -1; R[2][EMA_THS] = -m->d.eta;
	for (int j = 0; j < 8; j++) {
		double fx = 0, fy = 0, fz = 0;
		for (int k = 0; k < 3; k++) {
			fx += G[0 * 3 + k] * R[k][j];
			fy += G[1 * 3 + k] * R[k][j];
			fz += G[2 * 3 + k] * R[k][j];
		}
		dF[0 * 8 + j] = -fx;
		dF[1 * 8 + j] = -fx;
		dF[2 * 8 + j] = -fy;
		dF[3 * 8 + j] = -fy;
		dF[4 * 8 + j] = -fz;
		dF[5 * 8 + j] = -fz;
		dF[6 * 8 + j] = -m->d.eta * fz;
		dF[7 * 8 + j] = 0.0;
	}
}

int ema_model_jacobian(ema_model *m, double t, const double *y, double *J)
{
	ema_ballset tmp;
	const ema_ballset *bs = current_set(m, t, &tmp);
	double G[9], dF[64], col[8];
	const int n = EMA_NSTATE;

	force_jacobian(m, bs, t, y, G);
	load_jacobian(m, G, dF);
	memset(J, 0, (size_t)n * n * sizeof(double));
	for (int i = 0; i < EMA_NDOF; i++)
		J[i * n + EMA_NDOF + i] = 1.0;
	for (int j = 0; j < EMA_NDOF; j++) {
		/* d a / d q_j = M^-1 (dF/dq_j - K e_j) */
		for (int i = 0; i < 8; i++)
			col[i] = dF[i * 8 + j] - m->Kmat[i * 8 + j];
		solve_M(m, col);
		for (int i = 0; i < 8; i++)
			J[(EMA_NDOF + i) * n + j] = col[i];
		/* d a / d v_j = -M^-1 C e_j */
		for (int i = 0; i < 8; i++)
			col[i] = -m->Cmat[i * 8 + j];
		solve_M(m, col);
		for (int i = 0; i < 8; i++)
			J[(EMA_NDOF + i) * n + EMA_NDOF + j] = col[i];
	}
	return EMA_OK;
}

/* ---- segments, events, range ------------------------------------------ */

int ema_model_segment(ema_model *m, double t0, double t1)
{
	if (isnan(t0) || isnan(t1)) {
		m->by_time = 1;
		return EMA_OK;
	}
	m->by_time = 0;
	ema_ballset_at(&m->d, m->p.fault, 0.5 * (t0 + t1), &m->bs);
	if (m->bs.M > m->nmax)
		return EMA_ERROR(EMA_ECONFIG, "%d loaded balls exceed the %d slots",
				 m->bs.M, m->nmax);
	return EMA_OK;
}

int ema_model_check(ema_model *m, double t, const double *y)
{
	const double lim = m->d.clearance;
	const double v[3] = {
		y[EMA_XN] - y[EMA_XS], y[EMA_YN] - y[EMA_YS],
		y[EMA_ZN] - y[EMA_ZS] - m->d.eta * y[EMA_THS]
	};
	static const char *const name[3] = {
		"|x_n - x_s|", "|y_n - y_s|", "|delta_z|"
	};

	for (int i = 0; i < 3; i++)
		if (!(fabs(v[i]) <= lim))
			return EMA_ERROR(EMA_EDIVERGE,
				"at t = %.9g s the relative displacement %s = %.6g m "
				"exceeds the clearance (f_s + f_n - 1) d_b = %.6g m: "
				"the state left the physical range (MODEL_SPEC §12)%s",
				t, name[i], fabs(v[i]), lim,
				m->literal ? "; erratum E2 is as printed (profile "
				"literal), whose |x_n - x_s|, |y_n - y_s| make the "
				"radial ball forces push the nut further away" : "");
	return EMA_OK;
}

static int sys_rhs(void *p, double t, const double *y, double *f)
{
	return ema_model_rhs(p, t, y, f);
}

static int sys_jac(void *p, double t, const double *y, double *J)
{
	return ema_model_jacobian(p, t, y, J);
}

static int sys_segment(void *p, double t0, double t1)
{
	return ema_model_segment(p, t0, t1);
}

static double sys_next_event(void *p, double t)
{
	ema_model *m = p;

	return ema_event_next(&m->d, m->p.fault, t, NULL);
}

static int sys_check(void *p, double t, const double *y)
{
	return ema_model_check(p, t, y);
}

size_t ema_model_nswitch(const ema_model *m)
{
	return m->nswitch;
}

int ema_model_switches(ema_model *m, double t, const double *y, double *g)
{
	ema_ballset tmp;
	const ema_ballset *bs = current_set(m, t, &tmp);
	const int isp = bs->spall_ball;
	const double psi = m->d.omega_bs * (t - bs->t_ref);
	const double cps = cos(psi), sps = sin(psi);
	double dx, dy, dz, r, ba, br;
	int all;

	for (size_t k = 0; k < m->nswitch; k++)
		g[k] = m->d.delta_p;
	relative(m, y, &dx, &dy, &dz);
	/* every ball in contact for sure: |u| <= r bounds each ball's
	 * projections, |delta_a| <= ba = r sb + |dz| cb and |delta_r| <= br =
	 * r cb + |dz| sb, and delta(d) grows with d while d cb > -l_p sin
	 * alpha (D(d) is smallest there); so with both bounds in that range
	 * and delta(-ba), delta(-br) > 0, delta_p has every ball's sign and
	 * the ball loop is not needed (the paper case at every step end) */
	r = hypot(dx, dy);
	ba = r * m->sb + fabs(dz) * m->cb;
	br = r * m->cb + fabs(dz) * m->sb;
	all = !(ba * m->cb < m->A0 && br * m->cb < m->A0 &&
		ema_model_delta(m, -ba) > 0 && ema_model_delta(m, -br) > 0);
	if (isp < 0 && !all)
		return EMA_OK;
	/* the deformations exactly as forces() forms them: the spall ball in
	 * g[0], g[1], ball i in g[2 + 2i], g[3 + 2i] */
	for (int i = 0; i < bs->M; i++) {
		const size_t k = i == isp ? 0 : 2 + 2 * (size_t)i;
		double sp, cp, u, df = 0;

		if (i != isp && !all)
			continue;
		sp = m->S[i] * cps + m->C[i] * sps;
		cp = m->C[i] * cps - m->S[i] * sps;
		if (i == isp)
			df = spall_release(m, 0.5 * m->p.d_s * (psi + i * m->d.theta - m->d.s_f));
		u = dx * sp + dy * cp;
		g[k] = ema_model_delta(m, u * m->sb + dz * m->cb - df);
		g[k + 1] = ema_model_delta(m, u * m->cb + dz * m->sb - df);
	}
	return EMA_OK;
}

static int sys_switches(void *p, double t, const double *y, double *g)
{
	return ema_model_switches(p, t, y, g);
}

/* ---- construction ---------------------------------------------------- */

/* M, C, K of §8 in the order of q. */
static void build_matrices(ema_model *m)
{
	const ema_params *p = &m->p;
	const ema_derived *d = &m->d;
	const double mn = p->m_n, ms = p->m_s, eta = d->eta;
	const double cn = d->c_n, cb = d->c_b, cc = d->c_c;
	double *M = m->Mmat, *C = m->Cmat, *K = m->Kmat;

	memset(M, 0, 64 * sizeof(double));
	memset(C, 0, 64 * sizeof(double));
	memset(K, 0, 64 * sizeof(double));
#define E(A, i, j) A[(i) * 8 + (j)]
	for (int b = 0; b < 4; b += 2) {	/* x-block and y-block */
		E(M, b, b) = mn + ms; E(M, b, b + 1) = -mn;
		E(M, b + 1, b) = -mn; E(M, b + 1, b + 1) = mn;
		E(C, b, b) = 2 * cb + cn; E(C, b, b + 1) = -cn;
		E(C, b + 1, b) = -cn; E(C, b + 1, b + 1) = cn;
		E(K, b, b) = 2 * p->k_b;
	}
	/* z/theta block (z_s, z_n, theta_s, theta_m) = indices 4..7 */
	E(M, 4, 4) = mn + ms; E(M, 4, 5) = -mn; E(M, 4, 6) = eta * mn;
	E(M, 5, 4) = -mn; E(M, 5, 5) = mn; E(M, 5, 6) = -eta * mn;
	E(M, 6, 4) = eta * mn; E(M, 6, 5) = -eta * mn;
	E(M, 6, 6) = eta * eta * mn + d->J_s;
	E(M, 7, 7) = p->J_m;
	E(C, 4, 4) = cb + cn; E(C, 4, 5) = -cn; E(C, 4, 6) = eta * cn;
	E(C, 5, 4) = -cn; E(C, 5, 5) = cn; E(C, 5, 6) = -eta * cn;
	E(C, 6, 4) = eta * cn; E(C, 6, 5) = -eta * cn;
	E(C, 6, 6) = eta * eta * cn + cc; E(C, 6, 7) = -cc;
	E(C, 7, 6) = -cc; E(C, 7, 7) = cc;
	E(K, 4, 4) = p->k_b;
	E(K, 6, 6) = p->k_c; E(K, 6, 7) = -p->k_c;
	E(K, 7, 6) = -p->k_c; E(K, 7, 7) = p->k_c;
#undef E
	for (int w = 0; w < 2; w++) {
		const double *A = w ? K : C;
		int k = 0;
		for (int i = 0; i < 8; i++) {
			m->nz_row[w][i] = k;
			for (int j = 0; j < 8; j++)
				if (A[i * 8 + j] != 0.0) {
					m->nz_col[w][k] = j;
					m->nz_val[w][k++] = A[i * 8 + j];
				}
		}
		m->nz_row[w][8] = k;
	}
}

static void set_scales(ema_model *m);

static int model_init(ema_model **out, ema_model *m);

int ema_model_create(ema_model **out, const ema_params *p)
{
	ema_model *m = calloc(1, sizeof *m);
	int rc;

	*out = NULL;
	if (!m)
		return EMA_ERROR(EMA_ENOMEM, "cannot allocate the model");
	m->p = *p;
	if ((rc = ema_params_derive(&m->p, &m->d))) {
		free(m);
		return rc;
	}
	return model_init(out, m);
}

int ema_model_create_derived(ema_model **out, const ema_params *p,
			     const ema_derived *d)
{
	ema_model *m = calloc(1, sizeof *m);

	*out = NULL;
	if (!m)
		return EMA_ERROR(EMA_ENOMEM, "cannot allocate the model");
	m->p = *p;
	m->d = *d;
	return model_init(out, m);
}

/* Everything of ema_model_create() after the derivation; frees m on
 * failure. */
static int model_init(ema_model **out, ema_model *m)
{
	const ema_params *p = &m->p;
	int rc;

	m->nmax = (int)ceil(m->d.loaded_arc / m->d.theta) + 2;
	m->S = malloc((size_t)m->nmax * sizeof(double));
	m->C = malloc((size_t)m->nmax * sizeof(double));
	if (!m->S || !m->C) {
		rc = EMA_ERROR(EMA_ENOMEM, "cannot allocate %d ball slots", m->nmax);
		ema_model_free(m);
		return rc;
	}
	for (int i = 0; i < m->nmax; i++) {
		m->S[i] = sin(m->d.phi_en + i * m->d.theta);
		m->C[i] = cos(m->d.phi_en + i * m->d.theta);
	}
	m->sa = sin(p->alpha);
	m->ca = cos(p->alpha);
	m->sb = sin(p->beta);
	m->cb = cos(p->beta);
	m->ka = m->d.k_n * m->sa * m->cb;
	m->kr = m->d.k_n * m->ca * m->cb;
	m->lp_sa2 = 2.0 * m->d.l_p * m->sa;
	m->A0 = m->d.l_p * m->sa;
	m->B2 = (m->d.l_p * m->ca) * (m->d.l_p * m->ca);
	m->literal = !m->p.errata.E2;
	build_matrices(m);
	{
		gsl_matrix_view Mv = gsl_matrix_view_array(m->Mmat, 8, 8);
		gsl_error_handler_t *old = gsl_set_error_handler_off();
		int st = gsl_linalg_cholesky_decomp1(&Mv.matrix);
		gsl_set_error_handler(old);
		for (int i = 0; !st && i < EMA_NDOF; i++)
			m->Linv[i] = 1.0 / m->Mmat[i * 8 + i];
		if (st) {
			ema_model_free(m);
			return EMA_ERROR(EMA_ECONFIG, "the mass matrix of §8 is not "
					 "positive definite (check the masses and inertias)");
		}
		/* solve_M() works within the blocks: a coupling outside them
		 * would be a change of build_matrices(), not of the input */
		for (int i = 0; i < EMA_NDOF; i++)
			for (int j = 0; j < i; j++)
				if (m->Mmat[i * 8 + j] != 0.0 && !L_in_blocks(i, j)) {
					ema_model_free(m);
					return EMA_ERROR(EMA_ECONFIG, "internal: the mass "
							 "matrix couples (%d, %d), outside the "
							 "blocks solve_M() assumes", i, j);
				}
	}
	m->sys = (ema_system){
		.dim = EMA_NSTATE, .params = m, .rhs = sys_rhs, .jac = sys_jac,
		.segment = sys_segment, .next_event = sys_next_event,
		.check = sys_check, .nswitch = 2 + 2 * (size_t)m->nmax,
		.switches = sys_switches,
	};
	m->nswitch = m->sys.nswitch;
	rc = ema_model_segment(m, 0.0, ema_event_next(&m->d, m->p.fault, 0.0, NULL));
	if (rc) {
		ema_model_free(m);
		return rc;
	}
	set_scales(m);
	*out = m;
	return EMA_OK;
}

void ema_model_free(ema_model *m)
{
	if (!m)
		return;
	free(m->S);
	free(m->C);
	free(m);
}

const ema_params *ema_model_params(const ema_model *m) { return &m->p; }
const ema_derived *ema_model_derived(const ema_model *m) { return &m->d; }
const ema_system *ema_model_system(ema_model *m) { return &m->sys; }
unsigned long ema_model_ball_evals(const ema_model *m) { return m->ball_evals; }

/* ---- initial state (§9) ---------------------------------------------- */

/* Residual rows 0-6 of K q - F(q) at q' = 0 and the force-row and
 * torque-row max norms. */
static void eq_residual(ema_model *m, const double *q, double *res,
			double *rf, double *rt)
{
	ema_forces f;
	double F[8];

	forces(m, &m->bs, 0.0, q, &f);
	load_vector(m, &f, F);
	for (int i = 0; i < 8; i++) {
		double s = 0.0;
		for (int j = 0; j < 8; j++)
			s += m->Kmat[i * 8 + j] * q[j];
		res[i] = s - F[i];
	}
	*rf = 0.0;
	for (int i = 0; i < 6; i++)
		*rf = fmax(*rf, fabs(res[i]));
	*rt = fabs(res[6]);
}

static int equilibrium(ema_model *m, double *q)
{
	const double tf = EMA_EQ_RESIDUAL * m->p.F_p;
	const double tt = EMA_EQ_RESIDUAL * m->d.eta * m->p.F_p;
	double res[8], rf, rt;
	gsl_matrix *A = gsl_matrix_alloc(7, 7);
	gsl_permutation *perm = gsl_permutation_alloc(7);
	gsl_vector *b = gsl_vector_alloc(7), *dq = gsl_vector_alloc(7);
	int rc = EMA_ENOCONV, it;

	if (!A || !perm || !b || !dq) {
		rc = EMA_ERROR(EMA_ENOMEM, "equilibrium: out of memory");
		goto out;
	}
	memset(q, 0, 8 * sizeof(double));
	eq_residual(m, q, res, &rf, &rt);
	for (it = 0; it < EMA_EQ_MAX_ITER; it++) {
		double G[9], dF[64], lam = 1.0, qn[8], rn[8], rfn, rtn;
		int sgn;

		if (rf <= tf && rt <= tt) {
			rc = EMA_OK;
			break;
		}
		force_jacobian(m, &m->bs, 0.0, q, G);
		load_jacobian(m, G, dF);
		for (int i = 0; i < 7; i++) {
			for (int j = 0; j < 7; j++)
				gsl_matrix_set(A, i, j, m->Kmat[i * 8 + j] - dF[i * 8 + j]);
			gsl_vector_set(b, i, -res[i]);
		}
		if (gsl_linalg_LU_decomp(A, perm, &sgn) ||
		    gsl_linalg_LU_solve(A, perm, b, dq))
			break;
		/* damped Newton: halve until the residual falls */
		for (int k = 0; k < 30; k++, lam *= 0.5) {
			memcpy(qn, q, sizeof qn);
			for (int i = 0; i < 7; i++)
				qn[i] += lam * gsl_vector_get(dq, i);
			eq_residual(m, qn, rn, &rfn, &rtn);
			if (rfn / m->p.F_p + rtn / (m->d.eta * m->p.F_p) <
			    rf / m->p.F_p + rt / (m->d.eta * m->p.F_p) || k == 29)
				break;
		}
		memcpy(q, qn, sizeof qn);
		memcpy(res, rn, sizeof res);
		rf = rfn;
		rt = rtn;
	}
	m->res_force = rf;
	m->res_torque = rt;
	if (rc == EMA_ENOCONV)
		rc = EMA_ERROR(EMA_ENOCONV, "the static equilibrium of §9 was not "
			       "found: residual %.3g N (force rows), %.3g N m (torque "
			       "row) after %d Newton iterations", rf, rt, it);
out:
	gsl_matrix_free(A);
	gsl_permutation_free(perm);
	gsl_vector_free(b);
	gsl_vector_free(dq);
	return rc;
}

int ema_model_initial(ema_model *m, double *y0)
{
	int rc;

	memset(y0, 0, EMA_NSTATE * sizeof(double));
	m->res_force = m->res_torque = 0.0;
	rc = ema_model_segment(m, 0.0, ema_event_next(&m->d, m->p.fault, 0.0, NULL));
	if (rc || m->p.initial == EMA_INITIAL_REST)
		return rc;
	if (!m->eq_ok)		/* solve again for its error message */
		return equilibrium(m, y0);
	/* the segment is that of set_scales(): its equilibrium, not solved twice */
	memcpy(y0, m->eq_q, sizeof m->eq_q);
	m->res_force = m->eq_force;
	m->res_torque = m->eq_torque;
	return EMA_OK;
}

void ema_model_residual(const ema_model *m, double *force, double *torque)
{
	*force = m->res_force;
	*torque = m->res_torque;
}

void ema_model_absolute(const ema_model *m, double t, const double *y,
			double *q, double *v)
{
	const double w = m->d.omega_s;

	memcpy(q, y, EMA_NDOF * sizeof(double));
	memcpy(v, y + EMA_NDOF, EMA_NDOF * sizeof(double));
	q[EMA_ZN] += m->d.eta * w * t;
	q[EMA_THS] += w * t;
	q[EMA_THM] += w * t;
	v[EMA_ZN] += m->d.eta * w;
	v[EMA_THS] += w;
	v[EMA_THM] += w;
}

void ema_model_scales(const ema_model *m, double *scale)
{
	memcpy(scale, m->scale, sizeof m->scale);
}

/* The tolerance scales (ema_model_scales): each coordinate on its own
 * physical magnitude, so that one rtol means the same relative accuracy
 * in every channel.  A translation is scaled by its static deflection in
 * the equilibrium of §9 (y: gravity and preload, z: preload, about
 * 3e-7 m), but never below the displacement jump that one ball entering
 * or leaving causes, F_p/(N k_lin) (6.6e-10 m): that jump is what drives
 * the x motion, whose static deflection is nearly zero.  The angles share
 * one scale, the torsion of the coupling in equilibrium (eta F_p/k_c,
 * 4e-6 rad), floored likewise by jump/eta.  Velocities are scaled by those
 * times the contact frequency sqrt(k_lin/m_n).  Measured (issue 2): the
 * former uniform scale delta_p (angles delta_p/eta) left the x and theta_m
 * accelerations 3e-6 of their RMS off at rtol 1e-10 against the MPFR
 * reference, while these give 1.4e-7 at the price of about twice the
 * steps at equal rtol.  When the equilibrium cannot be formed (an
 * initial state at rest with unbalanced torques), delta_p is used.
 * The rule itself is ema_tol_scales() (ema_scales.h), shared with the
 * MPFR model. */
static void set_scales(ema_model *m)
{
	double q[EMA_NSTATE] = { 0 };
	int ok = equilibrium(m, q) == EMA_OK;

	ema_error_clear();
	m->eq_ok = ok;
	if (ok) {	/* kept for ema_model_initial() */
		memcpy(m->eq_q, q, sizeof m->eq_q);
		m->eq_force = m->res_force;
		m->eq_torque = m->res_torque;
	}
	ema_tol_scales(&m->p, &m->d, ok ? q : NULL, m->scale);
	m->res_force = m->res_torque = 0.0;
}
