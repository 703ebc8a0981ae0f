/* export_text.c - a document as aligned text, CSV, JSON or an Octave/MATLAB script (layouts: docs/exports.md). */
#include "export_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define LABEL_SIZE 512

const char *rt_export_entry(const char *const *names, int i)
{
    return (names && names[i]) ? names[i] : "";
}

void rt_export_label(const char *const *names, const char *const *units, int i, char *buf,
                     size_t size)
{
    const char *unit = rt_export_entry(units, i);
    if (*unit)
        snprintf(buf, size, "%s [%s]", rt_export_entry(names, i), unit);
    else
        snprintf(buf, size, "%s", rt_export_entry(names, i));
}

int rt_export_has_abcd(const aerolin_document *doc)
{
    int found = 0;
    for (int t = 0; t < doc->ntables; t++) {
        const char *n = doc->tables[t].name;
        if (n[0] >= 'A' && n[0] <= 'D' && n[1] == '\0')
            found |= 1 << (n[0] - 'A');
    }
    return found == 15;
}

static double entry(const aerolin_table *t, int i, int j)
{
    return t->data[i + (size_t)j * (size_t)t->rows];
}

/* A column's label: its name and unit, or its 1-based number when the table names none. */
/* s between quote characters q, each q inside doubled (CSV's "" and Octave's ''). */
static void put_quoted(const char *s, char q, FILE *out)
{
    fputc(q, out);
    for (; *s; s++) {
        if (*s == q)
            fputc(q, out);
        fputc(*s, out);
    }
    fputc(q, out);
}

static void col_label(const aerolin_table *t, int j, char *buf, size_t size)
{
    if (t->col_names)
        rt_export_label(t->col_names, t->col_units, j, buf, size);
    else
        snprintf(buf, size, "%d", j + 1);
}

/* ---- text ---- */

void rt_export_text(const aerolin_document *doc, FILE *out)
{
    char label[LABEL_SIZE];
    fprintf(out, "%s %s\n", doc->model ? doc->model : "", doc->kind ? doc->kind : "");
    for (int k = 0; k < doc->ntables; k++) {
        const aerolin_table *t = &doc->tables[k];
        int lw = 0;
        for (int i = 0; t->row_names && i < t->rows; i++) {
            rt_export_label(t->row_names, t->row_units, i, label, sizeof label);
            int n = (int)strlen(label);
            lw = n > lw ? n : lw;
        }
        fprintf(out, "\n%s (%d x %d)%s%s\n", t->name, t->rows, t->cols,
                t->description ? ": " : "", t->description ? t->description : "");
        fprintf(out, "%*s", lw, "");
        for (int j = 0; j < t->cols; j++) {
            col_label(t, j, label, sizeof label);
            fprintf(out, " %14s", label);
        }
        fputc('\n', out);
        for (int i = 0; i < t->rows; i++) {
            if (t->row_names)
                rt_export_label(t->row_names, t->row_units, i, label, sizeof label);
            fprintf(out, "%-*s", lw, t->row_names ? label : "");
            for (int j = 0; j < t->cols; j++) {
                col_label(t, j, label, sizeof label);
                int w = (int)strlen(label);
                fprintf(out, " %*.6g", w > 14 ? w : 14, entry(t, i, j));
            }
            fputc('\n', out);
        }
    }
}

/* ---- CSV (RFC 4180 fields; '#' lines are comments) ---- */

static void csv_field(const char *s, FILE *out)
{
    size_t n = strlen(s);
    /* Quoted when a reader would split or strip it, or take it for a comment line. */
    int quote = strpbrk(s, ",\"\r\n") != NULL || s[0] == '#' || (n && (s[0] == ' ' || s[n - 1] == ' '));
    if (!quote) {
        fputs(s, out);
        return;
    }
    put_quoted(s, '"', out);
}

/* NaN, Inf and -Inf as Octave's dlmread and script parser and Python's float() read them (the CSV
 * and the .m write numbers alike; so does the sweep's table). */
void rt_put_number(double v, FILE *out)
{
    if (isnan(v))
        fputs("NaN", out);
    else if (isinf(v))
        fputs(v > 0 ? "Inf" : "-Inf", out);
    else
        fprintf(out, "%.17g", v);
}

void rt_export_csv(const aerolin_document *doc, FILE *out)
{
    char label[LABEL_SIZE];
    int line = 0; /* 0-based line of the next line written, for the dlmread range */
    fprintf(out, "# aerolin %s, model %s\n", doc->kind ? doc->kind : "",
            doc->model ? doc->model : "");
    line++;
    for (int k = 0; k < doc->ntables; k++) {
        const aerolin_table *t = &doc->tables[k];
        int c0 = t->row_names ? 1 : 0;
        fputs(k ? "\n# table " : "# table ", out);
        line += k ? 1 : 0;
        fprintf(out, "%s: %d rows x %d columns", t->name, t->rows, t->cols);
        if (t->rows > 0 && t->cols > 0)
            fprintf(out, "; dlmread range [%d %d %d %d]", line + 2, c0, line + 1 + t->rows,
                    c0 + t->cols - 1);
        if (t->description)
            fprintf(out, "; %s", t->description);
        fputc('\n', out);
        if (c0) {
            csv_field(t->name, out);
            if (t->cols)
                fputc(',', out);
        }
        for (int j = 0; j < t->cols; j++) {
            col_label(t, j, label, sizeof label);
            csv_field(label, out);
            fputc(j + 1 < t->cols ? ',' : '\n', out);
        }
        if (!t->cols)
            fputc('\n', out);
        line += 2;
        for (int i = 0; i < t->rows; i++) {
            if (c0) {
                rt_export_label(t->row_names, t->row_units, i, label, sizeof label);
                csv_field(label, out);
                if (t->cols)
                    fputc(',', out);
            }
            for (int j = 0; j < t->cols; j++) {
                rt_put_number(entry(t, i, j), out);
                if (j + 1 < t->cols)
                    fputc(',', out);
            }
            fputc('\n', out);
            line++;
        }
    }
}

/* ---- JSON ---- */

static void json_number(double v, FILE *out)
{
    if (isfinite(v))
        fprintf(out, "%.17g", v);
    else
        fputs("null", out);
}

static void json_strings(const char *key, const char *const *s, int n, FILE *out)
{
    fprintf(out, ",\n      \"%s\": ", key);
    if (!s) {
        fputs("null", out);
        return;
    }
    fputc('[', out);
    for (int i = 0; i < n; i++) {
        if (i)
            fputs(", ", out);
        aerolin_print_json_string(rt_export_entry(s, i), out);
    }
    fputc(']', out);
}

void rt_export_json(const aerolin_document *doc, FILE *out)
{
    fputs("{\n  \"document\": 1,\n  \"model\": ", out);
    aerolin_print_json_string(doc->model, out);
    fputs(",\n  \"kind\": ", out);
    aerolin_print_json_string(doc->kind, out);
    fputs(",\n  \"tables\": {", out);
    for (int k = 0; k < doc->ntables; k++) {
        const aerolin_table *t = &doc->tables[k];
        fputs(k ? ",\n    " : "\n    ", out);
        aerolin_print_json_string(t->name, out);
        fputs(": {\n      \"description\": ", out);
        if (t->description)
            aerolin_print_json_string(t->description, out);
        else
            fputs("null", out);
        fprintf(out, ",\n      \"rows\": %d,\n      \"cols\": %d", t->rows, t->cols);
        json_strings("row_names", t->row_names, t->rows, out);
        json_strings("row_units", t->row_units, t->rows, out);
        json_strings("col_names", t->col_names, t->cols, out);
        json_strings("col_units", t->col_units, t->cols, out);
        fputs(",\n      \"data\": [", out);
        for (int i = 0; i < t->rows; i++) {
            fputs(i ? ",\n        [" : "\n        [", out);
            for (int j = 0; j < t->cols; j++) {
                if (j)
                    fputs(", ", out);
                json_number(entry(t, i, j), out);
            }
            fputc(']', out);
        }
        fputs(t->rows ? "\n      ]\n    }" : "]\n    }", out);
    }
    fputs(doc->ntables ? "\n  }\n}\n" : "}\n}\n", out);
}

/* ---- Octave/MATLAB script ---- */

static void m_string(const char *s, FILE *out)
{
    put_quoted(s ? s : "", '\'', out);
}


/* NAME_SUFFIX = {'a'; 'b'};  a cell column, as ss() keeps its names. */
static void m_cell(const char *name, const char *suffix, const char *const *s, int n, FILE *out)
{
    if (!s)
        return;
    fprintf(out, "%s_%s = ", name, suffix);
    if (n == 0) {
        fputs("cell(0, 1);\n", out);
        return;
    }
    fputc('{', out);
    for (int i = 0; i < n; i++) {
        if (i)
            fputs("; ", out);
        m_string(s[i], out);
    }
    fputs("};\n", out);
}

static void m_table(const aerolin_table *t, FILE *out)
{
    fprintf(out, "\n%% %s: %d x %d%s%s\n", t->name, t->rows, t->cols,
            t->description ? ", " : "", t->description ? t->description : "");
    if (t->rows == 0 || t->cols == 0) {
        fprintf(out, "%s = zeros(%d, %d);\n", t->name, t->rows, t->cols);
    } else {
        fprintf(out, "%s = [\n", t->name);
        for (int i = 0; i < t->rows; i++) {
            fputs("  ", out);
            for (int j = 0; j < t->cols; j++) {
                if (j)
                    fputs(", ", out);
                rt_put_number(entry(t, i, j), out);
            }
            fputs(";\n", out);
        }
        fputs("];\n", out);
    }
    if (t->description) {
        fprintf(out, "%s_description = ", t->name);
        m_string(t->description, out);
        fputs(";\n", out);
    }
    m_cell(t->name, "row_names", t->row_names, t->rows, out);
    m_cell(t->name, "col_names", t->col_names, t->cols, out);
    m_cell(t->name, "row_units", t->row_units, t->rows, out);
    m_cell(t->name, "col_units", t->col_units, t->cols, out);
}

static const aerolin_table *find_table(const aerolin_document *doc, const char *name)
{
    for (int t = 0; t < doc->ntables; t++)
        if (strcmp(doc->tables[t].name, name) == 0)
            return &doc->tables[t];
    return NULL;
}

/* sys = ss(A, B, C, D, names...) where the control package or toolbox provides ss. */
static void m_state_space(const aerolin_document *doc, FILE *out)
{
    const aerolin_table *a = find_table(doc, "A"), *b = find_table(doc, "B"),
                        *c = find_table(doc, "C");
    fputs("\n% The state-space model, where ss() exists (Octave: the control package; MATLAB: the\n"
          "% Control System Toolbox).\n"
          "if exist('OCTAVE_VERSION', 'builtin')\n"
          "  try\n"
          "    pkg load control\n"
          "  catch\n"
          "  end\n"
          "end\n"
          "if exist('ss')\n"
          "  sys = ss(A, B, C, D",
          out);
    if (a->row_names)
        fputs(", 'StateName', A_row_names", out);
    if (b->col_names)
        fputs(", 'InputName', B_col_names", out);
    if (c->row_names)
        fputs(", 'OutputName', C_row_names", out);
    fputs(");\nend\n", out);
}

void rt_export_m(const aerolin_document *doc, FILE *out)
{
    fprintf(out, "%% aerolin %s of model %s (docs/exports.md); run it with run('FILE') or source('FILE').\n",
            doc->kind ? doc->kind : "", doc->model ? doc->model : "");
    fputs("aerolin_model = ", out);
    m_string(doc->model, out);
    fputs(";\naerolin_kind = ", out);
    m_string(doc->kind, out);
    fputs(";\n", out);
    for (int k = 0; k < doc->ntables; k++)
        m_table(&doc->tables[k], out);
    if (rt_export_has_abcd(doc) && !find_table(doc, "sys"))
        m_state_space(doc, out);
}
