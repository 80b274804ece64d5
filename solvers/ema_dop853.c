/* ema_dop853.c - the explicit Runge-Kutta pair of Dormand & Prince of
 * order 8 with the 5th- and 3rd-order error estimators, its continuous
 * extension of order 7 and the step-size control of Hairer's DOP853.
 *
 * References: P. J. Prince, J. R. Dormand, J. Comput. Appl. Math. 7 (1981)
 * 67-75; E. Hairer, S. P. Nørsett, G. Wanner, Solving Ordinary
 * Differential Equations I, 2nd ed., §II.5 ("DOP853", the error estimate
 * (5.11)'s combination of the 5th- and 3rd-order members) and §II.6 (the
 * dense output of order 7 with three extra stages); Hairer's code
 * DOP853.f (version of 2004), whose coefficients, controller constants
 * and CONTD8 layout are used here.
 *
 * The coefficients: the nodes c_i are exact rationals; most a_ij, b_i,
 * the error weights and the dense-output weights involve sqrt(6) (the
 * nodes c4, c5 = (6 -+ sqrt 6) / 30) and are written as the 30-digit
 * decimals published with DOP853, which round to the nearest double
 * (tests/test_dop853.c checks the row sums against the nodes and the
 * order conditions of the weights).
 *
 * The step (HNW I §II.5, eq. 5.11 and the DOP853 code):
 *   y1 = y0 + h sum b_i k_i                        (order 8, 12 stages)
 *   err5 = h sum (b_i - bh5_i) k_i,  err3 = h (sum b_i k_i - bhh1 k1
 *          - bhh2 k9 - bhh3 k12)
 *   err = |h| E5 / sqrt(n (E5 + 0.01 E3)),  E_q = sum_i (err_q,i / h sk_i)^2
 * which behaves like an estimate of order 8 for small h (E5 dominates
 * the denominator).  Departures from DOP853, all deliberate:
 *   - sk_i = atol_i + rtol max(|y0_i|, |y1_i|) with the per-component
 *     atol of ema_tol (DOP853's ITOL = 1 form);
 *   - the FSAL stage f(t + h, y1) and the three dense-output stages are
 *     evaluated by complete(), for every attempt the driver accepts
 *     (ema_step_accept), whether or not a sample falls in it: the driver
 *     samples nearly every step at the paper's 25.6 kHz anyway.  A
 *     rejected attempt costs 11 right-hand sides, as in DOP853 (before
 *     issue 14's last change step() made all 15 on every attempt);
 *   - no stiffness detection (the driver has no use for it).
 * Scaling: when every sk_i is halved (ema_run.c's augmented quadrature
 * system) and the number of components quadruples with error-free
 * components, err is unchanged bit for bit, as for rk45's RMS norm: E5
 * and E3 quadruple exactly, n (E5 + 0.01 E3) grows 16 times exactly.
 *
 * Step-size control (DOP853 defaults): h_new = h / fac, fac = err^(1/8) /
 * 0.9 clamped to [1/6, 1/0.333], no growth right after a rejection, no
 * PI term (beta = 0): ema_control_pi with those constants.
 *
 * FSAL: k13 = f(t + h, y1) is the first stage of the next step; reset()
 * (at every event) drops it.
 */
#include "ema_dop853.h"
#include "ema_control.h"
#include "ema_error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* nodes */
static const double c2 = 0.526001519587677318785587544488e-01,
		    c3 = 0.789002279381515978178381316732e-01,
		    c4 = 0.118350341907227396726757197510e+00,
		    c5 = 0.281649658092772603273242802490e+00,
		    c6 = 1.0 / 3, c7 = 1.0 / 4, c8 = 4.0 / 13, c9 = 127.0 / 195,
		    c10 = 3.0 / 5, c11 = 6.0 / 7, c14 = 1.0 / 10, c15 = 1.0 / 5,
		    c16 = 7.0 / 9;
/* the 12-stage formula */
static const double a21 = 5.26001519587677318785587544488e-2;
static const double a31 = 1.97250569845378994544595329183e-2,
		    a32 = 5.91751709536136983633785987549e-2;
static const double a41 = 2.95875854768068491816892993775e-2,
		    a43 = 8.87627564304205475450678981324e-2;
static const double a51 = 2.41365134159266685502369798665e-1,
		    a53 = -8.84549479328286085344864962717e-1,
		    a54 = 9.24834003261792003115737966543e-1;
static const double a61 = 1.0 / 27,
		    a64 = 1.70828608729473871279604482173e-1,
		    a65 = 1.25467687566822425016691814123e-1;
static const double a71 = 19.0 / 512,
		    a74 = 1.70252211019544039314978060272e-1,
		    a75 = 6.02165389804559606850219397283e-2,
		    a76 = -9.0 / 512;
static const double a81 = 3.70920001185047927108779319836e-2,
		    a84 = 1.70383925712239993810214054705e-1,
		    a85 = 1.07262030446373284651809199168e-1,
		    a86 = -1.53194377486244017527936158236e-2,
		    a87 = 8.27378916381402288758473766002e-3;
static const double a91 = 6.24110958716075717114429577812e-1,
		    a94 = -3.36089262944694129406857109825e0,
		    a95 = -8.68219346841726006818189891453e-1,
		    a96 = 2.75920996994467083049415600797e1,
		    a97 = 2.01540675504778934086186788979e1,
		    a98 = -4.34898841810699588477366255144e1;
static const double a101 = 4.77662536438264365890433908527e-1,
		    a104 = -2.48811461997166764192642586468e0,
		    a105 = -5.90290826836842996371446475743e-1,
		    a106 = 2.12300514481811942347288949897e1,
		    a107 = 1.52792336328824235832596922938e1,
		    a108 = -3.32882109689848629194453265587e1,
		    a109 = -2.03312017085086261358222928593e-2;
static const double a111 = -9.3714243008598732571704021658e-1,
		    a114 = 5.18637242884406370830023853209e0,
		    a115 = 1.09143734899672957818500254654e0,
		    a116 = -8.14978701074692612513997267357e0,
		    a117 = -1.85200656599969598641566180701e1,
		    a118 = 2.27394870993505042818970056734e1,
		    a119 = 2.49360555267965238987089396762e0,
		    a1110 = -3.0467644718982195003823669022e0;
static const double a121 = 2.27331014751653820792359768449e0,
		    a124 = -1.05344954667372501984066689879e1,
		    a125 = -2.00087205822486249909675718444e0,
		    a126 = -1.79589318631187989172765950534e1,
		    a127 = 2.79488845294199600508499808837e1,
		    a128 = -2.85899827713502369474065508674e0,
		    a129 = -8.87285693353062954433549289258e0,
		    a1210 = 1.23605671757943030647266201528e1,
		    a1211 = 6.43392746015763530355970484046e-1;
/* eighth-order weights (b2 .. b5 = 0) */
static const double b1 = 5.42937341165687622380535766363e-2,
		    b6 = 4.45031289275240888144113950566e0,
		    b7 = 1.89151789931450038304281599044e0,
		    b8 = -5.8012039600105847814672114227e0,
		    b9 = 3.1116436695781989440891606237e-1,
		    b10 = -1.52160949662516078556178806805e-1,
		    b11 = 2.01365400804030348374776537501e-1,
		    b12 = 4.47106157277725905176885569043e-2;
/* the third-order member: b - (bhh1 e1 + bhh2 e9 + bhh3 e12) */
static const double bhh1 = 31.0 / 127,
		    bhh2 = 0.733846688281611857341361741547e+00,
		    bhh3 = 3.0 / 136;
/* the fifth-order error weights */
static const double er1 = 0.1312004499419488073250102996e-01,
		    er6 = -0.1225156446376204440720569753e+01,
		    er7 = -0.4957589496572501915214079952e+00,
		    er8 = 0.1664377182454986536961530415e+01,
		    er9 = -0.3503288487499736816886487290e+00,
		    er10 = 0.3341791187130174790297318841e+00,
		    er11 = 0.8192320648511571246570742613e-01,
		    er12 = -0.2235530786388629525884427845e-01;
/* the three dense-output stages */
static const double a141 = 5.61675022830479523392909219681e-2,
		    a147 = 2.53500210216624811088794765333e-1,
		    a148 = -2.46239037470802489917441475441e-1,
		    a149 = -1.24191423263816360469010140626e-1,
		    a1410 = 1.5329179827876569731206322685e-1,
		    a1411 = 8.20105229563468988491666602057e-3,
		    a1412 = 7.56789766054569976138603589584e-3,
		    a1413 = -8.298e-3;
static const double a151 = 3.18346481635021405060768473261e-2,
		    a156 = 2.83009096723667755288322961402e-2,
		    a157 = 5.35419883074385676223797384372e-2,
		    a158 = -5.49237485713909884646569340306e-2,
		    a1511 = -1.08347328697249322858509316994e-4,
		    a1512 = 3.82571090835658412954920192323e-4,
		    a1513 = -3.40465008687404560802977114492e-4,
		    a1514 = 1.41312443674632500278074618366e-1;
static const double a161 = -4.28896301583791923408573538692e-1,
		    a166 = -4.69762141536116384314449447206e0,
		    a167 = 7.68342119606259904184240953878e0,
		    a168 = 4.06898981839711007970213554331e0,
		    a169 = 3.56727187455281109270669543021e-1,
		    a1613 = -1.39902416515901462129418009734e-3,
		    a1614 = 2.9475147891527723389556272149e0,
		    a1615 = -9.15095847217987001081870187138e0;
/* dense output: rows 4 .. 7 of CONTD8 over stages 1, 6 .. 16 */
static const double dd[4][12] = {
	{ -0.84289382761090128651353491142e+01, 0.56671495351937776962531783590e+00,
	  -0.30689499459498916912797304727e+01, 0.23846676565120698287728149680e+01,
	  0.21170345824450282767155149946e+01, -0.87139158377797299206789907490e+00,
	  0.22404374302607882758541771650e+01, 0.63157877876946881815570249290e+00,
	  -0.88990336451333310820698117400e-01, 0.18148505520854727256656404962e+02,
	  -0.91946323924783554000451984436e+01, -0.44360363875948939664310572000e+01 },
	{ 0.10427508642579134603413151009e+02, 0.24228349177525818288430175319e+03,
	  0.16520045171727028198505394887e+03, -0.37454675472269020279518312152e+03,
	  -0.22113666853125306036270938578e+02, 0.77334326684722638389603898808e+01,
	  -0.30674084731089398182061213626e+02, -0.93321305264302278729567221706e+01,
	  0.15697238121770843886131091075e+02, -0.31139403219565177677282850411e+02,
	  -0.93529243588444783865713862664e+01, 0.35816841486394083752465898540e+02 },
	{ 0.19985053242002433820987653617e+02, -0.38703730874935176555105901742e+03,
	  -0.18917813819516756882830838328e+03, 0.52780815920542364900561016686e+03,
	  -0.11573902539959630126141871134e+02, 0.68812326946963000169666922661e+01,
	  -0.10006050966910838403183860980e+01, 0.77771377980534432092869265740e+00,
	  -0.27782057523535084065932004339e+01, -0.60196695231264120758267380846e+02,
	  0.84320405506677161018159903784e+02, 0.11992291136182789328035130030e+02 },
	{ -0.25693933462703749003312586129e+02, -0.15418974869023643374053993627e+03,
	  -0.23152937917604549567536039109e+03, 0.35763911791061412378285349910e+03,
	  0.93405324183624310003907691704e+02, -0.37458323136451633156875139351e+02,
	  0.10409964950896230045147246184e+03, 0.29840293426660503123344363579e+02,
	  -0.43533456590011143754432175058e+02, 0.96324553959188282948394950600e+02,
	  -0.39177261675615439165231486172e+02, -0.14972683625798562581422125276e+03 },
};

/* DOP853's controller: SAFE, FAC1, FAC2, BETA */
#define DOP853_SAFE 0.9
#define DOP853_FAC1 0.333
#define DOP853_FAC2 6.0
#define DOP853_BETA 0.0
/* weight of the third-order estimate in the denominator of err */
#define DOP853_W3 0.01

enum { NK = 16 };	/* stages k1 .. k16 */

typedef struct dop853_state {
	size_t n;
	double *k[NK + 1];	/* k[1] .. k[16]; k[13] = f(t + h, y1) */
	double *yt;
	double *r[8];		/* dense output of the last accepted step */
	double *rt[8];		/* dense output of the last attempt */
	double t_old, h_old;	/* last accepted step */
	double t_try, h_try;
	const double *y_try, *y1_try;	/* the attempt's y and y1 (the caller's) */
	int dense_try;		/* rt[] holds the last attempt's output */
	int fsal;		/* k[1] holds f(t, y) of the next step */
	ema_control_pi ctl;
	double *block;
} dop853_state;

static void dop853_ctl_init(ema_control_pi *c)
{
	ema_control_pi_init(c, 7);
	c->safe = DOP853_SAFE;
	c->facmin = DOP853_FAC1;
	c->facmax = DOP853_FAC2;
	c->beta = DOP853_BETA;
	c->expo = 1.0 / 8.0 - 0.2 * DOP853_BETA;	/* DOP853's EXPO1 */
}

static int dop853_alloc(void **state, size_t n)
{
	const size_t nv = NK + 1 + 16;
	dop853_state *s = calloc(1, sizeof *s);

	if (!s || !(s->block = calloc(nv * n, sizeof(double)))) {
		free(s);
		return EMA_ERROR(EMA_ENOMEM, "dop853: cannot allocate %zu states", n);
	}
	s->n = n;
	for (size_t i = 1; i <= NK; i++)
		s->k[i] = s->block + (i - 1) * n;
	s->yt = s->block + NK * n;
	for (size_t i = 0; i < 8; i++) {
		s->r[i] = s->block + (NK + 1 + i) * n;
		s->rt[i] = s->block + (NK + 9 + i) * n;
	}
	dop853_ctl_init(&s->ctl);
	*state = s;
	return EMA_OK;
}

static void dop853_free(void *state)
{
	dop853_state *s = state;

	if (!s)
		return;
	free(s->block);
	free(s);
}

/* the three extra stages and the CONTD8 coefficients of an attempt that
 * will be accepted, into rt[] */
static int dense_stages(dop853_state *s, const ema_system *sys, double t,
			double h, const double *y, const double *y1,
			ema_stats *st)
{
	const size_t n = s->n;
	const size_t na = sys->n_passive < n ? n - sys->n_passive : n;
	double *const *k = s->k, *yt = s->yt;
	void *p = sys->params;
	int rc;

	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a141 * k[1][i] + a147 * k[7][i] + a148 * k[8][i] +
				    a149 * k[9][i] + a1410 * k[10][i] +
				    a1411 * k[11][i] + a1412 * k[12][i] +
				    a1413 * k[13][i]);
	if ((rc = sys->rhs(p, t + c14 * h, yt, k[14])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a151 * k[1][i] + a156 * k[6][i] + a157 * k[7][i] +
				    a158 * k[8][i] + a1511 * k[11][i] +
				    a1512 * k[12][i] + a1513 * k[13][i] +
				    a1514 * k[14][i]);
	if ((rc = sys->rhs(p, t + c15 * h, yt, k[15])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a161 * k[1][i] + a166 * k[6][i] + a167 * k[7][i] +
				    a168 * k[8][i] + a169 * k[9][i] +
				    a1613 * k[13][i] + a1614 * k[14][i] +
				    a1615 * k[15][i]);
	if ((rc = sys->rhs(p, t + c16 * h, yt, k[16])))
		return rc;
	st->rhs_evals += 3;
	for (size_t i = na; i < n; i++) {	/* passive: linear in the step */
		s->rt[0][i] = y[i];
		s->rt[1][i] = y1[i] - y[i];
		for (int j = 2; j < 8; j++)
			s->rt[j][i] = 0.0;
	}
	for (size_t i = 0; i < na; i++) {
		double ydiff = y1[i] - y[i], bspl = h * k[1][i] - ydiff;
		s->rt[0][i] = y[i];
		s->rt[1][i] = ydiff;
		s->rt[2][i] = bspl;
		s->rt[3][i] = ydiff - h * k[13][i] - bspl;
		for (int j = 0; j < 4; j++) {
			const double *d = dd[j];
			s->rt[4 + j][i] = h * (d[0] * k[1][i] + d[1] * k[6][i] +
				d[2] * k[7][i] + d[3] * k[8][i] + d[4] * k[9][i] +
				d[5] * k[10][i] + d[6] * k[11][i] + d[7] * k[12][i] +
				d[8] * k[13][i] + d[9] * k[14][i] + d[10] * k[15][i] +
				d[11] * k[16][i]);
		}
	}
	return EMA_OK;
}

static int dop853_step(void *state, const ema_system *sys, const ema_tol *tol,
		       double t, double h, const double *y, double *y1,
		       double *err, ema_stats *st)
{
	dop853_state *s = state;
	const size_t n = s->n;
	/* the stages' states: the passive components are read by no rhs */
	const size_t na = sys->n_passive < n ? n - sys->n_passive : n;
	double *const *k = s->k, *yt = s->yt;
	double e5 = 0.0, e3 = 0.0, deno;
	void *p = sys->params;
	int rc;

	s->dense_try = 0;
	if (!s->fsal) {
		if ((rc = sys->rhs(p, t, y, k[1])))
			return rc;
		st->rhs_evals++;
		s->fsal = 1;
	}
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * a21 * k[1][i];
	if ((rc = sys->rhs(p, t + c2 * h, yt, k[2])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a31 * k[1][i] + a32 * k[2][i]);
	if ((rc = sys->rhs(p, t + c3 * h, yt, k[3])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a41 * k[1][i] + a43 * k[3][i]);
	if ((rc = sys->rhs(p, t + c4 * h, yt, k[4])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a51 * k[1][i] + a53 * k[3][i] + a54 * k[4][i]);
	if ((rc = sys->rhs(p, t + c5 * h, yt, k[5])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a61 * k[1][i] + a64 * k[4][i] + a65 * k[5][i]);
	if ((rc = sys->rhs(p, t + c6 * h, yt, k[6])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a71 * k[1][i] + a74 * k[4][i] + a75 * k[5][i] +
				    a76 * k[6][i]);
	if ((rc = sys->rhs(p, t + c7 * h, yt, k[7])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a81 * k[1][i] + a84 * k[4][i] + a85 * k[5][i] +
				    a86 * k[6][i] + a87 * k[7][i]);
	if ((rc = sys->rhs(p, t + c8 * h, yt, k[8])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a91 * k[1][i] + a94 * k[4][i] + a95 * k[5][i] +
				    a96 * k[6][i] + a97 * k[7][i] + a98 * k[8][i]);
	if ((rc = sys->rhs(p, t + c9 * h, yt, k[9])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a101 * k[1][i] + a104 * k[4][i] + a105 * k[5][i] +
				    a106 * k[6][i] + a107 * k[7][i] + a108 * k[8][i] +
				    a109 * k[9][i]);
	if ((rc = sys->rhs(p, t + c10 * h, yt, k[10])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a111 * k[1][i] + a114 * k[4][i] + a115 * k[5][i] +
				    a116 * k[6][i] + a117 * k[7][i] + a118 * k[8][i] +
				    a119 * k[9][i] + a1110 * k[10][i]);
	if ((rc = sys->rhs(p, t + c11 * h, yt, k[11])))
		return rc;
	for (size_t i = 0; i < na; i++)
		yt[i] = y[i] + h * (a121 * k[1][i] + a124 * k[4][i] + a125 * k[5][i] +
				    a126 * k[6][i] + a127 * k[7][i] + a128 * k[8][i] +
				    a129 * k[9][i] + a1210 * k[10][i] +
				    a1211 * k[11][i]);
	/* c12 = 1: at t + h exactly */
	if ((rc = sys->rhs(p, t + h, yt, k[12])))
		return rc;
	st->rhs_evals += 11;
	for (size_t i = 0; i < n; i++) {
		double inc = b1 * k[1][i] + b6 * k[6][i] + b7 * k[7][i] +
			     b8 * k[8][i] + b9 * k[9][i] + b10 * k[10][i] +
			     b11 * k[11][i] + b12 * k[12][i];
		double q3 = inc - bhh1 * k[1][i] - bhh2 * k[9][i] - bhh3 * k[12][i];
		double q5 = er1 * k[1][i] + er6 * k[6][i] + er7 * k[7][i] +
			    er8 * k[8][i] + er9 * k[9][i] + er10 * k[10][i] +
			    er11 * k[11][i] + er12 * k[12][i];
		double sk;
		y1[i] = y[i] + h * inc;
		sk = tol->atol[i] + tol->rtol * fmax(fabs(y[i]), fabs(y1[i]));
		q3 /= sk;
		q5 /= sk;
		e3 += q3 * q3;
		e5 += q5 * q5;
	}
	deno = e5 + DOP853_W3 * e3;
	if (!(deno > 0.0))
		deno = 1.0;
	*err = fabs(h) * e5 / sqrt((double)n * deno);
	s->t_try = t;
	s->h_try = h;
	s->y_try = y;
	s->y1_try = y1;
	return EMA_OK;
}

/* The attempt will be accepted: its FSAL stage and dense output, ready
 * for accept(); y and y1 are still the caller's (ema_step_accept). */
static int dop853_complete(void *state, const ema_system *sys, ema_stats *st)
{
	dop853_state *s = state;
	const double t = s->t_try, h = s->h_try;
	int rc;

	if ((rc = sys->rhs(sys->params, t + h, s->y1_try, s->k[13])))
		return rc;
	st->rhs_evals++;
	if ((rc = dense_stages(s, sys, t, h, s->y_try, s->y1_try, st)))
		return rc;
	s->dense_try = 1;
	return EMA_OK;
}

static void dop853_accept(void *state)
{
	dop853_state *s = state;
	double *tmp[8];

	memcpy(tmp, s->r, sizeof tmp);
	memcpy(s->r, s->rt, sizeof tmp);
	memcpy(s->rt, tmp, sizeof tmp);
	s->t_old = s->t_try;
	s->h_old = s->h_try;
	/* FSAL: k13 = f(t + h, y1) starts the next step */
	memcpy(s->k[1], s->k[13], s->n * sizeof(double));
	s->fsal = s->dense_try;
	s->dense_try = 0;
}

static void dop853_dense(void *state, double t, double *y)
{
	dop853_state *s = state;
	const double th = (t - s->t_old) / s->h_old, th1 = 1.0 - th;
	double *const *r = s->r;

	/* CONTD8: the nested form of the order-7 polynomial */
	for (size_t i = 0; i < s->n; i++) {
		double c = r[4][i] + th * (r[5][i] + th1 * (r[6][i] + th * r[7][i]));
		y[i] = r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th *
			(r[3][i] + th1 * c)));
	}
}

static void dop853_reset(void *state)
{
	dop853_state *s = state;

	s->fsal = 0;
}

static double dop853_propose(void *state, double h, double err, int accepted)
{
	dop853_state *s = state;

	return ema_control_pi_propose(&s->ctl, h, err, accepted);
}

const ema_stepper_type ema_dop853_type = {
	.name = "dop853",
	.order = 8,
	.err_order = 7,
	.alloc = dop853_alloc,
	.step = dop853_step,
	.complete = dop853_complete,
	.accept = dop853_accept,
	.dense = dop853_dense,
	.reset = dop853_reset,
	.propose = dop853_propose,
	.free = dop853_free,
};
