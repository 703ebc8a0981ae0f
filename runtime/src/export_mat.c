/* export_mat.c - a document as a MATLAB v5 MAT-file through libmatio: the variables of the .m (docs/exports.md). */
#include "export_internal.h"

#include <matio.h>
#include <string.h>

/* A 1 x n char array (0 x 0 for ""), as Octave and MATLAB write '' and 'abc'. */
static matvar_t *char_var(const char *name, const char *s)
{
    size_t n = strlen(s ? s : "");
    size_t dims[2] = {n ? 1 : 0, n};
    return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, (void *)(s ? s : ""), 0);
}

/* An n x 1 cell of char arrays, as the .m's {'a'; 'b'}. */
static matvar_t *cell_var(const char *name, const char *const *s, int n)
{
    size_t dims[2] = {(size_t)n, 1};
    matvar_t *cell = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
    for (int i = 0; cell && i < n; i++) {
        matvar_t *c = char_var(NULL, rt_export_entry(s, i));
        if (!c) {
            Mat_VarFree(cell);
            return NULL;
        }
        Mat_VarSetCell(cell, i, c);
    }
    return cell;
}

/* Writes and frees var (NULL: out of memory). */
static int put(mat_t *mat, matvar_t *var, const char *what, char *err, size_t errlen)
{
    if (!var) {
        snprintf(err, errlen, "out of memory making MAT variable %s", what);
        return AEROLIN_ERR_NOMEM;
    }
    int r = Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
    Mat_VarFree(var);
    if (r != 0) {
        snprintf(err, errlen, "cannot write MAT variable %s", what);
        return AEROLIN_ERR_IO;
    }
    return AEROLIN_OK;
}

static int put_cell(mat_t *mat, const char *table, const char *suffix, const char *const *s,
                    int n, char *err, size_t errlen)
{
    char name[128];
    if (!s)
        return AEROLIN_OK;
    snprintf(name, sizeof name, "%s_%s", table, suffix);
    return put(mat, cell_var(name, s, n), name, err, errlen);
}

static int put_table(mat_t *mat, const aerolin_table *t, char *err, size_t errlen)
{
    static const double none = 0;
    size_t dims[2] = {(size_t)t->rows, (size_t)t->cols};
    const double *data = t->rows && t->cols ? t->data : &none;
    int s = put(mat, Mat_VarCreate(t->name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void *)data, 0),
                t->name, err, errlen);
    if (!s && t->description) {
        char name[128];
        snprintf(name, sizeof name, "%s_description", t->name);
        s = put(mat, char_var(name, t->description), name, err, errlen);
    }
    if (!s)
        s = put_cell(mat, t->name, "row_names", t->row_names, t->rows, err, errlen);
    if (!s)
        s = put_cell(mat, t->name, "col_names", t->col_names, t->cols, err, errlen);
    if (!s)
        s = put_cell(mat, t->name, "row_units", t->row_units, t->rows, err, errlen);
    if (!s)
        s = put_cell(mat, t->name, "col_units", t->col_units, t->cols, err, errlen);
    return s;
}

/* matio does not report a failed fwrite: read the file back and count its variables. */
static int verify(const aerolin_document *doc, const char *path, char *err, size_t errlen)
{
    int want = 2;
    for (int t = 0; t < doc->ntables; t++) {
        const aerolin_table *tb = &doc->tables[t];
        want += 1 + !!tb->description + !!tb->row_names + !!tb->col_names + !!tb->row_units +
                !!tb->col_units;
    }
    int got = 0;
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    for (matvar_t *v; mat && (v = Mat_VarReadNextInfo(mat)) != NULL; got++)
        Mat_VarFree(v);
    if (mat)
        Mat_Close(mat);
    if (got != want) {
        snprintf(err, errlen, "cannot write the MAT-file %s (%d of %d variables read back)", path,
                 got, want);
        return AEROLIN_ERR_IO;
    }
    return AEROLIN_OK;
}

int rt_export_mat(const aerolin_document *doc, const char *path, char *err, size_t errlen)
{
    char header[116];
    snprintf(header, sizeof header, "MATLAB 5.0 MAT-file, written by aerolin: %s of model %s",
             doc->kind ? doc->kind : "", doc->model ? doc->model : "");
    mat_t *mat = Mat_CreateVer(path, header, MAT_FT_MAT5);
    if (!mat) {
        snprintf(err, errlen, "cannot create the MAT-file %s", path);
        return AEROLIN_ERR_IO;
    }
    int s = put(mat, char_var("aerolin_model", doc->model), "aerolin_model", err, errlen);
    if (!s)
        s = put(mat, char_var("aerolin_kind", doc->kind), "aerolin_kind", err, errlen);
    for (int t = 0; !s && t < doc->ntables; t++)
        s = put_table(mat, &doc->tables[t], err, errlen);
    if (Mat_Close(mat) != 0 && !s) {
        snprintf(err, errlen, "cannot finish the MAT-file %s", path);
        s = AEROLIN_ERR_IO;
    }
    return s ? s : verify(doc, path, err, errlen);
}
