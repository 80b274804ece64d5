/* ema_conf_suite.c - a suite folder (ema_conformance.h): DIR/cases/<id>.json,
 * DIR/refs/<id>/{reference.json, samples.csv}, and DIR/manifest.json
 * (schema emaref-suite-manifest/1): per case its files with their SHA-256
 * (FIPS 180-4, computed here: no crypto library is a dependency), the
 * revision and command that made the reference, the agreeing digits per
 * quantity and the wall time.  Cases are listed normal first, then faulty
 * (each after its companion), then those expected to diverge, so that a
 * candidate run in manifest order has every companion's outputs first. */
#include "ema_conformance.h"

#include "ema_error.h"
#include "ema_file.h"
#include "ema_io.h"
#include "ema_json.h"
#include "ema_results.h"

#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PATHN 4096

/* ---- SHA-256 (FIPS 180-4 §6.2) -------------------------------------- */

static const uint32_t K256[64] = {
	0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
	0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
	0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
	0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
	0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
	0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
	0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
	0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
	0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
	0xc67178f2 };

#define ROR(x, n) (((x) >> (n)) | ((x) << (32 - (n))))

static void sha_block(uint32_t h[8], const unsigned char *p)
{
	uint32_t w[64], a, b, c, d, e, f, g, k;

	for (int i = 0; i < 16; i++)
		w[i] = (uint32_t)p[4 * i] << 24 | (uint32_t)p[4 * i + 1] << 16 |
		       (uint32_t)p[4 * i + 2] << 8 | p[4 * i + 3];
	for (int i = 16; i < 64; i++) {
		uint32_t s0 = ROR(w[i - 15], 7) ^ ROR(w[i - 15], 18) ^ (w[i - 15] >> 3);
		uint32_t s1 = ROR(w[i - 2], 17) ^ ROR(w[i - 2], 19) ^ (w[i - 2] >> 10);
		w[i] = w[i - 16] + s0 + w[i - 7] + s1;
	}
	a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], k = h[7];
	for (int i = 0; i < 64; i++) {
		uint32_t t1 = k + (ROR(e, 6) ^ ROR(e, 11) ^ ROR(e, 25)) + ((e & f) ^ (~e & g)) +
			      K256[i] + w[i];
		uint32_t t2 = (ROR(a, 2) ^ ROR(a, 13) ^ ROR(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
		k = g, g = f, f = e, e = d + t1, d = c, c = b, b = a, a = t1 + t2;
	}
	h[0] += a, h[1] += b, h[2] += c, h[3] += d, h[4] += e, h[5] += f, h[6] += g, h[7] += k;
}

/* hex digest of n bytes at p into out[65] */
static void sha256_hex(const unsigned char *p, size_t n, char out[65])
{
	uint32_t h[8] = { 0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c,
			  0x1f83d9ab, 0x5be0cd19 };
	unsigned char tail[128] = { 0 };
	size_t full = n / 64 * 64, r = n - full, tl;
	uint64_t bits = (uint64_t)n * 8;

	for (size_t i = 0; i < full; i += 64)
		sha_block(h, p + i);
	memcpy(tail, p + full, r);
	tail[r] = 0x80;
	tl = r + 1 + 8 <= 64 ? 64 : 128;
	for (int i = 0; i < 8; i++)
		tail[tl - 1 - i] = (unsigned char)(bits >> (8 * i));
	for (size_t i = 0; i < tl; i += 64)
		sha_block(h, tail + i);
	for (int i = 0; i < 8; i++)
		snprintf(out + 8 * i, 9, "%08x", (unsigned)h[i]);
}

static int file_sha256(const char *path, char out[65])
{
	char *buf = NULL;
	size_t n = 0;
	int rc = ema_file_read(path, EMA_FILE_MAX_BYTES, "text", NULL, &buf, &n);
	if (rc)
		return rc;
	sha256_hex((const unsigned char *)buf, n, out);
	free(buf);
	return 0;
}

/* ---- the cases of a suite ------------------------------------------- */

typedef struct case_ent {
	char id[64], companion[64], file[PATHN + 320];
	int rank;	/* 0 normal, 1 faulty, 2 diverges */
} case_ent;

static int ent_cmp(const void *a, const void *b)
{
	const case_ent *x = a, *y = b;
	return x->rank != y->rank ? x->rank - y->rank : strcmp(x->id, y->id);
}

/* every DIR/cases/<id>.json, loaded and checked, in manifest order */
static int scan(const char *suite, case_ent **out, size_t *n)
{
	char dir[PATHN + 16];
	DIR *d;
	struct dirent *e;
	case_ent *v = NULL;
	size_t cap = 0;
	int rc = 0;

	*out = NULL;
	*n = 0;
	snprintf(dir, sizeof dir, "%s/cases", suite);
	if (!(d = opendir(dir)))
		return EMA_ERROR(EMA_EIO, "%s: cannot open the suite's cases folder", dir);
	while (!rc && (e = readdir(d))) {
		size_t L = strlen(e->d_name);
		ema_conf_case cc;
		if (L < 6 || strcmp(e->d_name + L - 5, ".json") || e->d_name[0] == '.')
			continue;
		if (*n == cap) {
			case_ent *nv = realloc(v, (cap = cap ? 2 * cap : 32) * sizeof *v);
			if (!nv) {
				rc = EMA_ERROR(EMA_ENOMEM, "out of memory");
				break;
			}
			v = nv;
		}
		snprintf(v[*n].file, sizeof v[*n].file, "%s/%s", dir, e->d_name);
		if (!(rc = ema_conf_case_load(v[*n].file, &cc))) {
			char want[80];
			snprintf(want, sizeof want, "%s.json", cc.id);
			if (strcmp(want, e->d_name))
				rc = EMA_ERROR(EMA_EINPUT, "%s: id '%s' but the file is not %s",
					       v[*n].file, cc.id, want);
			snprintf(v[*n].id, sizeof v[*n].id, "%s", cc.id);
			snprintf(v[*n].companion, sizeof v[*n].companion, "%s", cc.companion);
			v[*n].rank = cc.diverges ? 2 : cc.faulty ? 1 : 0;
			(*n)++;
		}
		ema_conf_case_free(&cc);
	}
	closedir(d);
	if (!rc && *n == 0)
		rc = EMA_ERROR(EMA_EINPUT, "%s: no case files", dir);
	if (rc) {
		free(v);
		*n = 0;
		return rc;
	}
	qsort(v, *n, sizeof *v, ent_cmp);
	for (size_t i = 0; i < *n; i++) {
		int found = !v[i].companion[0];
		for (size_t k = 0; k < *n && !found; k++)
			found = !strcmp(v[k].id, v[i].companion) && v[k].rank == 0;
		if (!found) {
			rc = EMA_ERROR(EMA_EINPUT, "%s: companion '%s' is not a normal case of the suite",
				       v[i].file, v[i].companion);
			free(v);
			*n = 0;
			return rc;
		}
	}
	*out = v;
	return 0;
}

int ema_conf_suite_files(const char *suite, char ***files, size_t *n)
{
	case_ent *v;
	size_t k;
	int rc;

	*files = NULL;
	*n = 0;
	if ((rc = scan(suite, &v, &k)))
		return rc;
	if (!(*files = calloc(k ? k : 1, sizeof **files))) {
		free(v);
		return EMA_ERROR(EMA_ENOMEM, "%s: out of memory", suite);
	}
	for (size_t i = 0; i < k; i++)
		if (!((*files)[i] = strdup(v[i].file))) {
			for (size_t m = 0; m < i; m++)
				free((*files)[m]);
			free(*files);
			*files = NULL;
			free(v);
			return EMA_ERROR(EMA_ENOMEM, "%s: out of memory", suite);
		}
	*n = k;
	free(v);
	return 0;
}

int ema_conf_make_references(const char *suite, const char *only,
			     const ema_conf_ref_opts *o, int relax, int *made)
{
	case_ent *v;
	size_t n;
	int rc;

	*made = 0;
	if ((rc = scan(suite, &v, &n)))
		return rc;
	for (size_t i = 0; i < n && !rc; i++) {
		char dir[PATHN + 80], comp[PATHN + 120];
		ema_conf_case cc;
		double wall;
		if (only && strcmp(only, v[i].id))
			continue;
		snprintf(dir, sizeof dir, "%s/refs/%s", suite, v[i].id);
		snprintf(comp, sizeof comp, "%s/refs/%s/reference.json", suite, v[i].companion);
		rc = ema_conf_case_load(v[i].file, &cc);
		cc.relax = relax;
		if (!rc)
			rc = ema_conf_reference(&cc, v[i].companion[0] ? comp : NULL, o, dir, &wall);
		ema_conf_case_free(&cc);
		*made += rc == 0;
	}
	free(v);
	return rc;
}

int ema_conf_manifest(const char *suite, const char *revision)
{
	case_ent *v;
	size_t n;
	json_t *m, *arr;
	char path[PATHN + 32];
	int rc;

	if ((rc = scan(suite, &v, &n)))
		return rc;
	arr = json_array();
	for (size_t i = 0; i < n && !rc; i++) {
		char cf[PATHN + 80], rf[PATHN + 120], sf[PATHN + 120], hc[65], hr[65], hs[65];
		json_t *e, *ref, *dig = json_object(), *u;
		const char *key;
		json_t *x;
		snprintf(cf, sizeof cf, "cases/%s.json", v[i].id);
		snprintf(rf, sizeof rf, "%s/refs/%s/reference.json", suite, v[i].id);
		snprintf(sf, sizeof sf, "%s/refs/%s/samples.csv", suite, v[i].id);
		if ((rc = file_sha256(v[i].file, hc))) {
			json_decref(dig);
			break;
		}
		e = json_pack("{s:s,s:s,s:s,s:s}", "id", v[i].id, "case", cf, "case_sha256", hc,
			      "kind", v[i].rank == 2 ? "diverges" : v[i].rank ? "faulty" : "normal");
		if (v[i].companion[0])
			json_object_set_new(e, "companion", json_string(v[i].companion));
		if (access(rf, R_OK) != 0) {
			/* stated, not hidden: make suite generates it */
			json_object_set_new(e, "reference", json_null());
			json_object_set_new(e, "missing", json_string("no reference yet: make suite"));
			json_decref(dig);
			json_array_append_new(arr, e);
			continue;
		}
		if ((rc = file_sha256(rf, hr)) || !(ref = ema_json_load(rf, JSON_REJECT_DUPLICATES, 0))) {
			if (!rc)
				rc = ema_error_status();
			json_decref(dig);
			json_decref(e);
			break;
		}
		snprintf(rf, sizeof rf, "refs/%s/reference.json", v[i].id);
		json_object_set_new(e, "reference", json_string(rf));
		json_object_set_new(e, "reference_sha256", json_string(hr));
		if (access(sf, R_OK) == 0 && !(rc = file_sha256(sf, hs))) {
			snprintf(sf, sizeof sf, "refs/%s/samples.csv", v[i].id);
			json_object_set_new(e, "samples", json_string(sf));
			json_object_set_new(e, "samples_sha256", json_string(hs));
		}
		u = json_object_get(ref, "uncertainty");
		json_object_foreach(u, key, x)
			json_object_set(dig, key, json_object_get(x, "agreeing_digits"));
		json_object_set_new(e, "agreeing_digits", dig);
		json_object_set(e, "wall_time_s", json_object_get(ref, "wall_time_s"));
		json_object_set(e, "runs", json_object_get(ref, "runs"));
		if (json_object_get(json_object_get(ref, "samples"), "method")) {
			/* the samples from MPFR (ema_conf_mpfr.c), after the rest */
			json_object_set(e, "samples_method",
					json_object_get(json_object_get(ref, "samples"), "method"));
			json_object_set_new(e, "command", json_pack("s+++", "emaref conformance "
				"--make-reference --suite SUITE --only ", v[i].id, "; emaref "
				"conformance --mpfr-samples --suite SUITE --only ", v[i].id));
		} else {
			json_object_set_new(e, "command", json_pack("s+", "emaref conformance "
				"--make-reference --suite SUITE --only ", v[i].id));
		}
		json_decref(ref);
		json_array_append_new(arr, e);
	}
	free(v);
	if (rc) {
		json_decref(arr);
		return rc;
	}
	m = json_pack("{s:s,s:s,s:s,s:o}", "schema", "emaref-suite-manifest/1", "revision",
		      revision ? revision : "unknown", "method",
		      "harmonics, FFT-peak harmonics and FC: two emaref integrators (primary "
		      "dop853, check rk45, rtol 1e-13 unless a case requires its method); u_ref = "
		      "max |primary - check|, an estimate. Samples: where a case has "
		      "samples_method, the MPFR integrator (reference 120 bits rtol 1e-22, check "
		      "96 bits rtol 1e-21, u_ref = max |reference - check|, an estimate); "
		      "elsewhere the two double integrators (README).",
		      "cases", arr);
	snprintf(path, sizeof path, "%s/manifest.json", suite);
	rc = ema_json_write(m, path);
	json_decref(m);
	return rc;
}
