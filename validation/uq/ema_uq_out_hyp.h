/* ema_uq_out_hyp.h - the model-form hypotheses' run and writers
 * (ema_hyp.c); private to validation/uq/. */
#ifndef EMA_UQ_OUT_HYP_H
#define EMA_UQ_OUT_HYP_H

#include "ema_doc.h"
#include "ema_uq_study.h"

#include <jansson.h>

/* The primary hypothesis from the study's scan, calibration and
 * propagation, then each alternative's.  0 or the first failure. */
int ema_uq_hypotheses(uq_study *s);
/* The V&V 20 verdict of every published FC row under each hypothesis
 * (after the study's rows are decided; ema_hyp.h states S and u_input). */
void ema_uq_hypotheses_vv20(uq_study *s);
void ema_uq_hypotheses_free(uq_study *s);
json_t *ema_uq_hypotheses_json(const uq_study *s);
void ema_uq_hypotheses_doc(const uq_study *s, ema_doc *d);

#endif
