/* ema_uq_out_scan.h - the writers of the scan and of the structural
 * identities (ema_scan_out.c); private to validation/uq/. */
#ifndef EMA_UQ_OUT_SCAN_H
#define EMA_UQ_OUT_SCAN_H

#include "ema_doc.h"
#include "ema_uq_study.h"

#include <jansson.h>

/* Why FC y_s = FC y_n and FC z_s = z_n = theta_s = theta_m with exact
 * harmonics (uq.json identities.reason and the report's paragraph). */
#define EMA_UQ_IDENTITY_REASON \
	"In the model each direction is driven by one ball-force resultant: the lateral " \
	"motions y_s (screw) and y_n (nut) respond to the same total ball force F_ny, and " \
	"the axial and torsional motions z_s, z_n, theta_s, theta_m to the same axial " \
	"resultant F_nz (the torque is F_nz times the lead's lever).  The structure between " \
	"that force and each sensor is the same linear system in the normal and the faulty " \
	"case, and both cases run at the same ball-pass frequency, so at each harmonic h f_b " \
	"the faulty-to-normal amplitude ratio P_f/P_n is the ratio of the force's harmonics " \
	"and does not depend on the channel.  FC (Eq. 34) is a sum of such ratios, so it is " \
	"one number per direction: FC y_s = FC y_n, and FC z_s = FC z_n = FC theta_s = " \
	"FC theta_m, to the residual printed above.  The identity holds for the exact " \
	"harmonics (Fourier integrals over a period) only: an FFT peak of a finite record " \
	"adds leakage from neighbouring lines whose weights differ per channel, so FFT-based " \
	"values of the same quantities differ; a verdict may cite the identity only where " \
	"the exact value decides.  Consequently two published values of one direction (the " \
	"paper's FC y_s and FC y_n, the rig's y_s and y_n) cannot both be matched unless they " \
	"are equal."

json_t *ema_uq_scan_json(const uq_study *s);
json_t *ema_uq_identities_json(const uq_study *s);
int ema_uq_scan_figures(const uq_study *s, const char *dir);
void ema_uq_scan_doc(const uq_study *s, ema_doc *d);
void ema_uq_identities_doc(const uq_study *s, ema_doc *d);

#endif
