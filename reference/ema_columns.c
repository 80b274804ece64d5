/* ema_columns.c - channel and column names (ema_columns.h). */
#include "ema_columns.h"

#include <string.h>

static const char *const columns[EMA_NCOLUMNS] = {
	EMA_CHANNEL_LIST(""), EMA_CHANNEL_LIST("v_"), EMA_CHANNEL_LIST("a_")
};

const char *ema_column_name(int i)
{
	return i >= 0 && i < EMA_NCOLUMNS ? columns[i] : NULL;
}

int ema_column_index(const char *name)
{
	for (int i = 0; name && i < EMA_NCOLUMNS; i++)
		if (!strcmp(name, columns[i]))
			return i;
	return -1;
}

int ema_channel_index(const char *name)
{
	int i = ema_column_index(name);

	return i < EMA_NDOF ? i : -1;
}
