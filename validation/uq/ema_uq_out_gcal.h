/* ema_uq_out_gcal.h - the global calibration's run (ema_uq_gcal.c) and its
 * writers (ema_gcal_out.c); private to validation/uq/. */
#ifndef EMA_UQ_OUT_GCAL_H
#define EMA_UQ_OUT_GCAL_H

#include "ema_doc.h"
#include "ema_uq_study.h"

#include <jansson.h>

/* Run every target group (0, EMA_ECONFIG without the scan, or a failure
 * of the optimiser). */
int ema_uq_gcal_run(uq_study *s, uq_gcal *G);
json_t *ema_uq_gcal_json(const uq_study *s, const uq_gcal *G);
int ema_uq_gcal_figure(const uq_study *s, const uq_gcal *G, const char *dir);
void ema_uq_gcal_doc(const uq_study *s, const uq_gcal *G, ema_doc *d);

#endif
