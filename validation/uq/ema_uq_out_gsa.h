/* ema_uq_out_gsa.h - the Morris screening's and the global
 * identifiability's parts of uq.json, uq.md and uq.html (ema_uq_sobol.c,
 * ema_uq_ident.c); private to validation/uq/. */
#ifndef EMA_UQ_OUT_GSA_H
#define EMA_UQ_OUT_GSA_H

#include "ema_doc.h"
#include "ema_uq_study.h"

#include <jansson.h>

json_t *ema_uq_screening_json(const uq_study *s);
void ema_uq_screening_doc(const uq_study *s, ema_doc *d);
json_t *ema_uq_ident_json(const uq_study *s);
void ema_uq_ident_doc(const uq_study *s, ema_doc *d);

#endif
