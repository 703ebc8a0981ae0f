/* test_json.c - the JSON report parses back (strict mini parser), has the documented keys and exact numbers. */
#include "aerolin.h"
#include "rt_test.h"
#include "toy_model.h"

#include <ctype.h>
#include <stdlib.h>

/* ---- a strict little JSON parser into a node pool -------------------------- */

enum { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ };
typedef struct jnode {
    int type;
    double num;
    char str[64];   /* string value, or the member key for object members */
    char key[64];
    int first, next; /* child list, -1 terminated */
} jnode;

static jnode pool[4096];
static int npool;
static const char *cur;
static int parse_error;

static void ws_skip(void)
{
    while (*cur == ' ' || *cur == '\n' || *cur == '\t' || *cur == '\r')
        cur++;
}

static int new_node(int type)
{
    if (npool >= (int)(sizeof pool / sizeof pool[0])) {
        parse_error = 1;
        return 0;
    }
    jnode *n = &pool[npool];
    memset(n, 0, sizeof *n);
    n->type = type;
    n->first = n->next = -1;
    return npool++;
}

static int parse_string(char *out, size_t size)
{
    if (*cur != '"')
        return parse_error = 1, 0;
    cur++;
    size_t len = 0;
    while (*cur && *cur != '"') {
        char c = *cur++;
        if ((unsigned char)c < 0x20)
            return parse_error = 1, 0;
        if (c == '\\') {
            char e = *cur++;
            if (e == 'u') {
                for (int k = 0; k < 4; k++)
                    if (!isxdigit((unsigned char)*cur++))
                        return parse_error = 1, 0;
                c = '?';
            } else if (strchr("\"\\/bfnrt", e) && e) {
                c = e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e;
            } else {
                return parse_error = 1, 0;
            }
        }
        if (len + 1 < size)
            out[len++] = c;
    }
    if (*cur != '"')
        return parse_error = 1, 0;
    cur++;
    out[len] = '\0';
    return 1;
}

static int parse_value(void);

static int parse_members(int parent, int object)
{
    int last = -1;
    ws_skip();
    if (*cur == (object ? '}' : ']')) {
        cur++;
        return 1;
    }
    for (;;) {
        char key[64] = "";
        ws_skip();
        if (object) {
            if (!parse_string(key, sizeof key))
                return 0;
            ws_skip();
            if (*cur++ != ':')
                return parse_error = 1, 0;
        }
        int child = parse_value();
        if (parse_error)
            return 0;
        snprintf(pool[child].key, sizeof pool[child].key, "%s", key);
        if (last < 0)
            pool[parent].first = child;
        else
            pool[last].next = child;
        last = child;
        ws_skip();
        if (*cur == ',') {
            cur++;
            continue;
        }
        if (*cur++ != (object ? '}' : ']'))
            return parse_error = 1, 0;
        return 1;
    }
}

static int parse_value(void)
{
    ws_skip();
    int n;
    if (*cur == '{') {
        cur++;
        n = new_node(J_OBJ);
        parse_members(n, 1);
    } else if (*cur == '[') {
        cur++;
        n = new_node(J_ARR);
        parse_members(n, 0);
    } else if (*cur == '"') {
        n = new_node(J_STR);
        parse_string(pool[n].str, sizeof pool[n].str);
    } else if (strncmp(cur, "null", 4) == 0) {
        cur += 4;
        n = new_node(J_NULL);
    } else if (strncmp(cur, "true", 4) == 0 || strncmp(cur, "false", 5) == 0) {
        cur += *cur == 't' ? 4 : 5;
        n = new_node(J_BOOL);
    } else {
        /* JSON number grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)? */
        const char *s = cur;
        if (*cur == '-')
            cur++;
        if (*cur == '0')
            cur++;
        else if (isdigit((unsigned char)*cur))
            while (isdigit((unsigned char)*cur))
                cur++;
        else
            return parse_error = 1, 0;
        if (*cur == '.') {
            cur++;
            if (!isdigit((unsigned char)*cur))
                return parse_error = 1, 0;
            while (isdigit((unsigned char)*cur))
                cur++;
        }
        if (*cur == 'e' || *cur == 'E') {
            cur++;
            if (*cur == '+' || *cur == '-')
                cur++;
            if (!isdigit((unsigned char)*cur))
                return parse_error = 1, 0;
            while (isdigit((unsigned char)*cur))
                cur++;
        }
        n = new_node(J_NUM);
        pool[n].num = strtod(s, NULL);
    }
    return n;
}

static int parse_document(const char *text)
{
    npool = 0;
    parse_error = 0;
    cur = text;
    int root = parse_value();
    ws_skip();
    if (*cur != '\0')
        parse_error = 1;
    return parse_error ? -1 : root;
}

static int member(int obj, const char *key)
{
    for (int c = pool[obj].first; c >= 0; c = pool[c].next)
        if (strcmp(pool[c].key, key) == 0)
            return c;
    return -1;
}

static int count(int n)
{
    int k = 0;
    for (int c = pool[n].first; c >= 0; c = pool[c].next)
        k++;
    return k;
}

static int nth(int n, int i)
{
    int c = pool[n].first;
    while (c >= 0 && i-- > 0)
        c = pool[c].next;
    return c;
}

/* ---- tests --------------------------------------------------------------- */

static char *capture(int (*print)(aerolin_ws *, const aerolin_linear *, FILE *), aerolin_ws *ws,
                     const aerolin_linear *lin, int *rc)
{
    FILE *f = tmpfile();
    *rc = print(ws, lin, f);
    long size = ftell(f);
    rewind(f);
    char *text = calloc((size_t)size + 1, 1);
    if (size > 0 && fread(text, 1, (size_t)size, f) != (size_t)size)
        text[0] = '\0';
    fclose(f);
    return text;
}

static void check_matrix(int root, const char *key, const double *M, int rows, int cols)
{
    int a = member(root, key);
    EXPECT(a >= 0 && pool[a].type == J_ARR && count(a) == rows, "%s has %d rows", key, rows);
    if (a < 0)
        return;
    for (int i = 0; i < rows; i++) {
        int row = nth(a, i);
        EXPECT(row >= 0 && pool[row].type == J_ARR && count(row) == cols, "%s row %d", key, i);
        for (int j = 0; row >= 0 && j < cols; j++) {
            int v = nth(row, j);
            EXPECT(v >= 0 && pool[v].type == J_NUM && pool[v].num == M[i + j * rows],
                   "%s[%d][%d] round-trips exactly", key, i, j);
        }
    }
}

static void test_json(void)
{
    aerolin_ws *ws = aerolin_ws_create(&toy_model);
    EXPECT_STATUS(aerolin_ws_use_point(ws, "cruise"), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_ws_set(ws, "Zqd", 3.0), AEROLIN_OK, ws); /* denser A */
    aerolin_linear lin;
    EXPECT_STATUS(aerolin_linearize(ws, &lin), AEROLIN_OK, ws);
    int rc;
    char *text = capture(aerolin_print_linear_json, ws, &lin, &rc);
    EXPECT_STATUS(rc, AEROLIN_OK, ws);
    int root = parse_document(text);
    EXPECT(root >= 0, "JSON parses");
    if (root < 0) {
        fprintf(stderr, "%s\n", text);
        free(text);
        aerolin_ws_free(ws);
        return;
    }
    EXPECT(pool[root].type == J_OBJ, "one object");
    static const char *const keys[] = {
        "schema", "model", "point_name", "states", "inputs", "outputs", "parameters",
        "state_units", "input_units", "output_units", "parameter_units", "point", "xdot", "y",
        "A", "B", "C", "D", "derivatives", "derivative_units"};
    int nkeys = (int)(sizeof keys / sizeof keys[0]);
    EXPECT(count(root) == nkeys, "%d keys, got %d", nkeys, count(root));
    for (int k = 0; k < nkeys; k++) {
        int c = nth(root, k);
        EXPECT(c >= 0 && strcmp(pool[c].key, keys[k]) == 0, "key %d is %s (got %s)", k, keys[k],
               c >= 0 ? pool[c].key : "none");
    }
    int c = member(root, "schema");
    EXPECT(c >= 0 && pool[c].type == J_NUM && pool[c].num == 1, "schema 1");
    c = member(root, "model");
    EXPECT(c >= 0 && strcmp(pool[c].str, "toy") == 0, "model name");
    c = member(root, "point_name");
    EXPECT(c >= 0 && pool[c].type == J_STR && strcmp(pool[c].str, "cruise") == 0, "point name");
    c = member(root, "states");
    EXPECT(c >= 0 && count(c) == 3 && strcmp(pool[nth(c, 2)].str, "q") == 0, "states");
    c = member(root, "inputs");
    EXPECT(c >= 0 && count(c) == 2 && strcmp(pool[nth(c, 1)].str, "thrust") == 0, "inputs");
    c = member(root, "output_units");
    EXPECT(c >= 0 && count(c) == 1 && strcmp(pool[nth(c, 0)].str, "rad") == 0, "output unit");
    c = member(root, "point");
    EXPECT(c >= 0 && count(c) == 3 + 2 + TOY_NP, "point has states, inputs, parameters");
    if (c >= 0) {
        int v = member(c, "q");
        EXPECT(v >= 0 && pool[v].num == 0.01, "point q");
        v = member(c, "Zqd");
        EXPECT(v >= 0 && pool[v].num == 3.0, "the override is in the point");
        v = member(c, "thrust");
        EXPECT(v >= 0 && pool[v].num == 300.0, "point thrust");
    }
    c = member(root, "xdot");
    EXPECT(c >= 0 && count(c) == 3 && pool[member(c, "w")].num == lin.xd[1], "xdot");
    check_matrix(root, "A", lin.A, 3, 3);
    check_matrix(root, "B", lin.B, 3, 2);
    check_matrix(root, "C", lin.C, 1, 3);
    check_matrix(root, "D", lin.D, 1, 2);
    c = member(root, "derivatives");
    EXPECT(c >= 0 && count(c) == toy_model.nderiv, "derivatives");
    if (c >= 0) {
        int v = member(c, "M_w");
        EXPECT(v >= 0 && pool[v].num == -5.0 / 176.0, "M_w value exact");
    }
    c = member(root, "derivative_units");
    EXPECT(c >= 0 && strcmp(pool[member(c, "M_wdot")].str, "1/ft") == 0, "derivative unit");
    free(text);

    /* the default point has a null point_name */
    aerolin_ws_reset_point(ws);
    EXPECT_STATUS(aerolin_ws_set(ws, "u", 100), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_linearize(ws, &lin), AEROLIN_OK, ws);
    text = capture(aerolin_print_linear_json, ws, &lin, &rc);
    root = parse_document(text);
    EXPECT(root >= 0 && pool[member(root, "point_name")].type == J_NULL, "null point_name");
    free(text);

    /* non-finite values: an error, and nothing printed */
    double A[9];
    memcpy(A, lin.A, sizeof A);
    A[2 + 1 * 3] = NAN; /* row q, column w */
    aerolin_linear bad = lin;
    bad.A = A;
    text = capture(aerolin_print_linear_json, ws, &bad, &rc);
    EXPECT_STATUS(rc, AEROLIN_NONFINITE, ws);
    EXPECT(text[0] == '\0', "nothing printed: '%s'", text);
    EXPECT_CONTAINS(aerolin_ws_message(ws), "A[q][w] is NaN");
    free(text);
    text = capture(aerolin_print_linear_text, ws, &bad, &rc);
    EXPECT_STATUS(rc, AEROLIN_NONFINITE, ws);
    EXPECT(text[0] == '\0', "text: nothing printed");
    free(text);
    aerolin_ws_free(ws);
}

static void test_text(void)
{
    aerolin_ws *ws = aerolin_ws_create(&toy_model);
    EXPECT_STATUS(aerolin_ws_use_point(ws, "slow"), AEROLIN_OK, ws);
    aerolin_linear lin;
    EXPECT_STATUS(aerolin_linearize(ws, &lin), AEROLIN_OK, ws);
    int rc;
    char *text = capture(aerolin_print_linear_text, ws, &lin, &rc);
    EXPECT_STATUS(rc, AEROLIN_OK, ws);
    EXPECT_CONTAINS(text, "model toy:");
    EXPECT_CONTAINS(text, "point slow");
    EXPECT_CONTAINS(text, "mass");
    EXPECT_CONTAINS(text, "[slug]");
    EXPECT_CONTAINS(text, "A = (I - df/dxdot)^-1 df/dx");
    EXPECT_CONTAINS(text, "D = dy/du + dy/dxdot B");
    EXPECT_CONTAINS(text, "M_wdot");
    EXPECT_CONTAINS(text, "[1/ft]");
    /* the A header row names the states in order, and row q starts with its label */
    const char *a = strstr(text, "A = ");
    const char *hdr = a ? strchr(a, '\n') + 1 : NULL;
    EXPECT(hdr && strstr(hdr, "u") < strstr(hdr, "w") && strstr(hdr, "w") < strstr(hdr, "q"),
           "A columns u w q");
    EXPECT(a && strstr(a, "\n  q ") != NULL, "A has a row labelled q");
    free(text);
    aerolin_ws_free(ws);
}

int main(void)
{
    test_json();
    test_text();
    return rt_test_finish();
}
