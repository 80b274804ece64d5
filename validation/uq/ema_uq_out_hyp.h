/* ema_uq_out_hyp.h - the model-form hypotheses' run and writers
 * (ema_hyp.c); private to validation/uq/. */
#ifndef EMA_UQ_OUT_HYP_H
#define EMA_UQ_OUT_HYP_H

#include "ema_doc.h"
#include "ema_uq_study.h"

#include <jansson.h>

/* The primary hypothesis from the study's scan and calibration, then each
 * alternative's scan and calibration.  0 or the first failure. */
int ema_uq_hypotheses(uq_study *s);
void ema_uq_hypotheses_free(uq_study *s);
json_t *ema_uq_hypotheses_json(const uq_study *s);
void ema_uq_hypotheses_doc(const uq_study *s, ema_doc *d);

#endif
