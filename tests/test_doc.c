/* test_doc.c - the report document writer (ema_doc): a table's shape is
 * enforced (issue 11: the harmonic-amplitude tables were declared with 13
 * columns and given rows of 11, so every value sat under the wrong
 * heading, in HTML and Markdown alike); a well-formed table renders every
 * row with exactly its header's width; links and the table wrapper. */
#include "ema_test.h"
#include "ema_doc.h"
#include "ema_error.h"

#include <string.h>
#include <unistd.h>

static char *write_both(ema_doc *d, const char *dir, int *rc_md, int *rc_html)
{
	char md[1024], html[1024];

	snprintf(md, sizeof md, "%s/doc.md", dir);
	snprintf(html, sizeof html, "%s/doc.html", dir);
	*rc_md = ema_doc_write_md(d, md);
	*rc_html = ema_doc_write_html(d, html);
	return ema_test_slurp(html);
}

/* Regression of issue 11: the exact shape of the broken table (13 declared
 * columns, 1 + 9 + 1 = 11 cells per row) is refused by both writers, the
 * message names the table, the row and both widths, and nothing is left
 * under either name. */
START_TEST(shifted_harmonics_table_is_refused)
{
	char *dir = ema_test_tmpdir(), p[1024];
	ema_doc *d = ema_doc_new("t");
	ema_table *t = ema_doc_table(d, 13, "Normal case");
	int rm, rh;

	ck_assert_ptr_nonnull(dir);
	for (int r = 0; r < 9; r++) {
		for (int c = 0; c < 11; c++)
			ema_table_cell(t, r ? "%d" : "h%d", c);
		ema_table_end_row(t);
	}
	ck_assert_int_eq(ema_table_check(t), EMA_EINPUT);
	free(write_both(d, dir, &rm, &rh));
	ck_assert_int_eq(rm, EMA_EINPUT);
	ck_assert_int_eq(rh, EMA_EINPUT);
	ck_assert_msg(strstr(ema_error_message(), "Normal case") &&
		      strstr(ema_error_message(), "row 1 has 11 cells") &&
		      strstr(ema_error_message(), "13 columns"), "%s", ema_error_message());
	snprintf(p, sizeof p, "%s/doc.md", dir);
	ck_assert(access(p, F_OK) != 0);
	snprintf(p, sizeof p, "%s/doc.html", dir);
	ck_assert(access(p, F_OK) != 0);
	ema_doc_free(d);
	ema_test_rmdir(dir);
}
END_TEST

/* A wrong count the old flat-list check (cells % ncol) could not see:
 * 13 rows of 11 cells are 143 = 11 x 13 cells. */
START_TEST(shape_errors_of_every_kind)
{
	ema_doc *d;
	ema_table *t;

	d = ema_doc_new("t");			/* 13 rows of 11 in 13 columns */
	t = ema_doc_table(d, 13, "A");
	for (int r = 0; r < 13; r++) {
		for (int c = 0; c < 11; c++)
			ema_table_cell(t, "x");
		ema_table_end_row(t);
	}
	ck_assert_int_eq(ema_table_check(t), EMA_EINPUT);
	ema_doc_free(d);

	d = ema_doc_new("t");			/* a row too long */
	t = ema_doc_table(d, 2, "B");
	ema_table_cell(t, "a"); ema_table_cell(t, "b"); ema_table_end_row(t);
	ema_table_cell(t, "1"); ema_table_cell(t, "2"); ema_table_cell(t, "3");
	ema_table_end_row(t);
	ck_assert_int_eq(ema_table_check(t), EMA_EINPUT);
	ck_assert_msg(strstr(ema_error_message(), "row 2 has more than 2 cells"), "%s",
		      ema_error_message());
	ema_doc_free(d);

	d = ema_doc_new("t");			/* a row left open */
	t = ema_doc_table(d, 2, "C");
	ema_table_cell(t, "a"); ema_table_cell(t, "b"); ema_table_end_row(t);
	ema_table_cell(t, "1"); ema_table_cell(t, "2");
	ck_assert_int_eq(ema_table_check(t), EMA_EINPUT);
	ck_assert_msg(strstr(ema_error_message(), "not closed"), "%s", ema_error_message());
	ema_doc_free(d);

	d = ema_doc_new("t");			/* no header */
	t = ema_doc_table(d, 2, "D");
	ck_assert_int_eq(ema_table_check(t), EMA_EINPUT);
	ck_assert_msg(strstr(ema_error_message(), "no header"), "%s", ema_error_message());
	ema_doc_free(d);

	d = ema_doc_new("t");			/* no columns */
	t = ema_doc_table(d, 0, "E");
	ema_table_end_row(t);
	ck_assert_int_eq(ema_table_check(t), EMA_EINPUT);
	ema_doc_free(d);
}
END_TEST

static int count(const char *s, const char *what)
{
	int n = 0;

	for (const char *p = s; (p = strstr(p, what)); p += strlen(what))
		n++;
	return n;
}

/* A good table: every HTML row has ncol cells, every Markdown row ncol + 1
 * bars; the header is <thead>, the table sits in the scrolling wrapper. */
START_TEST(good_table_renders_rows_of_its_width)
{
	char *dir = ema_test_tmpdir(), p[1024];
	ema_doc *d = ema_doc_new("title");
	ema_table *t = ema_doc_table(d, 3, "cap");
	int rm, rh;
	char *html, *md;

	ema_table_cell(t, "a"); ema_table_cell(t, "b|c"); ema_table_cell(t, "<d>");
	ema_table_end_row(t);
	for (int r = 0; r < 4; r++) {
		for (int c = 0; c < 3; c++)
			ema_table_cell(t, "%d.%d", r, c);
		ema_table_end_row(t);
	}
	ck_assert_int_eq(ema_table_check(t), EMA_OK);
	ema_doc_link(d, "../v/verification.html", "the verification report");
	html = write_both(d, dir, &rm, &rh);
	ck_assert_int_eq(rm, 0);
	ck_assert_int_eq(rh, 0);
	ck_assert_ptr_nonnull(html);
	ck_assert_int_eq(count(html, "<tr>"), 5);
	ck_assert_int_eq(count(html, "<th>"), 3);
	ck_assert_int_eq(count(html, "<td>"), 12);
	ck_assert_ptr_nonnull(strstr(html, "<thead>\n<tr><th>a</th><th>b|c</th><th>&lt;d&gt;</th></tr>\n</thead>"));
	ck_assert_ptr_nonnull(strstr(html, "<div class=\"table-wrap\">"));
	ck_assert_ptr_nonnull(strstr(html, "<a href=\"../v/verification.html\">the verification report</a>"));
	ck_assert_ptr_nonnull(strstr(html, "@media print"));
	snprintf(p, sizeof p, "%s/doc.md", dir);
	md = ema_test_slurp(p);
	ck_assert_ptr_nonnull(md);
	ck_assert_ptr_nonnull(strstr(md, "| a | b\\|c | <d> |\n|---|---|---|\n| 0.0 | 0.1 | 0.2 |\n"));
	ck_assert_ptr_nonnull(strstr(md, "| 3.0 | 3.1 | 3.2 |\n"));
	ck_assert_ptr_nonnull(strstr(md, "[the verification report](../v/verification.html)"));
	free(md);
	free(html);
	ema_doc_free(d);
	ema_test_rmdir(dir);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("doc");
	TCase *tc = ema_tcase(s, "tables", 1, 30);

	tcase_add_test(tc, shifted_harmonics_table_is_refused);
	tcase_add_test(tc, shape_errors_of_every_kind);
	tcase_add_test(tc, good_table_renders_rows_of_its_width);
	return s;
}

EMA_TEST_MAIN()
