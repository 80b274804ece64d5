/* ema_columns.h - the one table of channel and column names: the channels
 * in the order of q (MODEL_SPEC §1), and the columns of a state record
 * (samples.csv, the reference CSVs, `emaref compare` candidates): the
 * positions x_s .. theta_m, the velocities v_<channel>, the accelerations
 * a_<channel>.  Every writer and reader of those names uses these. */
#ifndef EMA_COLUMNS_H
#define EMA_COLUMNS_H

#include "ema_model.h"

/* The channel names with a prefix, in the order of q (the only place
 * they are spelled out): EMA_CHANNEL_LIST("v_") is "v_x_s", ... */
#define EMA_CHANNEL_LIST(prefix) \
	prefix "x_s", prefix "x_n", prefix "y_s", prefix "y_n", \
	prefix "z_s", prefix "z_n", prefix "theta_s", prefix "theta_m"

#define EMA_NCOLUMNS (3 * EMA_NDOF)	/* positions, velocities, accelerations */

/* Name of column i < EMA_NCOLUMNS (x_s .. theta_m, v_x_s .., a_x_s ..);
 * NULL out of range. */
const char *ema_column_name(int i);
/* Index of a column name, or -1. */
int ema_column_index(const char *name);
/* Index of a channel name ("x_s" .. "theta_m"), or -1 (also for NULL). */
int ema_channel_index(const char *name);

#endif
