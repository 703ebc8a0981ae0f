/* test_daveml.c - the DAVE-ML importer (MathML forms, tables, errors) and `aerolin verify` runs. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "front/daveml.h"
#include "verify.h"

static int npass, nfail;

#define CHECK(cond, ...)                                                   \
    do {                                                                   \
        if (cond) {                                                        \
            npass++;                                                       \
        } else {                                                           \
            nfail++;                                                       \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__);           \
            fprintf(stderr, __VA_ARGS__);                                  \
            fputc('\n', stderr);                                           \
        }                                                                  \
    } while (0)

static char tmpdir[256];
static int nfiles;

/* Every test document starts with these lines; a body starts on line HEADER_LINES + 1. */
static const char header[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<DAVEfunc xmlns=\"http://daveml.org/2010/DAVEML\">\n"
    "<fileHeader><author name=\"test\" org=\"test\"/><creationDate date=\"2026-01-01\"/></fileHeader>\n"
    "<variableDef name=\"a\" varID=\"a\" units=\"\" initialValue=\"1\"/>\n"
    "<variableDef name=\"b\" varID=\"b\" units=\"\" initialValue=\"2\"/>\n"
    "<variableDef name=\"c\" varID=\"c\" units=\"\" initialValue=\"3\"/>\n";
enum { HEADER_LINES = 6 };

static char *write_doc(const char *body, int with_header)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/doc%d.dml", tmpdir, ++nfiles);
    FILE *f = fopen(path, "w");
    if (!f) {
        perror(path);
        exit(2);
    }
    if (with_header)
        fputs(header, f);
    fputs(body, f);
    if (with_header)
        fputs("</DAVEfunc>\n", f);
    fclose(f);
    return path;
}

static char *slurp(FILE *f)
{
    fflush(f);
    long n = ftell(f);
    rewind(f);
    char *s = calloc((size_t)n + 1, 1);
    if (n > 0 && fread(s, 1, (size_t)n, f) != (size_t)n)
        s[0] = '\0';
    return s;
}

typedef struct result {
    int rc;
    char *text;   /* translation */
    char *diag;   /* everything reported */
    int *lines;
    int nlines;
    char path[512];
} result;

static result run_bound(const char *body, int with_header, int nbind, const char *const *names,
                        const char *const *exprs)
{
    result r = {0};
    snprintf(r.path, sizeof r.path, "%s", write_doc(body, with_header));
    FILE *df = tmpfile();
    aero_diag d;
    aero_diag_init(&d, df);
    aero_loc bind_loc = {"model.aero", 7, 3};
    r.rc = aero_daveml_translate(r.path, "t", nbind, names, exprs, &bind_loc, &d, &r.text, &r.lines,
                                 &r.nlines, NULL);
    r.diag = slurp(df);
    fclose(df);
    if (!r.text)
        r.text = calloc(1, 1);
    return r;
}

static result run(const char *body) { return run_bound(body, 1, 0, NULL, NULL); }

static void result_free(result *r)
{
    free(r->text);
    free(r->diag);
    free(r->lines);
}

/* The line of text that starts with prefix, without the newline (static), or "". */
static const char *line_with(const char *text, const char *prefix)
{
    static char buf[4096];
    size_t n = strlen(prefix);
    for (const char *p = text; p && *p;) {
        const char *e = strchr(p, '\n');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len >= n && !strncmp(p, prefix, n)) {
            snprintf(buf, sizeof buf, "%.*s", (int)len, p);
            return buf;
        }
        p = e ? e + 1 : NULL;
    }
    return "";
}

/* Translates one calculation of variable x and checks its definition. */
static void expect_calc(const char *mathml, const char *expected, int line)
{
    char body[4096];
    snprintf(body, sizeof body,
             "<variableDef name=\"x\" varID=\"x\" units=\"\"><calculation><math>%s</math></calculation>"
             "</variableDef>\n",
             mathml);
    result r = run(body);
    char want[4096];
    snprintf(want, sizeof want, "let t_x = %s", expected);
    const char *got = line_with(r.text, "let t_x =");
    if (r.rc != 0 || strcmp(got, want))
        fprintf(stderr, "  (from test line %d) diag: %s", line, r.diag);
    CHECK(r.rc == 0 && !strcmp(got, want), "line %d: %s\n   expected: %s\n   got:      %s", line, mathml,
          want, got);
    result_free(&r);
}
#define EXPECT_CALC(m, e) expect_calc(m, e, __LINE__)

/* Translating body must fail with a message containing "PATH:LINE: error: what". */
static void expect_error(const char *body, int with_header, int line, const char *what, int tline)
{
    result r = run_bound(body, with_header, 0, NULL, NULL);
    char want[1024];
    if (line > 0)
        snprintf(want, sizeof want, "%s:%d: error: %s", r.path, line, what);
    else /* libxml2's own messages also have a column */
        snprintf(want, sizeof want, "%s:%d:", r.path, -line);
    CHECK(r.rc == -1 && strstr(r.diag, want) && strstr(r.diag, what), "line %d: expected failure with\n   %s\n   got rc %d:\n%s",
          tline, want, r.rc, r.diag);
    CHECK(r.rc != -1 || (r.text[0] == '\0' && r.lines == NULL), "line %d: text left after failure", tline);
    result_free(&r);
}
#define EXPECT_ERROR(body, line, what) expect_error(body, 1, line, what, __LINE__)

#define A "<ci>a</ci>"
#define B "<ci>b</ci>"
#define C "<ci>c</ci>"
#define AP(op, args) "<apply><" op "/>" args "</apply>"

static void test_arithmetic(void)
{
    EXPECT_CALC(AP("plus", A B "<cn>2</cn>"), "t_a + t_b + 2");
    EXPECT_CALC(AP("plus", A "<cn>-2</cn>"), "t_a + (-2)");
    EXPECT_CALC(AP("minus", A), "-t_a");
    EXPECT_CALC(AP("minus", AP("minus", A)), "-(-t_a)");
    EXPECT_CALC(AP("minus", A AP("plus", B C)), "t_a - (t_b + t_c)");
    EXPECT_CALC(AP("minus", A AP("times", B C)), "t_a - t_b*t_c");
    EXPECT_CALC(AP("minus", A AP("minus", B)), "t_a - (-t_b)");
    EXPECT_CALC(AP("times", AP("plus", A B) C), "(t_a + t_b)*t_c");
    EXPECT_CALC(AP("times", A AP("minus", B)), "t_a*(-t_b)");
    EXPECT_CALC(AP("times", A B C "<cn>0.5</cn>"), "t_a*t_b*t_c*0.5");
    EXPECT_CALC(AP("divide", A AP("times", B C)), "t_a/(t_b*t_c)");
    EXPECT_CALC(AP("divide", AP("times", A B) C), "t_a*t_b/t_c");
    EXPECT_CALC(AP("divide", AP("plus", A B) C), "(t_a + t_b)/t_c");
    EXPECT_CALC(AP("power", AP("minus", A) "<cn>2</cn>"), "(-t_a)^2");
    EXPECT_CALC(AP("minus", AP("power", A "<cn>2</cn>")), "-t_a^2");
    EXPECT_CALC(AP("power", A AP("power", B C)), "t_a^(t_b^t_c)");
    EXPECT_CALC(AP("power", AP("power", A B) C), "(t_a^t_b)^t_c");
    EXPECT_CALC(AP("power", A "<cn>-0.5</cn>"), "t_a^(-0.5)");
    EXPECT_CALC("<cn> 1.5e3 </cn>", "1500");
    EXPECT_CALC("<cn>+1.0</cn>", "1");
    EXPECT_CALC("<cn>1e-20</cn>", "1e-20");
    EXPECT_CALC("<cn type=\"integer\">7</cn>", "7");
    EXPECT_CALC("<cn type=\"e-notation\">1.5<sep/>3</cn>", "1500");
    EXPECT_CALC("<cn type=\"rational\">1<sep/>4</cn>", "0.25");
    EXPECT_CALC("<pi/>", "pi");
    EXPECT_CALC(AP("times", "<cn>2</cn><pi/>"), "2*pi");
    EXPECT_CALC("<ci> a </ci>", "t_a");
}

static void test_functions(void)
{
    EXPECT_CALC(AP("abs", A), "abs(t_a)");
    EXPECT_CALC(AP("sqrt", A), "sqrt(t_a)");
    EXPECT_CALC(AP("root", A), "sqrt(t_a)");
    EXPECT_CALC("<apply><root/><degree><cn>3</cn></degree>" A "</apply>", "t_a^(1/3)");
    EXPECT_CALC(AP("exp", A), "exp(t_a)");
    EXPECT_CALC(AP("ln", A), "log(t_a)");
    EXPECT_CALC(AP("log", A), "log(t_a)/log(10)");
    EXPECT_CALC("<apply><log/><logbase><cn>2</cn></logbase>" A "</apply>", "log(t_a)/log(2)");
    EXPECT_CALC(AP("sin", A), "sin(t_a)");
    EXPECT_CALC(AP("cos", A), "cos(t_a)");
    EXPECT_CALC(AP("tan", A), "tan(t_a)");
    EXPECT_CALC(AP("arcsin", A), "asin(t_a)");
    EXPECT_CALC(AP("arccos", A), "acos(t_a)");
    EXPECT_CALC(AP("arctan", A), "atan(t_a)");
    EXPECT_CALC("<apply><csymbol definitionURL=\"http://daveml.org/function_spaces.html#atan2\" "
                "encoding=\"text\"> atan2 </csymbol>" A B "</apply>",
                "atan2(t_a, t_b)");
    EXPECT_CALC(AP("min", A B C), "min(min(t_a, t_b), t_c)");
    EXPECT_CALC(AP("max", A B), "max(t_a, t_b)");
    EXPECT_CALC(AP("max", A), "t_a");
    EXPECT_CALC(AP("floor", A), "floor(t_a)");
    EXPECT_CALC(AP("ceiling", A), "ceil(t_a)");
    EXPECT_CALC(AP("sin", AP("plus", A B)), "sin(t_a + t_b)");
}

static void test_logic(void)
{
    /* relations and logic used as numbers are 1 or 0 */
    EXPECT_CALC(AP("lt", A B), "if(t_a < t_b, 1, 0)");
    EXPECT_CALC(AP("leq", A B), "if(t_a <= t_b, 1, 0)");
    EXPECT_CALC(AP("gt", A B), "if(t_a > t_b, 1, 0)");
    EXPECT_CALC(AP("geq", A B), "if(t_a >= t_b, 1, 0)");
    EXPECT_CALC(AP("eq", A "<cn>1</cn>"), "if(t_a < 1, 0, if(t_a > 1, 0, 1))");
    EXPECT_CALC(AP("neq", A "<cn>1</cn>"), "if(t_a < 1, 1, if(t_a > 1, 1, 0))");
    EXPECT_CALC(AP("not", AP("lt", A B)), "if(t_a < t_b, 0, 1)");
    EXPECT_CALC(AP("and", AP("lt", A B) AP("gt", A C)), "if(t_a < t_b, if(t_a > t_c, 1, 0), 0)");
    EXPECT_CALC(AP("or", AP("lt", A B) AP("gt", A C)), "if(t_a < t_b, 1, if(t_a > t_c, 1, 0))");
    EXPECT_CALC(AP("times", "<cn>2</cn>" AP("gt", A B)), "2*if(t_a > t_b, 1, 0)");

    /* piecewise, written bare or (as DAVE-ML files do) inside an apply */
    const char *pw = "<piecewise><piece>" AP("minus", A) AP("lt", A "<cn>0</cn>") "</piece>"
                     "<otherwise>" A "</otherwise></piecewise>";
    EXPECT_CALC(pw, "if(t_a < 0, -t_a, t_a)");
    char wrapped[1024];
    snprintf(wrapped, sizeof wrapped, "<apply>%s</apply>", pw);
    EXPECT_CALC(wrapped, "if(t_a < 0, -t_a, t_a)");
    EXPECT_CALC("<piecewise><piece>" B AP("gt", A "<cn>1</cn>") "</piece><piece>" C
                AP("lt", A "<cn>-1</cn>") "</piece><otherwise><cn>0</cn></otherwise></piecewise>",
                "if(t_a > 1, t_b, if(t_a < -1, t_c, 0))");
    EXPECT_CALC(AP("plus", "<cn>1</cn><piecewise><piece>" B AP("gt", A "<cn>1</cn>") "</piece><otherwise>" C
                           "</otherwise></piecewise>"),
                "1 + if(t_a > 1, t_b, t_c)");
    /* compound conditions: the branch needed twice is a name, so it is repeated */
    EXPECT_CALC("<piecewise><piece>" B AP("and", AP("gt", A "<cn>0</cn>") AP("lt", A "<cn>1</cn>"))
                "</piece><otherwise>" C "</otherwise></piecewise>",
                "if(t_a > 0, if(t_a < 1, t_b, t_c), t_c)");
    EXPECT_CALC("<piecewise><piece>" B AP("eq", A "<cn>0</cn>") "</piece><otherwise>" C
                "</otherwise></piecewise>",
                "if(t_a < 0, t_c, if(t_a > 0, t_c, t_b))");
    EXPECT_CALC("<piecewise><piece>" B AP("not", AP("or", AP("gt", A "<cn>0</cn>") AP("lt", B "<cn>1</cn>")))
                "</piece><otherwise>" C "</otherwise></piecewise>",
                "if(t_a > 0, t_c, if(t_b < 1, t_c, t_b))");

    /* a long branch needed twice becomes a helper definition instead of being copied */
    const char *longer = AP("plus", AP("times", A B) AP("times", B C) AP("times", A C) AP("sin", A));
    char body[4096];
    snprintf(body, sizeof body,
             "<variableDef name=\"x\" varID=\"x\" units=\"\"><calculation><math>"
             "<piecewise><piece><cn>1</cn>%s</piece><otherwise>%s</otherwise></piecewise>"
             "</math></calculation></variableDef>\n",
             AP("and", AP("gt", A "<cn>0</cn>") AP("lt", B "<cn>1</cn>")), longer);
    result r = run(body);
    CHECK(r.rc == 0 && !strcmp(line_with(r.text, "let t_x_part1 ="),
                               "let t_x_part1 = t_a*t_b + t_b*t_c + t_a*t_c + sin(t_a)"),
          "helper definition: %s%s", r.text, r.diag);
    CHECK(!strcmp(line_with(r.text, "let t_x ="), "let t_x = if(t_a > 0, if(t_b < 1, 1, t_x_part1), t_x_part1)"),
          "use of the helper: %s", r.text);
    result_free(&r);

    /* MathML quotient truncates toward zero: the quotient needs floor below, ceil above zero */
    EXPECT_CALC(AP("quotient", A "<cn>5</cn>"), "if(t_x_part1 < 0, ceil(t_x_part1), floor(t_x_part1))");
}

static void test_variables(void)
{
    result r = run("<variableDef name=\"lim\" varID=\"lim\" units=\"deg\" minValue=\"-1\" maxValue=\"+2.5\">"
                   "<calculation><math>" AP("times", "<cn>2</cn>" A) "</math></calculation><isOutput/>"
                   "</variableDef>\n"
                   "<variableDef name=\"lo\" varID=\"lo\" units=\"\" minValue=\"0\">\n"
                   "<calculation><math>" A "</math></calculation></variableDef>\n"
                   "<variableDef name=\"hi\" varID=\"hi\" units=\"\" maxValue=\"0\">\n"
                   "<calculation><math>" A "</math></calculation></variableDef>\n"
                   "<variableDef name=\"odd-name\" varID=\"odd-name.v\" units=\"ft,s\" initialValue=\"0.25\"/>\n");
    CHECK(r.rc == 0, "limits: %s", r.diag);
    CHECK(!strcmp(line_with(r.text, "let t_lim ="), "let t_lim = min(max(2*t_a, -1), 2.5) [deg]"), "%s",
          r.text);
    CHECK(!strcmp(line_with(r.text, "let t_lo ="), "let t_lo = max(t_a, 0)"), "%s", r.text);
    CHECK(!strcmp(line_with(r.text, "let t_hi ="), "let t_hi = min(t_a, 0)"), "%s", r.text);
    CHECK(!strcmp(line_with(r.text, "let t_a ="), "let t_a = 1"), "%s", r.text);
    /* names are sanitised; a unit may not contain the model language's separators */
    CHECK(!strcmp(line_with(r.text, "let t_odd_name_v ="), "let t_odd_name_v = 0.25 [ft_s]"), "%s", r.text);
    /* each line of text comes from the line of its variableDef */
    int found = 0;
    for (int k = 0, off = 0; k < r.nlines; k++) {
        if (!strncmp(r.text + off, "let t_hi =", 10))
            found = r.lines[k];
        off += (int)(strchr(r.text + off, '\n') - (r.text + off)) + 1;
    }
    CHECK(found == HEADER_LINES + 4, "line map: t_hi from line %d, expected %d", found, HEADER_LINES + 4);
    result_free(&r);

    /* bindings: inputs take model expressions; unbound inputs need an initialValue */
    const char *body = "<variableDef name=\"in\" varID=\"in\" units=\"\"><isInput/></variableDef>\n"
                       "<variableDef name=\"out\" varID=\"out\" units=\"\"><calculation><math>"
                       AP("times", "<ci>in</ci>" A) "</math></calculation></variableDef>\n";
    const char *names[] = {"in", "a"}, *exprs[] = {"alpha*180/pi", "q + 1"};
    r = run_bound(body, 1, 2, names, exprs);
    CHECK(r.rc == 0, "bindings: %s", r.diag);
    CHECK(!strcmp(line_with(r.text, "let t_in ="), "let t_in = (alpha*180/pi)"), "%s", r.text);
    CHECK(!strcmp(line_with(r.text, "let t_a ="), "let t_a = (q + 1)"), "%s", r.text);
    CHECK(!strcmp(line_with(r.text, "let t_out ="), "let t_out = t_in*t_a"), "%s", r.text);
    result_free(&r);

    r = run_bound(body, 1, 0, NULL, NULL);
    CHECK(r.rc == -1 && strstr(r.diag, "model.aero:7:3: error: DAVE-ML input 'in' of ") &&
              strstr(r.diag, "has no initialValue and is not bound here"),
          "unbound input: %s", r.diag);
    result_free(&r);
    const char *bad_names[] = {"nosuch", "out"}, *bad_exprs[] = {"1", "2"};
    r = run_bound(body, 1, 2, bad_names, bad_exprs);
    CHECK(r.rc == -1 && strstr(r.diag, "model.aero:7:3: error: 'nosuch' is not a variable of "),
          "unknown binding: %s", r.diag);
    CHECK(strstr(r.diag, "model.aero:7:3: error: 'out' is computed by ") != NULL, "computed binding: %s",
          r.diag);
    result_free(&r);
}

#define BP_ALPHA "<breakpointDef bpID=\"ALPHA\"><bpVals>-10, 0, 10, 20</bpVals></breakpointDef>\n"
#define BP_MACH "<breakpointDef bpID=\"MACH\"><bpVals>0.2 0.6</bpVals></breakpointDef>\n"

static void test_tables(void)
{
    /* a 2-D table, last breakpoint set fastest, looked up with clamping limits and extrapolation */
    result r = run("<variableDef name=\"cl\" varID=\"cl\" units=\"nd\"><isOutput/></variableDef>\n"
                   "<variableDef name=\"cm\" varID=\"cm\" units=\"\"/>\n"
                   "<variableDef name=\"cn\" varID=\"cn\" units=\"\"/>\n"
                   BP_ALPHA BP_MACH
                   "<griddedTableDef gtID=\"CL_T\"><breakpointRefs><bpRef bpID=\"MACH\"/><bpRef bpID=\"ALPHA\"/>"
                   "</breakpointRefs><dataTable>1,2,3,4, <!-- comment -->\n5,6,7,8,</dataTable></griddedTableDef>\n"
                   "<function name=\"CL\"><independentVarRef varID=\"b\" min=\"0.3\" max=\"0.9\" extrapolate=\"neither\"/>"
                   "<independentVarRef varID=\"a\" extrapolate=\"both\"/><dependentVarRef varID=\"cl\"/>"
                   "<functionDefn><griddedTableRef gtID=\"CL_T\"/></functionDefn></function>\n"
                   "<function name=\"CM\"><independentVarRef varID=\"b\" extrapolate=\"both\"/>"
                   "<independentVarRef varID=\"a\" min=\"-20\" max=\"15\" extrapolate=\"min\"/><dependentVarRef varID=\"cm\"/>"
                   "<functionDefn><griddedTableRef gtID=\"CL_T\"/></functionDefn></function>\n"
                   "<function name=\"CN\"><independentVarRef varID=\"c\" interpolate=\"cubicSpline\" extrapolate=\"max\"/>"
                   "<dependentVarRef varID=\"cn\"/><functionDefn><griddedTable><breakpointRefs><bpRef bpID=\"ALPHA\"/>"
                   "</breakpointRefs><dataTable>0 1 4 9</dataTable></griddedTable></functionDefn></function>\n");
    CHECK(r.rc == 0, "tables: %s", r.diag);
    CHECK(!strcmp(line_with(r.text, "breakpoints t_ALPHA ="), "breakpoints t_ALPHA = [-10, 0, 10, 20]"), "%s",
          r.text);
    CHECK(!strcmp(line_with(r.text, "breakpoints t_MACH ="), "breakpoints t_MACH = [0.2, 0.6]"), "%s", r.text);
    CHECK(strstr(r.text, "table t_CL_T(t_MACH clamp, t_ALPHA linear) = [1, 2, 3, 4,\n    5, 6, 7, 8]\n") != NULL,
          "%s", r.text);
    /* the second use extrapolates differently, so it is a second table statement */
    CHECK(strstr(r.text, "table t_CL_T_v2(t_MACH linear, t_ALPHA linear) = [1, 2, 3, 4,\n    5, 6, 7, 8]\n") != NULL,
          "%s", r.text);
    CHECK(strstr(r.text, "table t_cn_table(t_ALPHA linear) cubic = [0, 1, 4, 9]\n") != NULL, "%s", r.text);
    CHECK(strstr(r.diag, "warning: interpolate=\"cubicSpline\": aerolin's cubic tables are C1 Hermite") != NULL,
          "cubicSpline warning: %s", r.diag);
    /* min 0.3 limits the clamped Mach argument (0.9 is beyond its last breakpoint); alpha extrapolates */
    CHECK(!strcmp(line_with(r.text, "let t_cl ="), "let t_cl = t_CL_T(max(t_b, 0.3), t_a) [nd]"), "%s", r.text);
    /* Mach extrapolates both ways; alpha extrapolate="min": linear below, held at the limit 15 above */
    CHECK(!strcmp(line_with(r.text, "let t_cm ="), "let t_cm = t_CL_T_v2(t_b, min(max(t_a, -20), 15))"), "%s",
          r.text);
    /* extrapolate="max": linear above, held at the first breakpoint below */
    CHECK(!strcmp(line_with(r.text, "let t_cn ="), "let t_cn = t_cn_table(max(t_c, -10))"), "%s", r.text);
    result_free(&r);

    /* the simple form: independentVarPts + dependentVarPts */
    r = run("<variableDef name=\"CL\" varID=\"cl\" units=\"\"/>\n"
            "<function name=\"CL\"><independentVarPts varID=\"a\">-4.0,0.,4.0</independentVarPts>"
            "<dependentVarPts varID=\"cl\">0.0,0.2,0.4</dependentVarPts></function>\n");
    CHECK(r.rc == 0, "simple function: %s", r.diag);
    CHECK(!strcmp(line_with(r.text, "breakpoints t_cl_bp1 ="), "breakpoints t_cl_bp1 = [-4, 0, 4]"), "%s", r.text);
    CHECK(!strcmp(line_with(r.text, "table t_cl_table("), "table t_cl_table(t_cl_bp1 clamp) = [0, 0.2, 0.4]"),
          "%s", r.text);
    CHECK(!strcmp(line_with(r.text, "let t_cl ="), "let t_cl = t_cl_table(t_a)"), "%s", r.text);
    result_free(&r);
}

static void test_errors(void)
{
    /* an unsupported element is named with its line; nothing is dropped silently */
    EXPECT_ERROR("<variableDef name=\"x\" varID=\"x\" units=\"\">\n<calculation><math>\n"
                 "<apply><sinh/>" A "</apply></math></calculation></variableDef>\n",
                 HEADER_LINES + 3, "MathML operator <sinh> is not supported");
    EXPECT_ERROR("<variableDef name=\"x\" varID=\"x\" units=\"\"><calculation><math>\n\n"
                 "<apply><plus/>" A "<ci>nosuch</ci></apply></math></calculation></variableDef>\n",
                 HEADER_LINES + 3, "<ci>nosuch</ci>: no variableDef has varID 'nosuch'");
    EXPECT_ERROR("<variableDef name=\"x\" varID=\"x\" units=\"\"><calculation><math>\n"
                 "<piecewise><piece>" A AP("lt", A B) "</piece></piecewise></math></calculation></variableDef>\n",
                 HEADER_LINES + 2, "<piecewise> without <otherwise> is not supported");
    EXPECT_ERROR("<variableDef name=\"x\" varID=\"x\" units=\"\"><calculation><math>\n"
                 "<piecewise><piece>" A A "</piece><otherwise>" B "</otherwise></piecewise></math></calculation>"
                 "</variableDef>\n",
                 HEADER_LINES + 2, "<ci> used as a condition");
    EXPECT_ERROR("<variableDef name=\"x\" varID=\"x\" units=\"\"><calculation><math>"
                 AP("divide", A) "</math></calculation></variableDef>\n",
                 HEADER_LINES + 1, "<divide> takes 2 operands, not 1");
    EXPECT_ERROR("<variableDef name=\"x\" varID=\"x\" units=\"\"><calculation><math><cn>1e999</cn></math>"
                 "</calculation></variableDef>\n",
                 HEADER_LINES + 1, "<cn>: '1e999' is not a finite number");
    EXPECT_ERROR("<variableDef name=\"x\" varID=\"x\" units=\"\"><calculation><math><cn>nan</cn></math>"
                 "</calculation></variableDef>\n",
                 HEADER_LINES + 1, "<cn>: 'nan' is not a finite number");
    EXPECT_ERROR("<variableDef name=\"x\" varID=\"x\" units=\"\">\n<isWeird/></variableDef>\n", HEADER_LINES + 2,
                 "<isWeird> inside <variableDef> is not supported");
    EXPECT_ERROR("\n<trimShot/>\n", HEADER_LINES + 2, "<trimShot> is not a DAVE-ML element aerolin knows");
    EXPECT_ERROR("<variableDef name=\"x\" varID=\"x\" units=\"\" minValue=\"low\"/>\n", HEADER_LINES + 1,
                 "minValue=\"low\" is not a finite number");
    EXPECT_ERROR("<variableDef name=\"a\" varID=\"a\" units=\"\"/>\n", HEADER_LINES + 1,
                 "a second variableDef with varID 'a' (the first is at line 4)");
    EXPECT_ERROR("<variableDef name=\"x\" varID=\"a-x\" units=\"\" initialValue=\"0\"/>\n"
                 "<variableDef name=\"y\" varID=\"a_x\" units=\"\" initialValue=\"0\"/>\n",
                 HEADER_LINES + 2, "variableDef 'a_x' becomes 't_a_x', which is already the name of something "
                                   "defined at line 7");

    /* ungridded tables: refused clearly, at the element */
    EXPECT_ERROR("<variableDef name=\"y\" varID=\"y\" units=\"\"/>\n"
                 "<ungriddedTableDef utID=\"U\">\n<dataPoint>1 2 3</dataPoint></ungriddedTableDef>\n"
                 "<function name=\"F\"><independentVarRef varID=\"a\"/><dependentVarRef varID=\"y\"/>\n"
                 "<functionDefn><ungriddedTableRef utID=\"U\"/></functionDefn></function>\n",
                 HEADER_LINES + 2, "<ungriddedTableDef>: ungridded tables are not supported by aerolin");
    EXPECT_ERROR("<variableDef name=\"y\" varID=\"y\" units=\"\"/>\n"
                 "<function name=\"F\"><independentVarRef varID=\"a\"/><dependentVarRef varID=\"y\"/>\n"
                 "<functionDefn>\n<ungriddedTable><dataPoint>1 2</dataPoint></ungriddedTable></functionDefn></function>\n",
                 HEADER_LINES + 4, "<ungriddedTable>: ungridded tables are not supported by aerolin");

    /* bad tables */
    EXPECT_ERROR("<breakpointDef bpID=\"BP\">\n<bpVals>0 1 1 2</bpVals></breakpointDef>\n", HEADER_LINES + 2,
                 "breakpoints must be strictly increasing: value 3 (1) follows 1");
    EXPECT_ERROR("<breakpointDef bpID=\"BP\">\n<bpVals>5</bpVals></breakpointDef>\n", HEADER_LINES + 2,
                 "<bpVals> holds 1 breakpoint; aerolin's tables need at least 2 per dimension");
    EXPECT_ERROR(BP_MACH "<griddedTableDef gtID=\"T6\"><breakpointRefs><bpRef bpID=\"MACH\"/><bpRef bpID=\"MACH\"/>"
                 "<bpRef bpID=\"MACH\"/><bpRef bpID=\"MACH\"/><bpRef bpID=\"MACH\"/>\n<bpRef bpID=\"MACH\"/>"
                 "</breakpointRefs><dataTable>1</dataTable></griddedTableDef>\n",
                 HEADER_LINES + 3, "table 'T6' has more than 5 dimensions, the most aerolin's tables have");
    EXPECT_ERROR("<breakpointDef bpID=\"BP\"><bpVals>0 1 x</bpVals></breakpointDef>\n", HEADER_LINES + 1,
                 "<bpVals>: 'x' is not a finite number");
    EXPECT_ERROR(BP_ALPHA BP_MACH "<griddedTableDef gtID=\"T\"><breakpointRefs><bpRef bpID=\"MACH\"/>"
                 "<bpRef bpID=\"ALPHA\"/></breakpointRefs>\n<dataTable>1 2 3 4 5 6 7</dataTable></griddedTableDef>\n",
                 HEADER_LINES + 4, "table 'T' has 7 values; its breakpoint sets (2 x 4) need 8");
    EXPECT_ERROR(BP_ALPHA "<griddedTableDef gtID=\"T\"><breakpointRefs>\n<bpRef bpID=\"NOPE\"/></breakpointRefs>"
                 "<dataTable>1 2 3 4</dataTable></griddedTableDef>\n",
                 HEADER_LINES + 3, "<bpRef bpID=\"NOPE\">: no breakpointDef has that bpID");
    EXPECT_ERROR("<variableDef name=\"y\" varID=\"y\" units=\"\"/>\n" BP_ALPHA
                 "<griddedTableDef gtID=\"T\"><breakpointRefs><bpRef bpID=\"ALPHA\"/></breakpointRefs>"
                 "<dataTable>1 2 3 4</dataTable></griddedTableDef>\n"
                 "<function name=\"F\"><independentVarRef varID=\"a\"/><independentVarRef varID=\"b\"/>"
                 "<dependentVarRef varID=\"y\"/><functionDefn><griddedTableRef gtID=\"T\"/></functionDefn></function>\n",
                 HEADER_LINES + 4, "function 'F' has 2 independent variables but its table has 1 breakpoint set");
    EXPECT_ERROR("<variableDef name=\"y\" varID=\"y\" units=\"\"/>\n" BP_ALPHA
                 "<function name=\"F\">\n<independentVarRef varID=\"a\" interpolate=\"discrete\"/>"
                 "<dependentVarRef varID=\"y\"/><functionDefn><griddedTable><breakpointRefs><bpRef bpID=\"ALPHA\"/>"
                 "</breakpointRefs><dataTable>1 2 3 4</dataTable></griddedTable></functionDefn></function>\n",
                 HEADER_LINES + 4, "interpolate=\"discrete\" is not supported (linear or cubicSpline)");
    EXPECT_ERROR("<variableDef name=\"y\" varID=\"y\" units=\"\"><calculation><math>" A "</math></calculation>"
                 "</variableDef>\n" BP_ALPHA
                 "<function name=\"F\"><independentVarRef varID=\"a\"/>"
                 "<dependentVarRef varID=\"y\"/><functionDefn><griddedTable><breakpointRefs><bpRef bpID=\"ALPHA\"/>"
                 "</breakpointRefs><dataTable>1 2 3 4</dataTable></griddedTable></functionDefn></function>\n",
                 HEADER_LINES + 3, "function defines 'y', which already has a <calculation> (line 7)");

    /* not XML, not DAVE-ML, no file */
    expect_error("<DAVEfunc>\n<variableDef name=\"a\" varID=\"a\">\n</DAVEfunc>\n", 0, -3,
                 "Opening and ending tag mismatch", __LINE__);
    expect_error("<?xml version=\"1.0\"?>\n<html/>\n", 0, 2, "not a DAVE-ML file: the root element is <html>",
                 __LINE__);
    aero_diag d;
    FILE *df = tmpfile();
    aero_diag_init(&d, df);
    char *text = NULL;
    int *lines = NULL, nlines = 0;
    int rc = aero_daveml_translate("/nonexistent/x.dml", "t", 0, NULL, NULL, NULL, &d, &text, &lines, &nlines,
                                   NULL);
    char *msg = slurp(df);
    CHECK(rc == -1 && strstr(msg, "/nonexistent/x.dml: error: cannot read the DAVE-ML file"), "%s", msg);
    free(msg);
    fclose(df);
    /* a prefix must be an identifier */
    result r = {0};
    snprintf(r.path, sizeof r.path, "%s", write_doc("", 1));
    df = tmpfile();
    aero_diag_init(&d, df);
    rc = aero_daveml_translate(r.path, "2x", 0, NULL, NULL, NULL, &d, &text, &lines, &nlines, NULL);
    msg = slurp(df);
    CHECK(rc == -1 && strstr(msg, "'2x' cannot prefix the names of a DAVE-ML file"), "%s", msg);
    free(msg);
    fclose(df);
}

static void test_info(void)
{
    /* check cases: signals by name (an input signal means the input when names are shared) or varID */
    const char *body =
        "<variableDef name=\"alt\" varID=\"alt_ft\" units=\"ft\"><isInput/></variableDef>\n"
        "<variableDef name=\"alt\" varID=\"alt_m\" units=\"m\"><calculation><math>"
        AP("times", "<ci>alt_ft</ci><cn>0.3048</cn>") "</math></calculation></variableDef>\n"
        "<variableDef name=\"out\" varID=\"y\" units=\"\"><calculation><math><ci>alt_m</ci></math></calculation>"
        "<isOutput/></variableDef>\n"
        "<checkData><staticShot name=\"one\">\n"
        "<checkInputs><signal><signalName>alt</signalName><signalUnits>ft</signalUnits><signalValue>1000"
        "</signalValue></signal></checkInputs>\n"
        "<internalValues><signal><varID>alt_m</varID><signalValue>304.8</signalValue></signal></internalValues>\n"
        "<checkOutputs><signal><signalName>out</signalName><signalUnits>m</signalUnits><signalValue>304.8"
        "</signalValue><tol>1e-6</tol></signal></checkOutputs></staticShot></checkData>\n";
    aero_diag d;
    FILE *df = tmpfile();
    aero_diag_init(&d, df);
    aero_daveml_info info;
    int rc = aero_daveml_read_info(write_doc(body, 1), &d, &info);
    char *msg = slurp(df);
    CHECK(rc == 0, "info: %s", msg);
    if (rc == 0) {
        CHECK(info.nvar == 6 && info.nshot == 1, "nvar %d nshot %d", info.nvar, info.nshot);
        CHECK(info.vars[3].role == AERO_DML_INPUT && info.vars[3].is_input && info.vars[4].role == AERO_DML_COMPUTED &&
                  info.vars[5].is_output,
              "roles");
        CHECK(info.vars[0].has_initial && info.vars[0].initial == 1 && !info.vars[0].is_input, "constant a");
        const aero_daveml_shot *s = &info.shots[0];
        CHECK(!strcmp(s->name, "one") && s->nin == 1 && s->nout == 1 && s->ninternal == 1, "shot counts");
        CHECK(s->in[0].var == 3 && s->in[0].value == 1000, "input resolved to alt_ft");
        CHECK(s->internal[0].var == 4 && s->internal[0].value == 304.8 && !s->internal[0].has_tol, "internal");
        CHECK(s->out[0].var == 5 && s->out[0].has_tol && s->out[0].tol == 1e-6, "output");
    }
    aero_daveml_info_free(&info);
    free(msg);
    fclose(df);
}

/* aerolin verify on a small file of our own with one right and one wrong expected value. */
static void test_verify_failure(const char *dir)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/wrong_expected.dml", dir);
    FILE *out = tmpfile(), *err = tmpfile();
    aero_verify_options opt = {0};
    opt.out = out;
    opt.err = err;
    int p = -1, f = -1;
    int rc = aero_verify_file(path, &opt, &p, &f);
    char *report = slurp(out), *diag = slurp(err);
    CHECK(rc == 1 && p == 2 && f == 2, "wrong_expected: rc %d, %d passed, %d failed\n%s%s", rc, p, f, report,
          diag);
    CHECK(strstr(report, "2 passed, 2 failed\n") != NULL, "closing line:\n%s", report);
    /* y = 2*x + 1 at x = 2 is 5, the file says 5.5 with tol 0.1: error 0.5 */
    CHECK(strstr(report, "FAIL 2 wrong output") && strstr(report, "worst y: |error| 0.5, tol 0.1"),
          "failing shot line:\n%s", report);
    CHECK(strstr(report, "pass 1 right") != NULL, "passing shot line:\n%s", report);
    /* an internal value is compared too (at the shot's largest output tolerance) */
    CHECK(strstr(report, "FAIL 3 wrong internal") && strstr(report, "worst twox (internal): |error| 1, tol 0.1"),
          "internal value:\n%s", report);
    /* a constant input the check case sets is an input of the verification model */
    CHECK(strstr(report, "pass 4 offset set") != NULL, "input with initialValue:\n%s", report);
    free(report);
    free(diag);
    fclose(out);
    fclose(err);
}

/* --verify FILE NPASS [NFAIL [TEXT ...]]: verify FILE; NPASS shots must pass and NFAIL (default 0)
 * fail, and the report must contain every TEXT (to pin down which value of which shot fails). */
static int verify_file(int argc, char **argv)
{
    const char *path = argv[0];
    int want_pass = atoi(argv[1]), want_fail = argc > 2 ? atoi(argv[2]) : 0;
    FILE *out = tmpfile();
    aero_verify_options opt = {0};
    opt.out = out;
    int p = -1, f = -1;
    int rc = aero_verify_file(path, &opt, &p, &f);
    char *report = slurp(out);
    fclose(out);
    fputs(report, stdout);
    int ok = rc == (want_fail ? 1 : 0) && p == want_pass && f == want_fail;
    for (int k = 3; k < argc; k++) {
        if (!strstr(report, argv[k])) {
            printf("missing from the report: %s\n", argv[k]);
            ok = 0;
        }
    }
    printf("%s: expected %d passed, %d failed: %s\n", path, want_pass, want_fail, ok ? "ok" : "MISMATCH");
    free(report);
    return ok ? 0 : 1;
}

/* --refuse FILE TEXT...: verify must fail before running any shot, saying every TEXT. */
static int refuse_file(int argc, char **argv)
{
    FILE *out = tmpfile(), *err = tmpfile();
    aero_verify_options opt = {0};
    opt.out = out;
    opt.err = err;
    int p = -1, f = -1;
    int rc = aero_verify_file(argv[0], &opt, &p, &f);
    char *diag = slurp(err), *report = slurp(out);
    fclose(out);
    fclose(err);
    fputs(diag, stdout);
    int ok = rc == 1 && p == 0 && f == 0 && report[0] == '\0';
    for (int k = 1; k < argc; k++) {
        if (!strstr(diag, argv[k])) {
            printf("missing from the messages: %s\n", argv[k]);
            ok = 0;
        }
    }
    printf("%s: refused: %s\n", argv[0], ok ? "ok" : "MISMATCH");
    free(diag);
    free(report);
    return ok ? 0 : 1;
}

int main(int argc, char **argv)
{
    if (argc >= 4 && !strcmp(argv[1], "--refuse"))
        return refuse_file(argc - 2, argv + 2);
    if (argc >= 4 && !strcmp(argv[1], "--verify"))
        return verify_file(argc - 2, argv + 2);
    const char *cases = argc == 3 && !strcmp(argv[1], "--cases") ? argv[2] : NULL;
    const char *tmp = getenv("TMPDIR");
    snprintf(tmpdir, sizeof tmpdir, "%s/daveml-test-XXXXXX", tmp && *tmp && strlen(tmp) < 200 ? tmp : "/tmp");
    if (!mkdtemp(tmpdir)) {
        perror("mkdtemp");
        return 2;
    }
    test_arithmetic();
    test_functions();
    test_logic();
    test_variables();
    test_tables();
    test_errors();
    test_info();
    if (cases)
        test_verify_failure(cases);
    for (int k = 1; k <= nfiles; k++) {
        char path[512];
        snprintf(path, sizeof path, "%s/doc%d.dml", tmpdir, k);
        unlink(path);
    }
    rmdir(tmpdir);
    printf("%d passed, %d failed\n", npass, nfail);
    return nfail ? 1 : 0;
}
