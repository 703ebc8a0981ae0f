/* test_export_writer.c - aerolin_document_write: formats, the CSV and .mat read back exactly, name checks, atomic writes. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <matio.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../runtime/rt_test.h"
#include "export_sample.h"

static char dir[4096];

static void path_of(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%s", dir, name);
}

static int same_double(double a, double b)
{
    if (isnan(a) && isnan(b))
        return 1;
    uint64_t x, y;
    memcpy(&x, &a, sizeof x);
    memcpy(&y, &b, sizeof y);
    return x == y;
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return buf;
}

/* ---- a strict RFC 4180 reader for one line: fields into out (NUL-separated in store) ---- */
static int csv_split(const char *line, char fields[][256], int max)
{
    int n = 0;
    const char *p = line;
    for (;;) {
        char *f = fields[n];
        size_t k = 0;
        if (*p == '"') {
            for (p++; *p && !(*p == '"' && p[1] != '"'); p++) {
                if (*p == '"')
                    p++;
                f[k++] = *p;
            }
            if (*p == '"')
                p++;
        } else {
            while (*p && *p != ',' && *p != '\n')
                f[k++] = *p++;
        }
        f[k] = '\0';
        if (++n == max || *p != ',')
            return n;
        p++;
    }
}

/* The CSV lines of the file, from an offset past the table comment "# table NAME:". */
static void check_csv_table(char *text, const aerolin_table *t)
{
    char key[64];
    snprintf(key, sizeof key, "# table %s:", t->name);
    char *at = strstr(text, key);
    EXPECT(at != NULL, "CSV has a comment line for table %s", t->name);
    if (!at)
        return;
    char *line = strchr(at, '\n') + 1;
    static char fields[16][256];
    int c0 = t->row_names ? 1 : 0;
    int n = csv_split(line, fields, 16);
    EXPECT(n == t->cols + c0 || (t->cols == 0 && n == 1), "table %s header: %d fields", t->name, n);
    if (c0)
        EXPECT(strcmp(fields[0], t->name) == 0, "header starts with the table name: %s", fields[0]);
    for (int j = 0; j < t->cols && t->col_names; j++) {
        char want[256];
        const char *u = t->col_units ? t->col_units[j] : "";
        snprintf(want, sizeof want, *u ? "%s [%s]" : "%s", t->col_names[j], u);
        EXPECT(strcmp(fields[c0 + j], want) == 0, "column label '%s', want '%s'", fields[c0 + j], want);
    }
    for (int i = 0; i < t->rows; i++) {
        line = strchr(line, '\n') + 1;
        n = csv_split(line, fields, 16);
        EXPECT(n == t->cols + c0, "table %s row %d: %d fields", t->name, i, n);
        if (c0) {
            char want[256];
            const char *u = t->row_units ? t->row_units[i] : "";
            snprintf(want, sizeof want, *u ? "%s [%s]" : "%s", t->row_names[i], u);
            EXPECT(strcmp(fields[0], want) == 0, "row label '%s', want '%s'", fields[0], want);
        }
        for (int j = 0; j < t->cols; j++) {
            double want = t->data[i + j * t->rows], got = strtod(fields[c0 + j], NULL);
            EXPECT(same_double(got, want), "%s(%d,%d) = '%s', want %.17g", t->name, i, j,
                   fields[c0 + j], want);
        }
    }
}

static void check_csv(const sample_document *s, const char *path)
{
    char *text = slurp(path);
    EXPECT(text != NULL, "read %s", path);
    if (!text)
        return;
    EXPECT(strncmp(text, "# aerolin test, model sample\n", 29) == 0, "CSV first line: %.40s", text);
    EXPECT(strstr(text, "# table M: 2 rows x 3 columns; dlmread range [3 1 4 3]; test matrix, "
                        "with a comma\n") != NULL, "the M comment line with its dlmread range");
    /* quoting: the comma, the doubled quote and the leading '#' */
    EXPECT(strstr(text, "M,\"a,b [1/s]\",\"q\"\"x [rad]\",\"#c\"\n") != NULL, "quoted header of M");
    for (int t = 0; t < s->doc.ntables; t++)
        check_csv_table(text, &s->tables[t]);
}

/* ---- .mat through matio ---- */

static void check_mat_cell(mat_t *mat, const char *table, const char *suffix,
                           const char *const *want, int n)
{
    char name[128];
    snprintf(name, sizeof name, "%s_%s", table, suffix);
    matvar_t *v = Mat_VarRead(mat, name);
    if (!want) {
        EXPECT(v == NULL, "no variable %s", name);
        Mat_VarFree(v);
        return;
    }
    EXPECT(v && v->class_type == MAT_C_CELL && v->rank == 2 && v->dims[0] == (size_t)n &&
               v->dims[1] == 1, "%s is a %d x 1 cell", name, n);
    for (int i = 0; v && i < n && v->class_type == MAT_C_CELL; i++) {
        matvar_t *c = Mat_VarGetCell(v, i);
        char got[256] = "";
        if (c && c->class_type == MAT_C_CHAR) {
            size_t len = c->dims[0] * c->dims[1];
            for (size_t k = 0; k < len && k < 255; k++)
                got[k] = c->data_type == MAT_T_UINT16 || c->data_type == MAT_T_UTF16
                             ? (char)((const uint16_t *)c->data)[k]
                             : ((const char *)c->data)[k];
            got[len < 255 ? len : 255] = '\0';
        }
        EXPECT(strcmp(got, want[i]) == 0, "%s{%d} = '%s', want '%s'", name, i + 1, got, want[i]);
    }
    Mat_VarFree(v);
}

static void check_mat_string(mat_t *mat, const char *name, const char *want)
{
    matvar_t *v = Mat_VarRead(mat, name);
    char got[256] = "";
    if (v && v->class_type == MAT_C_CHAR && v->data) {
        size_t len = v->dims[0] * v->dims[1];
        for (size_t k = 0; k < len && k < 255; k++)
            got[k] = v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16
                         ? (char)((const uint16_t *)v->data)[k]
                         : ((const char *)v->data)[k];
        got[len < 255 ? len : 255] = '\0';
    }
    EXPECT(v && strcmp(got, want) == 0, "%s = '%s', want '%s'", name, got, want);
    Mat_VarFree(v);
}

static void check_mat(const sample_document *s, const char *path)
{
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    EXPECT(mat != NULL, "Mat_Open %s", path);
    if (!mat)
        return;
    EXPECT(Mat_GetVersion(mat) == MAT_FT_MAT5, "a v5 MAT-file (version 0x%x)", Mat_GetVersion(mat));
    check_mat_string(mat, "aerolin_model", "sample");
    check_mat_string(mat, "aerolin_kind", "test");
    for (int k = 0; k < s->doc.ntables; k++) {
        const aerolin_table *t = &s->tables[k];
        matvar_t *v = Mat_VarRead(mat, t->name);
        EXPECT(v && v->class_type == MAT_C_DOUBLE && v->rank == 2 && v->dims[0] == (size_t)t->rows &&
                   v->dims[1] == (size_t)t->cols && !v->isComplex,
               "%s is a real %d x %d double", t->name, t->rows, t->cols);
        for (int e = 0; v && v->class_type == MAT_C_DOUBLE && e < t->rows * t->cols; e++)
            EXPECT(same_double(((const double *)v->data)[e], t->data[e]), "%s[%d] = %.17g, want %.17g",
                   t->name, e, ((const double *)v->data)[e], t->data[e]);
        Mat_VarFree(v);
        check_mat_cell(mat, t->name, "row_names", t->row_names, t->rows);
        check_mat_cell(mat, t->name, "col_names", t->col_names, t->cols);
        check_mat_cell(mat, t->name, "row_units", t->row_units, t->rows);
        check_mat_cell(mat, t->name, "col_units", t->col_units, t->cols);
        char name[64];
        snprintf(name, sizeof name, "%s_description", t->name);
        if (t->description)
            check_mat_string(mat, name, t->description);
    }
    Mat_Close(mat);
}

/* ---- refusals ---- */

static void expect_refused(const aerolin_document *doc, int format, int want, const char *needle)
{
    char path[4200], err[256];
    path_of(path, sizeof path, "refused.out");
    int s = aerolin_document_write(doc, format, path, err, sizeof err);
    EXPECT(s == want, "status %d (%s), want %d: %s", s, aerolin_status_name(s), want, err);
    EXPECT(strstr(err, needle) != NULL, "message '%s' says '%s'", err, needle);
    EXPECT(!exists(path), "no file after a refused write");
}

static void check_refusals(const sample_document *s)
{
    aerolin_table t = s->tables[0];
    aerolin_document doc = {"sample", "test", 1, &t};
    const char *bad_names[] = {"1x", "a-b", "", "end", "function",
                               "a234567890123456789012345678901234567890123456789012"};
    for (size_t k = 0; k < sizeof bad_names / sizeof *bad_names; k++) {
        t.name = bad_names[k];
        expect_refused(&doc, AEROLIN_FORMAT_CSV, AEROLIN_ERR_VALUE, "not a variable name");
    }
    t.name = "a23456789012345678901234567890123456789012345678901"; /* 51: the longest */
    char ok[4200], err[256];
    path_of(ok, sizeof ok, "long_name.m");
    EXPECT(aerolin_document_write(&doc, AEROLIN_FORMAT_M, ok, err, sizeof err) == AEROLIN_OK,
           "a 51-character name is fine: %s", err);
    t.name = "aerolin_x";
    expect_refused(&doc, AEROLIN_FORMAT_M, AEROLIN_ERR_VALUE, "aerolin_");
    /* X_row_names as a table next to X with row names: two variables of one name */
    aerolin_table two[2] = {s->tables[0], s->tables[1]};
    two[0].name = "X";
    two[1].name = "X_row_names";
    aerolin_document d2 = {"sample", "test", 2, two};
    expect_refused(&d2, AEROLIN_FORMAT_MAT, AEROLIN_ERR_VALUE, "two variables named X_row_names");
    two[1].name = "X";
    expect_refused(&d2, AEROLIN_FORMAT_JSON, AEROLIN_ERR_VALUE, "two variables named X");
    /* sys next to A, B, C, D */
    aerolin_table five[5] = {s->tables[4], s->tables[5], s->tables[6], s->tables[7], s->tables[1]};
    five[4].name = "sys";
    aerolin_document d5 = {"sample", "test", 5, five};
    expect_refused(&d5, AEROLIN_FORMAT_M, AEROLIN_ERR_VALUE, "sys");
    /* control characters would break a line of CSV or .m */
    const char *units[] = {"ft/s", "a\nb"};
    t = s->tables[0];
    t.row_units = units;
    expect_refused(&doc, AEROLIN_FORMAT_CSV, AEROLIN_ERR_VALUE, "row unit 2");
    t = s->tables[0];
    t.rows = -1;
    expect_refused(&doc, AEROLIN_FORMAT_CSV, AEROLIN_ERR_ARGUMENT, "bad size");
    t = s->tables[0];
    t.data = NULL;
    expect_refused(&doc, AEROLIN_FORMAT_CSV, AEROLIN_ERR_ARGUMENT, "no data");
    expect_refused(&s->doc, 17, AEROLIN_ERR_ARGUMENT, "unknown format");
    EXPECT(aerolin_document_write(&s->doc, AEROLIN_FORMAT_MAT, NULL, err, sizeof err) ==
               AEROLIN_ERR_ARGUMENT && strstr(err, "needs a file"), "mat to stdout: %s", err);
    EXPECT(aerolin_document_write(&s->doc, AEROLIN_FORMAT_MAT, "-", err, sizeof err) ==
               AEROLIN_ERR_ARGUMENT, "mat to '-'");
    EXPECT(aerolin_document_write(NULL, AEROLIN_FORMAT_CSV, NULL, NULL, 0) == AEROLIN_ERR_ARGUMENT,
           "NULL document (and no message buffer)");
}

/* ---- atomic writes ---- */

static void check_atomic(const sample_document *s)
{
    char path[4200], err[512];
    /* into a missing directory: an I/O error and nothing created */
    path_of(path, sizeof path, "missing/x.csv");
    EXPECT(aerolin_document_write(&s->doc, AEROLIN_FORMAT_CSV, path, err, sizeof err) ==
               AEROLIN_ERR_IO && strstr(err, "No such file"), "missing directory: %s", err);
    path_of(path, sizeof path, "missing");
    EXPECT(!exists(path), "the missing directory stays missing");
    /* onto a directory: the rename fails, the temporary goes */
    path_of(path, sizeof path, "adir");
    mkdir(path, 0777);
    EXPECT(aerolin_document_write(&s->doc, AEROLIN_FORMAT_M, path, err, sizeof err) ==
               AEROLIN_ERR_IO, "onto a directory: %s", err);
    /* a write that fails half way (file size limit) leaves the old file as it was */
    for (int format = AEROLIN_FORMAT_JSON; format <= AEROLIN_FORMAT_MAT; format++) {
        path_of(path, sizeof path, "keep.out");
        FILE *f = fopen(path, "w");
        EXPECT(f != NULL, "create %s", path);
        if (!f)
            return;
        fputs("old content\n", f);
        fclose(f);
        struct rlimit old, small;
        getrlimit(RLIMIT_FSIZE, &old);
        small = old;
        small.rlim_cur = 100;
        signal(SIGXFSZ, SIG_IGN);
        setrlimit(RLIMIT_FSIZE, &small);
        int st = aerolin_document_write(&s->doc, format, path, err, sizeof err);
        setrlimit(RLIMIT_FSIZE, &old);
        EXPECT(st == AEROLIN_ERR_IO, "%s over the size limit: status %d (%s)",
               aerolin_format_name(format), st, err);
        char *text = slurp(path);
        EXPECT(text && strcmp(text, "old content\n") == 0, "%s: the old file is unchanged",
               aerolin_format_name(format));
        /* and a successful write replaces it */
        EXPECT(aerolin_document_write(&s->doc, format, path, err, sizeof err) == AEROLIN_OK,
               "%s replaces the old file: %s", aerolin_format_name(format), err);
        text = slurp(path);
        EXPECT(text && strcmp(text, "old content\n") != 0, "%s: replaced",
               aerolin_format_name(format));
        unlink(path);
    }
    /* no temporary (".NAME.XXXXXX") is left anywhere in the directory */
    DIR *d = opendir(dir);
    struct dirent *e;
    while (d && (e = readdir(d)))
        EXPECT(e->d_name[0] != '.' || !strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."),
               "temporary left behind: %s", e->d_name);
    if (d)
        closedir(d);
    EXPECT(d != NULL, "open %s", dir);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s DIR   (writes sample.{txt,json,csv,m,mat} there)\n", argv[0]);
        return 2;
    }
    snprintf(dir, sizeof dir, "%s", argv[1]);
    for (char *p = dir + 1; *p; p++) /* mkdir -p */
        if (*p == '/') {
            *p = '\0';
            mkdir(dir, 0777);
            *p = '/';
        }
    mkdir(dir, 0777);
    static sample_document s;
    sample_init(&s);

    const char *names[] = {"text", "json", "csv", "m", "mat"};
    for (int f = 0; f < 5; f++) {
        int got = -1;
        EXPECT(aerolin_format_parse(names[f], &got) == AEROLIN_OK && got == f, "parse %s", names[f]);
        EXPECT(strcmp(aerolin_format_name(f), names[f]) == 0, "name of %d", f);
    }
    int keep = 42;
    EXPECT(aerolin_format_parse("xml", &keep) == AEROLIN_ERR_VALUE && keep == 42, "xml refused");
    EXPECT(aerolin_format_parse("CSV", &keep) == AEROLIN_ERR_VALUE, "names are lower case");
    EXPECT(aerolin_format_parse(NULL, &keep) == AEROLIN_ERR_ARGUMENT, "NULL text");
    EXPECT(strcmp(aerolin_format_name(99), "unknown") == 0, "name of 99");

    const char *ext[] = {"txt", "json", "csv", "m", "mat"};
    for (int f = 0; f < 5; f++) {
        char path[4200], err[256];
        snprintf(path, sizeof path, "%s/sample.%s", dir, ext[f]);
        unlink(path);
        int st = aerolin_document_write(&s.doc, f, path, err, sizeof err);
        EXPECT(st == AEROLIN_OK && err[0] == '\0', "write %s: %s", path, err);
    }
    char path[4200];
    path_of(path, sizeof path, "sample.csv");
    check_csv(&s, path);
    path_of(path, sizeof path, "sample.mat");
    check_mat(&s, path);
    path_of(path, sizeof path, "sample.txt");
    char *text = slurp(path);
    EXPECT(text && strstr(text, "\nM (2 x 3): test matrix, with a comma\n") &&
               strstr(text, "\nu [ft/s] ") && strstr(text, " 0.333333 "),
           "the text table names M, labels its rows and prints %%.6g");
    check_refusals(&s);
    check_atomic(&s);
    return rt_test_finish();
}
